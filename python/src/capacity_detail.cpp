// The shared parts of the capacity polytopes (capacity_detail.hpp).
#include "capacity_detail.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace stiffrt::python::detail {

void bad(const std::string& what) { throw std::invalid_argument(what); }

std::string shape(const Eigen::MatrixXd& A) { return std::to_string(A.rows()) + " x " + std::to_string(A.cols()); }

void check_limits(const Eigen::VectorXd& hi, const Eigen::VectorXd& lo, int n, const std::string& hi_name,
                  const std::string& lo_name) {
  if (hi.size() != n) bad(hi_name + ": " + std::to_string(hi.size()) + " entries, J has " + std::to_string(n) + " columns");
  if (lo.size() != n) bad(lo_name + ": " + std::to_string(lo.size()) + " entries, J has " + std::to_string(n) + " columns");
  for (int i = 0; i < n; ++i) {
    if (!(lo[i] <= hi[i])) {
      bad(lo_name + "[" + std::to_string(i) + "] = " + std::to_string(lo[i]) + " is above " + hi_name + "[" +
          std::to_string(i) + "] = " + std::to_string(hi[i]) + " (expected min <= max)");
    }
  }
}

int rank_of(const Eigen::MatrixXd& A) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& s = svd.singularValues();
  if (s.size() == 0) return 0;
  const double tol = 1e-10 * std::max(1.0, s[0]);
  return static_cast<int>((s.array() > tol).count());
}

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

// Advances idx to the next k-subset of {0..n-1} in lexicographic order.
bool next_combination(std::vector<int>& idx, int n) {
  const int k = static_cast<int>(idx.size());
  int i = k - 1;
  while (i >= 0 && idx[i] == n - k + i) --i;
  if (i < 0) return false;
  ++idx[i];
  for (int j = i + 1; j < k; ++j) idx[j] = idx[j - 1] + 1;
  return true;
}

// Every row scaled by the largest offset: for polytopes whose offsets are all
// of the polytope's own size (the velocity zonotope's supports).
RowTolerance uniform_tolerance(const Eigen::VectorXd& d) {
  RowTolerance t;
  const double s = std::max(d.size() ? d.cwiseAbs().maxCoeff() : 0.0, 1e-300);
  t.scale = Eigen::VectorXd::Constant(d.size(), s);
  t.floor = s;
  return t;
}

// Adds v unless a vertex within the tolerance (relative to the larger of the
// two, or to the polytope's smallest row scale) is already there.
void add_unique(std::vector<SmallVector>& verts, const SmallVector& v, double floor) {
  for (const auto& w : verts) {
    const double tol = kRelTol * std::max({v.cwiseAbs().maxCoeff(), w.cwiseAbs().maxCoeff(), floor});
    if ((w - v).cwiseAbs().maxCoeff() <= tol) return;
  }
  verts.push_back(v);
}

// Vertices, irredundant facets and faces of {x : H x <= d} (unit rows of H,
// bounded and full-dimensional).
CapacityPolytope from_halfspaces(const Eigen::MatrixXd& H, const Eigen::VectorXd& d) {
  const int R = static_cast<int>(H.rows());
  const int m = static_cast<int>(H.cols());
  if (binomial(R, m) > 5e6) {
    bad("the polytope has " + std::to_string(R) + " half-spaces in " + std::to_string(m) +
        " dimensions: too many facet combinations to enumerate (at most 5e6)");
  }
  const RowTolerance tol = uniform_tolerance(d);

  std::vector<SmallVector> verts;
  std::vector<int> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  SmallMatrix A(m, m);
  SmallVector b(m);
  do {
    for (int k = 0; k < m; ++k) {
      A.row(k) = H.row(idx[k]);
      b[k] = d[idx[k]];
    }
    const Eigen::PartialPivLU<SmallMatrix> lu(A);
    if (!(std::abs(lu.determinant()) > 1e-10)) continue;  // rows are unit: |det| <= 1; parallel facets
    const SmallVector v = lu.solve(b);
    if (tol.inside(H, d, v)) add_unique(verts, v, tol.floor);
  } while (next_combination(idx, R));
  return finish(H, d, tol, verts);
}

