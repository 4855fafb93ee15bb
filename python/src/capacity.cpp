// Polytopes by vertex enumeration of the half-space form: every vertex is the
// solution of m facet equations that satisfies all the others. The force
// polytope's half-spaces are the torque limits themselves (±J_iᵀ f <= ...),
// the velocity polytope's come from hyperplane shifting (Gouttefarde & Krut
// 2010): every facet normal of a zonotope is orthogonal to m − 1 of its
// generators, its offset is the support of the box in that direction.
#include "capacity.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

namespace stiffrt::python {
namespace {

constexpr int kMaxDim = 6;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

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

double tolerance(const Eigen::VectorXd& d) { return 1e-9 * std::max(d.cwiseAbs().maxCoeff(), 1e-300); }

// Adds v unless a vertex within tol is already there.
void add_unique(std::vector<SmallVector>& verts, const SmallVector& v, double tol) {
  for (const auto& w : verts) {
    if ((w - v).cwiseAbs().maxCoeff() <= tol) return;
  }
  verts.push_back(v);
}

CapacityPolytope finish(const Eigen::MatrixXd& H, const Eigen::VectorXd& d, const std::vector<SmallVector>& verts);

// Vertices, irredundant facets and faces of {x : H x <= d} (unit rows of H,
// bounded and full-dimensional).
CapacityPolytope from_halfspaces(const Eigen::MatrixXd& H, const Eigen::VectorXd& d) {
  const int R = static_cast<int>(H.rows());
  const int m = static_cast<int>(H.cols());
  if (binomial(R, m) > 5e6) {
    bad("the polytope has " + std::to_string(R) + " half-spaces in " + std::to_string(m) +
        " dimensions: too many facet combinations to enumerate (at most 5e6)");
  }
  const double scale = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
  const double tol = 1e-9 * scale;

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
    bool inside = true;
    for (int r = 0; r < R && inside; ++r) inside = H.row(r).dot(v) <= d[r] + tol;
    if (inside) add_unique(verts, v, tol);
  } while (next_combination(idx, R));
  return finish(H, d, verts);
}

// From the vertex list: the facet rows of H that hold, the faces.
CapacityPolytope finish(const Eigen::MatrixXd& H, const Eigen::VectorXd& d, const std::vector<SmallVector>& verts) {
  const int R = static_cast<int>(H.rows());
  const int m = static_cast<int>(H.cols());
  const double scale = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
  const double tol = 1e-9 * scale;
  if (static_cast<int>(verts.size()) < m + 1) {
    bad("the polytope is empty or flat (" + std::to_string(verts.size()) + " vertices in " + std::to_string(m) +
        " dimensions): the limits admit no full-dimensional set");
  }

  CapacityPolytope out;
  const int k = static_cast<int>(verts.size());
  out.vertices.resize(m, k);
  for (int i = 0; i < k; ++i) out.vertices.col(i) = verts[i];

  // Facets: rows whose active vertices span an (m−1)-plane; one row per plane.
  std::vector<int> facet_rows;
  std::vector<std::vector<int>> facet_vertices;
  for (int r = 0; r < R; ++r) {
    std::vector<int> on;
    for (int i = 0; i < k; ++i) {
      if (std::abs(H.row(r).dot(verts[i]) - d[r]) <= tol) on.push_back(i);
    }
    if (static_cast<int>(on.size()) < m) continue;
    bool duplicate = false;
    for (int f : facet_rows) {
      if ((H.row(f) - H.row(r)).cwiseAbs().maxCoeff() <= 1e-9 && std::abs(d[f] - d[r]) <= tol) duplicate = true;
    }
    if (duplicate) continue;
    // For m <= 3 a supporting plane through m vertices is a facet (no three
    // vertices of a convex polytope lie on one edge); above, check the span.
    if (m > 3) {
      Eigen::MatrixXd spread(m, on.size() - 1);
      for (std::size_t j = 1; j < on.size(); ++j) spread.col(j - 1) = verts[on[j]] - verts[on[0]];
      if (rank_of(spread / scale) != m - 1) continue;
    }
    facet_rows.push_back(r);
    facet_vertices.push_back(std::move(on));
  }
  out.H.resize(static_cast<int>(facet_rows.size()), m);
  out.d.resize(static_cast<int>(facet_rows.size()));
  for (std::size_t f = 0; f < facet_rows.size(); ++f) {
    out.H.row(f) = H.row(facet_rows[f]);
    out.d[f] = d[facet_rows[f]];
  }

  if (m == 2) {
    // pycapacity's order_index: increasing atan2 about the vertex mean (counter-clockwise).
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
  } else if (m == 3) {
    // Each facet polygon, ordered counter-clockwise about its outward normal,
    // as a fan of triangles.
    std::vector<Eigen::Vector3i> tris;
    for (std::size_t f = 0; f < facet_rows.size(); ++f) {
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
  Eigen::MatrixXd H(2 * n, m);
  Eigen::VectorXd d(2 * n);
  int rows = 0;
  for (int i = 0; i < n; ++i) {
    const double norm = J.col(i).norm();
    if (!(norm > 0.0)) continue;  // a joint that cannot feel the force bounds nothing
    const double bias = t_bias.size() ? t_bias[i] : 0.0;
    H.row(rows) = J.col(i).transpose() / norm;
    d[rows++] = (t_max[i] - bias) / norm;
    H.row(rows) = -J.col(i).transpose() / norm;
    d[rows++] = -(t_min[i] - bias) / norm;
  }
  // Vertices: m joints at a limit each (2^m choices), one LU per joint subset.
  const Eigen::MatrixXd Hr = H.topRows(rows);
  const Eigen::VectorXd dr = d.head(rows);
  const int pairs = rows / 2;  // row 2k: upper limit of joint k (of the kept joints), 2k+1: lower
  if (binomial(pairs, m) * std::pow(2.0, m) > 5e6) {
    bad("the force polytope has " + std::to_string(pairs) + " joints in " + std::to_string(m) +
        " dimensions: too many vertex candidates to enumerate (at most 5e6)");
  }
  const double tol = tolerance(dr);
  std::vector<SmallVector> verts;
  std::vector<int> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  SmallMatrix A(m, m);
  SmallVector b(m);
  if (pairs >= m) {
    do {
      for (int k = 0; k < m; ++k) A.row(k) = Hr.row(2 * idx[k]);
      const Eigen::PartialPivLU<SmallMatrix> lu(A);
      if (!(std::abs(lu.determinant()) > 1e-10)) continue;
      for (int pattern = 0; pattern < (1 << m); ++pattern) {
        for (int k = 0; k < m; ++k) b[k] = (pattern >> k & 1) ? -dr[2 * idx[k] + 1] : dr[2 * idx[k]];
        const SmallVector v = lu.solve(b);
        bool inside = true;
        for (int r = 0; r < rows && inside; ++r) inside = Hr.row(r).dot(v) <= dr[r] + tol;
        if (inside) add_unique(verts, v, tol);
      }
    } while (next_combination(idx, pairs));
  }
  return finish(Hr, dr, verts);

}

CapacityPolytope velocity_polytope(const Eigen::MatrixXd& J, const Eigen::VectorXd& dq_max,
                                   const Eigen::VectorXd& dq_min) {
  const int m = static_cast<int>(J.rows());
  const int n = static_cast<int>(J.cols());
  check_jacobian(J, "velocity polytope (flat)");
  check_limits(dq_max, dq_min, n, "dq_max", "dq_min");
  std::vector<Eigen::VectorXd> normals;
  if (m == 1) {
    normals.push_back(Eigen::VectorXd::Ones(1));
  } else {
    std::vector<int> idx(m - 1);
    std::iota(idx.begin(), idx.end(), 0);
    if (n >= m - 1) {
      do {
        Eigen::MatrixXd W(m, m - 1);
        for (int k = 0; k < m - 1; ++k) W.col(k) = J.col(idx[k]);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeFullU);
        const auto& s = svd.singularValues();
        if (!(s[m - 2] > 1e-10 * std::max(1.0, s[0]))) continue;  // those generators span less than m−1
        const Eigen::VectorXd c = svd.matrixU().col(m - 1);
        bool seen = false;
        for (const auto& e : normals) seen = seen || std::abs(e.dot(c)) >= 1.0 - 1e-12;
        if (!seen) normals.push_back(c);
      } while (next_combination(idx, n));
    }
  }
  Eigen::MatrixXd H(2 * normals.size(), m);
  Eigen::VectorXd d(2 * normals.size());
  for (std::size_t k = 0; k < normals.size(); ++k) {
    const Eigen::VectorXd& c = normals[k];
    double up = 0.0, down = 0.0;  // support of the box along +c and −c
    for (int i = 0; i < n; ++i) {
      const double g = c.dot(J.col(i));
      up += std::max(g * dq_min[i], g * dq_max[i]);
      down += std::max(-g * dq_min[i], -g * dq_max[i]);
    }
    H.row(2 * k) = c.transpose();
    d[2 * k] = up;
    H.row(2 * k + 1) = -c.transpose();
    d[2 * k + 1] = down;
  }
  if (n > 16) return from_halfspaces(H, d);
  // Every vertex of a zonotope is the image of a box corner, and a point of
  // a polytope is a vertex when its active facets have rank m.
  const double tol = tolerance(d);
  std::vector<SmallVector> verts;
  SmallVector v(m);
  Eigen::MatrixXd active(H.rows(), m);
  for (long corner = 0; corner < (1L << n); ++corner) {
    v.setZero();
    for (int i = 0; i < n; ++i) v += J.col(i) * ((corner >> i & 1) ? dq_max[i] : dq_min[i]);
    int count = 0;
    for (Eigen::Index r = 0; r < H.rows(); ++r) {
      if (H.row(r).dot(v) >= d[r] - tol) active.row(count++) = H.row(r);
    }
    if (count < m) continue;
    if (Eigen::FullPivLU<Eigen::MatrixXd>(active.topRows(count)).rank() < m) continue;
    add_unique(verts, v, tol);
  }
  return finish(H, d, verts);
}

CapacityEllipsoid force_ellipsoid(const Eigen::MatrixXd& J, const Eigen::VectorXd& t_max) {
  if (J.rows() < 1 || J.cols() < 1) bad("J: is " + shape(J) + ", expected m x n");
  if (!J.allFinite()) bad("J: has a NaN or infinite entry (expected finite numbers)");
  if (t_max.size() != J.cols()) {
    bad("t_max: " + std::to_string(t_max.size()) + " entries, J has " + std::to_string(J.cols()) + " columns");
  }
  if (!(t_max.array() > 0.0).all()) bad("t_max: every limit must be > 0 (the ellipsoid scales by 1/t_max)");
  const Eigen::MatrixXd JW = J * t_max.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(JW, Eigen::ComputeFullU);
  CapacityEllipsoid e;
  e.radii = svd.singularValues().cwiseInverse();  // +inf on a singular axis
  e.rotation = svd.matrixU();
  return e;
}

CapacityEllipsoid velocity_ellipsoid(const Eigen::MatrixXd& J, const Eigen::VectorXd& dq_max) {
  if (J.rows() < 1 || J.cols() < 1) bad("J: is " + shape(J) + ", expected m x n");
  if (!J.allFinite()) bad("J: has a NaN or infinite entry (expected finite numbers)");
  if (dq_max.size() != J.cols()) {
    bad("dq_max: " + std::to_string(dq_max.size()) + " entries, J has " + std::to_string(J.cols()) + " columns");
  }
  if (!(dq_max.array() >= 0.0).all()) bad("dq_max: every limit must be >= 0");
  const Eigen::MatrixXd JW = J * dq_max.asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(JW, Eigen::ComputeFullU);
  CapacityEllipsoid e;
  e.radii = svd.singularValues();
  e.rotation = svd.matrixU();
  return e;
}

}  // namespace stiffrt::python
