// Hulls, H-to-V conversion and Chebyshev balls for the Python Polytope's
// pycapacity-style methods (capacity.hpp). Brute force over subsets, exact up
// to a relative tolerance, for the small dimensions of task spaces.
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "capacity.hpp"
#include "capacity_detail.hpp"

namespace stiffrt::python {
using namespace detail;

CapacityPolytope polytope_from_points(const Eigen::MatrixXd& P) {
  const int m = static_cast<int>(P.rows());
  const int k = static_cast<int>(P.cols());
  if (m < 1 || m > kMaxDim) bad("vertices: " + shape(P) + ", expected m x k points with 1 <= m <= 6");
  if (!P.allFinite()) bad("vertices: has a NaN or infinite entry");
  if (k < m + 1) bad("vertices: " + std::to_string(k) + " points cannot span " + std::to_string(m) + " dimensions");
  if (binomial(k, m) > 5e6) bad("vertices: " + std::to_string(k) + " points: too many facet candidates (at most 5e6)");
  const double scale = std::max(P.cwiseAbs().maxCoeff(), 1e-300);
  const double tol = kRelTol * scale;
  std::vector<Eigen::VectorXd> normals;
  std::vector<double> offsets;
  std::vector<int> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  do {
    Eigen::VectorXd n(m);
    if (m == 1) {
      n << 1.0;
    } else {
      Eigen::MatrixXd D(m, m - 1);
      for (int j = 1; j < m; ++j) D.col(j - 1) = P.col(idx[j]) - P.col(idx[0]);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeFullU);
      const auto& s = svd.singularValues();
      if (!(s[m - 2] > 1e-10 * std::max(s[0], 1e-300))) continue;  // the m points span less than a facet
      n = svd.matrixU().col(m - 1);
    }
    for (double sign : {1.0, -1.0}) {
      const Eigen::VectorXd h = sign * n;
      const double off = h.dot(P.col(idx[0]));
      if (((h.transpose() * P).array() <= off + tol).all()) {
        bool seen = false;
        for (std::size_t f = 0; f < normals.size() && !seen; ++f) {
          seen = (normals[f] - h).cwiseAbs().maxCoeff() <= 1e-9 && std::abs(offsets[f] - off) <= tol;
        }
        if (!seen) {
          normals.push_back(h);
          offsets.push_back(off);
        }
      }
    }
  } while (next_combination(idx, k));
  Eigen::MatrixXd H(static_cast<Eigen::Index>(normals.size()), m);
  Eigen::VectorXd d(static_cast<Eigen::Index>(normals.size()));
  for (std::size_t f = 0; f < normals.size(); ++f) {
    H.row(static_cast<Eigen::Index>(f)) = normals[f].transpose();
    d[static_cast<Eigen::Index>(f)] = offsets[f];
  }
  if (H.rows() < m + 1) bad("vertices: the points are flat (they span less than " + std::to_string(m) + " dimensions)");
  return from_halfspaces(H, d);
}

CapacityPolytope polytope_from_halfspaces(const Eigen::MatrixXd& H_in, const Eigen::VectorXd& d_in) {
  if (H_in.rows() != d_in.size()) bad("H, d: " + shape(H_in) + " and " + std::to_string(d_in.size()) + " offsets");
  if (H_in.cols() < 1 || H_in.cols() > kMaxDim) bad("H: " + shape(H_in) + ", expected f x m with 1 <= m <= 6");
  if (!H_in.allFinite() || !d_in.allFinite()) bad("H, d: a NaN or infinite entry");
  Eigen::MatrixXd H = H_in;
  Eigen::VectorXd d = d_in;
  for (Eigen::Index r = 0; r < H.rows(); ++r) {
    const double n = H.row(r).norm();
    if (!(n > 0.0)) bad("H: row " + std::to_string(r) + " is zero");
    H.row(r) /= n;
    d[r] /= n;
  }
  return from_halfspaces(H, d);
}

ChebyshevBall chebyshev_ball(const Eigen::MatrixXd& H, const Eigen::VectorXd& d) {
  const int R = static_cast<int>(H.rows());
  const int m = static_cast<int>(H.cols());
  if (d.size() != R || m < 1 || m > kMaxDim) bad("H, d: " + shape(H) + " and " + std::to_string(d.size()) + " offsets");
  // Rows: [h_i, ‖h_i‖] (x, r) <= d_i, and −r <= 0.
  Eigen::MatrixXd A(R + 1, m + 1);
  Eigen::VectorXd b(R + 1);
  for (int i = 0; i < R; ++i) {
    A.row(i) << H.row(i), H.row(i).norm();
    b[i] = d[i];
  }
  A.row(R).setZero();
  A(R, m) = -1.0;
  b[R] = 0.0;
  if (binomial(R + 1, m + 1) > 5e6) bad("H: too many half-spaces to solve the Chebyshev ball by enumeration");
  const double tol = kRelTol * std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  ChebyshevBall best;
  best.radius = -1.0;
  std::vector<int> idx(m + 1);
  std::iota(idx.begin(), idx.end(), 0);
  do {
    Eigen::MatrixXd S(m + 1, m + 1);
    Eigen::VectorXd s(m + 1);
    for (int k = 0; k <= m; ++k) {
      S.row(k) = A.row(idx[k]);
      s[k] = b[idx[k]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
    if (lu.rank() < m + 1) continue;
    const Eigen::VectorXd y = lu.solve(s);
    if (((A * y - b).array() <= tol).all() && y[m] > best.radius) {
      best.radius = y[m];
      best.center = y.head(m);
    }
  } while (next_combination(idx, R + 1));
  if (best.radius < 0.0) bad("H, d: the polytope is empty or unbounded (no Chebyshev ball)");
  return best;
}

}  // namespace stiffrt::python
