#include "stiffrt/core/feasibility/polytope_vertices.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace stiffrt::core {
namespace {

// C(p, r), saturating at a cap (the caller refuses anything above it).
double binomial(int p, int r) {
  double c = 1.0;
  for (int i = 1; i <= r; ++i) c = c * (p - r + i) / i;
  return c;
}

// Calls f(idx) for every increasing r-subset idx of 0..p-1 (r = 0: once, empty).
template <class F>
void for_each_subset(int p, int r, F&& f) {
  std::vector<int> idx(static_cast<std::size_t>(r));
  for (int i = 0; i < r; ++i) idx[static_cast<std::size_t>(i)] = i;
  while (true) {
    f(idx);
    int i = r - 1;
    while (i >= 0 && idx[static_cast<std::size_t>(i)] == p - r + i) --i;
    if (i < 0) return;
    ++idx[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < r; ++j) idx[static_cast<std::size_t>(j)] = idx[static_cast<std::size_t>(j - 1)] + 1;
  }
}

}  // namespace

HPolytopeVertices h_polytope_vertices(const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in, double tol) {
  const int p = static_cast<int>(A_in.rows());
  const int k = static_cast<int>(A_in.cols());
  if (b_in.size() != p) {
    throw std::invalid_argument("h_polytope_vertices: A has " + std::to_string(p) + " rows, b " +
                                std::to_string(b_in.size()) + " entries");
  }
  if (k < 1 || k > 8) throw std::invalid_argument("h_polytope_vertices: dimension " + std::to_string(k) + " not in 1..8");
  if (!A_in.allFinite() || !b_in.allFinite()) throw std::invalid_argument("h_polytope_vertices: A or b not finite");
  if (!(tol > 0.0) || !std::isfinite(tol)) throw std::invalid_argument("h_polytope_vertices: tolerance must be > 0");
  if (binomial(p, k) + binomial(p, k - 1) > 1e6) {
    throw std::invalid_argument("h_polytope_vertices: " + std::to_string(p) + " constraints in " + std::to_string(k) +
                                "-D are too many subsets to enumerate");
  }
  // Unit-normal rows: a_i·y ≤ b_i becomes a distance test, the same
  // tolerance for every row.
  Eigen::MatrixXd A = A_in;
  Eigen::VectorXd b = b_in;
  for (int i = 0; i < p; ++i) {
    const double nrm = A.row(i).norm();
    if (!(nrm > 0.0)) throw std::invalid_argument("h_polytope_vertices: row " + std::to_string(i) + " of A is zero");
    A.row(i) /= nrm;
    b[i] /= nrm;
  }
  const double eps = tol * (1.0 + (p > 0 ? b.cwiseAbs().maxCoeff() : 0.0));

  HPolytopeVertices out;
  const auto feasible = [&](const Eigen::VectorXd& y) { return ((A * y - b).array() <= eps).all(); };

  // P = (P ∩ L⊥) + L with L = ker A, the lines P contains. With rank A < k,
  // P has no vertex and is unbounded unless empty, which the pointed part
  // P ∩ L⊥ decides (its constraints in coordinates of the row space of A).
  const Eigen::FullPivLU<Eigen::MatrixXd> lu_all(A);
  if (lu_all.rank() < k) {
    const int r = static_cast<int>(lu_all.rank());
    if (r == 0) {
      out.status = (b.array() >= -eps).all() ? HPolytopeStatus::kUnbounded : HPolytopeStatus::kEmpty;
      return out;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::MatrixXd U = svd.matrixV().leftCols(r);  // orthonormal basis of the row space
    const HPolytopeVertices reduced = h_polytope_vertices(A * U, b, tol);
    out.status = reduced.status == HPolytopeStatus::kEmpty ? HPolytopeStatus::kEmpty : HPolytopeStatus::kUnbounded;
    return out;
  }

  // Vertices: every k-subset of rows that is independent.
  Eigen::MatrixXd S(k, k);
  Eigen::VectorXd s(k);
  for_each_subset(p, k, [&](const std::vector<int>& idx) {
    for (int r = 0; r < k; ++r) {
      S.row(r) = A.row(idx[static_cast<std::size_t>(r)]);
      s[r] = b[idx[static_cast<std::size_t>(r)]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
    lu.setThreshold(1e-10);
    if (lu.rank() < k) return;
    const Eigen::VectorXd y = lu.solve(s);
    if (!y.allFinite() || !feasible(y)) return;
    for (const Eigen::VectorXd& v : out.vertices) {
      if ((v - y).norm() <= 10.0 * eps) return;  // a degenerate vertex met again
    }
    std::vector<int> act;
    const Eigen::VectorXd slack = A * y - b;
    for (int i = 0; i < p; ++i) {
      if (std::abs(slack[i]) <= 10.0 * eps) act.push_back(i);
    }
    out.vertices.push_back(y);
    out.active.push_back(std::move(act));
  });
  // rank A = k: a non-empty P is pointed and has at least one vertex.
  if (out.vertices.empty()) {
    out.status = HPolytopeStatus::kEmpty;
    return out;
  }

  // Recession cone: an extreme ray lies in the null space of k-1 independent
  // rows and satisfies A d ≤ 0 (either sign).
  bool unbounded = false;
  Eigen::MatrixXd R(std::max(k - 1, 1), k);
  for_each_subset(p, k - 1, [&](const std::vector<int>& idx) {
    if (unbounded) return;
    Eigen::VectorXd d;
    if (k == 1) {
      d = Eigen::VectorXd::Ones(1);
    } else {
      for (int r = 0; r < k - 1; ++r) R.row(r) = A.row(idx[static_cast<std::size_t>(r)]);
      Eigen::FullPivLU<Eigen::MatrixXd> lu(R.topRows(k - 1));
      lu.setThreshold(1e-10);
      if (lu.rank() < k - 1) return;
      d = lu.kernel().col(0);
      d.normalize();
    }
    const Eigen::VectorXd Ad = A * d;
    if ((Ad.array() <= tol).all() || ((-Ad).array() <= tol).all()) unbounded = true;
  });
  out.status = unbounded ? HPolytopeStatus::kUnbounded : HPolytopeStatus::kOk;
  return out;
}

}  // namespace stiffrt::core