namespace {

// Facets: rows of H whose active vertices span an (m−1)-plane, one row per
// plane; with the vertices on each.
std::vector<int> facet_rows_of(const Eigen::MatrixXd& H, const Eigen::VectorXd& d, const RowTolerance& tol,
                               const std::vector<SmallVector>& verts, std::vector<std::vector<int>>& facet_vertices) {
  const int R = static_cast<int>(H.rows());
  const int m = static_cast<int>(H.cols());
  const int k = static_cast<int>(verts.size());
  std::vector<int> facet_rows;
  for (int r = 0; r < R; ++r) {
    std::vector<int> on;
    for (int i = 0; i < k; ++i) {
      if (std::abs(H.row(r).dot(verts[i]) - d[r]) <= tol.at(r, verts[i])) on.push_back(i);
    }
    if (static_cast<int>(on.size()) < m) continue;
    bool duplicate = false;
    for (int f : facet_rows) {
      if ((H.row(f) - H.row(r)).cwiseAbs().maxCoeff() <= 1e-9 &&
          std::abs(d[f] - d[r]) <= kRelTol * std::max(tol.scale[f], tol.scale[r])) {
        duplicate = true;
      }
    }
    if (duplicate) continue;
    // For m <= 3 a supporting plane through m vertices is a facet (no three
    // vertices of a convex polytope lie on one edge); above, check the span.
    if (m > 3) {
      Eigen::MatrixXd spread(m, on.size() - 1);
      for (std::size_t j = 1; j < on.size(); ++j) spread.col(j - 1) = verts[on[j]] - verts[on[0]];
      if (rank_of(spread / spread.cwiseAbs().maxCoeff()) != m - 1) continue;
    }
    facet_rows.push_back(r);
    facet_vertices.push_back(std::move(on));
  }
  return facet_rows;
}

// m = 2: pycapacity's order_index, increasing atan2 about the vertex mean
// (counter-clockwise), and the polygon's edges.
void order_polygon(CapacityPolytope& out) {
  const int k = static_cast<int>(out.vertices.cols());
  const Eigen::Vector2d mean = out.vertices.rowwise().mean();
  std::vector<double> angle(k);
  for (int i = 0; i < k; ++i) angle[i] = std::atan2(out.vertices(1, i) - mean.y(), out.vertices(0, i) - mean.x());
  out.polygon_order.resize(k);
  std::iota(out.polygon_order.begin(), out.polygon_order.end(), 0);
  std::sort(out.polygon_order.begin(), out.polygon_order.end(), [&](int a, int c) { return angle[a] < angle[c]; });
  out.face_indices.resize(k, 2);
  for (int i = 0; i < k; ++i) {
    out.face_indices(i, 0) = out.polygon_order[i];
    out.face_indices(i, 1) = out.polygon_order[(i + 1) % k];
  }
}

// m = 3: each facet polygon, ordered counter-clockwise about its outward
// normal, as a fan of triangles.
void triangulate_facets(CapacityPolytope& out, const std::vector<std::vector<int>>& facet_vertices) {
  std::vector<Eigen::Vector3i> tris;
  for (std::size_t f = 0; f < facet_vertices.size(); ++f) {
    const std::vector<int>& on = facet_vertices[f];
    const Eigen::Vector3d n = out.H.row(f).transpose();
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : on) c += out.vertices.col(i);
    c /= static_cast<double>(on.size());
    Eigen::Vector3d u = out.vertices.col(on[0]) - c;
    u = (u - u.dot(n) * n).normalized();
    const Eigen::Vector3d w = n.cross(u);
    std::vector<std::pair<double, int>> ring;
    for (int i : on) {
      const Eigen::Vector3d p = out.vertices.col(i) - c;
      ring.emplace_back(std::atan2(w.dot(p), u.dot(p)), i);
    }
    std::sort(ring.begin(), ring.end());
    for (std::size_t j = 1; j + 1 < ring.size(); ++j) tris.emplace_back(ring[0].second, ring[j].second, ring[j + 1].second);
  }
  out.face_indices.resize(static_cast<int>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t) out.face_indices.row(t) = tris[t].transpose();
}

}  // namespace

// From the vertex list: the facet rows of H that hold, the faces.
CapacityPolytope finish(const Eigen::MatrixXd& H, const Eigen::VectorXd& d, const RowTolerance& tol,
                        const std::vector<SmallVector>& verts) {
  const int m = static_cast<int>(H.cols());
  if (static_cast<int>(verts.size()) < m + 1) {
    bad("the polytope is empty or flat (" + std::to_string(verts.size()) + " vertices in " + std::to_string(m) +
        " dimensions): the limits admit no full-dimensional set");
  }
  CapacityPolytope out;
  const int k = static_cast<int>(verts.size());
  out.vertices.resize(m, k);
  for (int i = 0; i < k; ++i) out.vertices.col(i) = verts[i];
  std::vector<std::vector<int>> facet_vertices;
  const std::vector<int> facet_rows = facet_rows_of(H, d, tol, verts, facet_vertices);
  out.H.resize(static_cast<int>(facet_rows.size()), m);
  out.d.resize(static_cast<int>(facet_rows.size()));
  for (std::size_t f = 0; f < facet_rows.size(); ++f) {
    out.H.row(f) = H.row(facet_rows[f]);
    out.d[f] = d[facet_rows[f]];
  }
  if (m == 2) {
    order_polygon(out);
  } else if (m == 3) {
    triangulate_facets(out, facet_vertices);
  }
  return out;
}

void check_jacobian(const Eigen::MatrixXd& J, const std::string& what) {
  if (J.rows() < 1 || J.rows() > kMaxDim || J.cols() < 1) {
    bad("J: is " + shape(J) + ", expected m x n with 1 <= m <= 6 task rows and n >= 1 joints");
  }
  if (!J.allFinite()) bad("J: has a NaN or infinite entry (expected finite numbers)");
  const int r = rank_of(J);
  if (r < J.rows()) {
    bad("J: rank " + std::to_string(r) + " < " + std::to_string(J.rows()) + " task rows: the " + what +
        " is not full-dimensional (singular pose)");
  }
}


}  // namespace stiffrt::python::detail
