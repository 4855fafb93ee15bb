#pragma once
// What the capacity polytopes share: small fixed-capacity algebra, per-row
// tolerances, the facets and faces of a vertex list (finish), the vertices of
// an H-polytope by brute force (from_halfspaces), argument checks with the
// messages the module raises. Private to python/src.
#include <algorithm>
#include <initializer_list>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "capacity.hpp"

namespace stiffrt::python::detail {

constexpr int kMaxDim = 6;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;

constexpr double kRelTol = 1e-9;

// Per-row tolerances. A single tolerance taken from the largest offset lets
// one far facet - a joint whose column is near zero, a wrist axis through the
// tool point, has its facet at t_max/‖J_i‖ - widen every other facet's test
// until vertices that break a torque limit pass and real vertices merge.
// Here row r is tested at kRelTol · max(scale_r, ‖v‖∞, floor): relative to
// that row's own offset (its torque limit) and to the rounding of H_r·v;
// `floor` (the nearest row's scale) keeps a vertex at the origin from a zero
// tolerance.
struct RowTolerance {
  Eigen::VectorXd scale;  // per row, a length of the row's own size (> 0)
  double floor = 0.0;     // min over rows of scale

  double at(Eigen::Index r, const SmallVector& v) const {
    return kRelTol * std::max({scale[r], v.cwiseAbs().maxCoeff(), floor});
  }
  bool inside(const Eigen::MatrixXd& H, const Eigen::VectorXd& d, const SmallVector& v) const {
    for (Eigen::Index r = 0; r < H.rows(); ++r) {
      if (H.row(r).dot(v) > d[r] + at(r, v)) return false;
    }
    return true;
  }
};

[[noreturn]] void bad(const std::string& what);
std::string shape(const Eigen::MatrixXd& A);
void check_limits(const Eigen::VectorXd& hi, const Eigen::VectorXd& lo, int n, const std::string& hi_name,
                  const std::string& lo_name);
// m x n, 1 <= m <= 6, finite, rank m (else the `what` is not full-dimensional).
void check_jacobian(const Eigen::MatrixXd& J, const std::string& what);
int rank_of(const Eigen::MatrixXd& A);
double binomial(int n, int k);
// Advances idx to the next k-subset of {0..n-1} in lexicographic order.
bool next_combination(std::vector<int>& idx, int n);

// Every row scaled by the largest offset: for polytopes whose offsets are all
// of the polytope's own size (the velocity zonotope's supports).
RowTolerance uniform_tolerance(const Eigen::VectorXd& d);
// Adds v unless a vertex within the tolerance (relative to the larger of the
// two, or to `floor`) is already there.
void add_unique(std::vector<SmallVector>& verts, const SmallVector& v, double floor);
// From the vertex list of {x : H x <= d}: the facet rows of H that hold, the
// faces (see CapacityPolytope). Throws when fewer than m + 1 vertices.
CapacityPolytope finish(const Eigen::MatrixXd& H, const Eigen::VectorXd& d, const RowTolerance& tol,
                        const std::vector<SmallVector>& verts);
// Vertices, irredundant facets and faces of {x : H x <= d} (unit rows of H,
// bounded and full-dimensional).
CapacityPolytope from_halfspaces(const Eigen::MatrixXd& H, const Eigen::VectorXd& d);

}  // namespace stiffrt::python::detail
