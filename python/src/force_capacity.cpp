// The force polytope {f : t_min - t_bias <= Jᵀ f <= t_max - t_bias} by vertex
// enumeration of its half-spaces, the torque limits themselves (±J_iᵀ f <= ...):
// every vertex is the solution of m of them that satisfies all the others.
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/LU>

#include "capacity.hpp"
#include "capacity_detail.hpp"

namespace stiffrt::python {
using namespace detail;
namespace {

// lo <= Jᵀ f <= hi, one pair of unit rows per joint in `joints`: row 2k is the
// upper limit of joints[k], 2k+1 its lower one; scale (N) = the larger limit
// over ‖J_i‖, the distance of the farther of the two facets from the origin.
struct TorqueRows {
  Eigen::MatrixXd H;
  Eigen::VectorXd d;
  RowTolerance tol;
};

TorqueRows torque_rows(const Eigen::MatrixXd& J, const Eigen::VectorXd& hi, const Eigen::VectorXd& lo,
                       const std::vector<int>& joints) {
  const int m = static_cast<int>(J.rows());
  const int p = static_cast<int>(joints.size());
  TorqueRows t;
  t.H.resize(2 * p, m);
  t.d.resize(2 * p);
  t.tol.scale.resize(2 * p);
  for (int k = 0; k < p; ++k) {
    const int i = joints[static_cast<std::size_t>(k)];
    const double norm = J.col(i).norm();
    t.H.row(2 * k) = J.col(i).transpose() / norm;
    t.d[2 * k] = hi[i] / norm;
    t.H.row(2 * k + 1) = -J.col(i).transpose() / norm;
    t.d[2 * k + 1] = -lo[i] / norm;
    const double scale = std::max({std::abs(hi[i]), std::abs(lo[i]), 1e-300}) / norm;
    t.tol.scale[2 * k] = t.tol.scale[2 * k + 1] = scale;
  }
  t.tol.floor = p > 0 ? t.tol.scale.minCoeff() : 0.0;
  return t;
}

// Vertices of the polytope of `rows`: m joints at a limit each (2^m choices),
// one LU per joint subset, kept if every row holds.
std::vector<SmallVector> torque_vertices(const TorqueRows& rows, int m) {
  const int pairs = static_cast<int>(rows.H.rows()) / 2;
  std::vector<SmallVector> verts;
  if (pairs < m) return verts;
  std::vector<int> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  SmallMatrix A(m, m);
  SmallVector b(m);
  do {
    for (int k = 0; k < m; ++k) A.row(k) = rows.H.row(2 * idx[k]);
    const Eigen::PartialPivLU<SmallMatrix> lu(A);
    if (!(std::abs(lu.determinant()) > 1e-10)) continue;  // unit rows: |det| <= 1; (near) parallel facets
    for (int pattern = 0; pattern < (1 << m); ++pattern) {
      for (int k = 0; k < m; ++k) b[k] = (pattern >> k & 1) ? -rows.d[2 * idx[k] + 1] : rows.d[2 * idx[k]];
      const SmallVector v = lu.solve(b);
      if (rows.tol.inside(rows.H, rows.d, v)) add_unique(verts, v, rows.tol.floor);
    }
  } while (next_combination(idx, pairs));
  return verts;
}

// The joints among `candidates` whose limits some vertex breaks (beyond the
// tolerance of the enumeration, in N·m).
std::vector<int> joints_broken(const Eigen::MatrixXd& J, const Eigen::VectorXd& hi, const Eigen::VectorXd& lo,
                               const std::vector<int>& candidates, const std::vector<SmallVector>& verts,
                               double slack) {
  std::vector<int> broken;
  for (int i : candidates) {
    const double norm = J.col(i).norm();
    for (const SmallVector& v : verts) {
      const double tau = J.col(i).dot(v);
      const double tol = slack * kRelTol * std::max({std::abs(hi[i]), std::abs(lo[i]), norm * v.cwiseAbs().maxCoeff()});
      if (tau > hi[i] + tol || tau < lo[i] - tol) {
        broken.push_back(i);
        break;
      }
    }
  }
  return broken;
}

}  // namespace

CapacityPolytope force_polytope(const Eigen::MatrixXd& J, const Eigen::VectorXd& t_max, const Eigen::VectorXd& t_min,
                                const Eigen::VectorXd& t_bias) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  if (n < m) bad("J: is " + shape(J) + ", the force polytope needs at least as many joints as task rows (n >= m)");
  check_jacobian(J, "force polytope (unbounded)");
  check_limits(t_max, t_min, n, "t_max", "t_min");
  if (t_bias.size() != 0 && t_bias.size() != n) {
    bad("t_bias: " + std::to_string(t_bias.size()) + " entries, J has " + std::to_string(n) + " columns");
  }
  // lo <= Jᵀ f <= hi, lo = t_min − t_bias, hi = t_max − t_bias.
  const Eigen::VectorXd bias = t_bias.size() ? t_bias : Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd hi = t_max - bias, lo = t_min - bias;
  // A joint whose column is zero (or negligible: a wrist axis through the tool
  // point gives ~1e-17) cannot feel the force. Its facets are left out of the
  // enumeration and checked against the vertices afterwards: a limit no
  // vertex breaks is redundant (the polytope is the hull of its vertices, a
  // linear torque is extreme at a vertex), one that is broken joins the
  // enumeration. A zero column whose limits exclude its bias torque leaves no
  // force at all.
  double max_norm = 0.0;
  for (int i = 0; i < n; ++i) max_norm = std::max(max_norm, J.col(i).norm());
  std::vector<int> kept, set_aside;
  for (int i = 0; i < n; ++i) {
    const double norm = J.col(i).norm();
    if (norm > 1e-9 * max_norm) {
      kept.push_back(i);
    } else if (norm > 0.0) {
      set_aside.push_back(i);
    } else if (!(lo[i] <= 0.0 && 0.0 <= hi[i])) {
      bad("joint " + std::to_string(i) + " (0-based) cannot act on the task (zero Jacobian column) and its limits [" +
          std::to_string(t_min[i]) + ", " + std::to_string(t_max[i]) + "] exclude its bias torque " +
          std::to_string(bias[i]) + ": the polytope is empty");
    }
  }
  if (binomial(static_cast<int>(kept.size() + set_aside.size()), m) * std::pow(2.0, m) > 5e6) {
    bad("the force polytope has " + std::to_string(kept.size() + set_aside.size()) + " joints in " + std::to_string(m) +
        " dimensions: too many vertex candidates to enumerate (at most 5e6)");
  }
  while (true) {
    const TorqueRows rows = torque_rows(J, hi, lo, kept);
    const std::vector<SmallVector> verts = torque_vertices(rows, m);
    // The kept joints alone may not bound the polytope (rank < m): then every
    // set-aside joint is needed.
    std::vector<int> join = static_cast<int>(verts.size()) > m ? joints_broken(J, hi, lo, set_aside, verts, 1.0) : set_aside;
    if (join.empty()) {
      // Every limit, of every joint, at every vertex: a vertex that breaks one
      // is a bug here, never a result.
      std::vector<int> all(static_cast<std::size_t>(n));
      std::iota(all.begin(), all.end(), 0);
      const std::vector<int> broken = joints_broken(J, hi, lo, all, verts, 10.0);
      if (!broken.empty()) {
        throw std::logic_error("force_polytope: internal error: a vertex breaks the torque limit of joint " +
                               std::to_string(broken.front()) + " (0-based); please report this Jacobian");
      }
      return finish(rows.H, rows.d, rows.tol, verts);
    }
    for (int i : join) {
      kept.push_back(i);
      set_aside.erase(std::find(set_aside.begin(), set_aside.end(), i));
    }
  }
}


}  // namespace stiffrt::python
