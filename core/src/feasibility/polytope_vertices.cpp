#include "stiffrt/core/feasibility/polytope_vertices.hpp"

#include <algorithm>
#include <initializer_list>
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

// The checks of h_polytope_vertices' arguments (the header's contract).
void check_arguments(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double tol) {
  const int p = static_cast<int>(A.rows());
  const int k = static_cast<int>(A.cols());
  if (b.size() != p) {
    throw std::invalid_argument("h_polytope_vertices: A has " + std::to_string(p) + " rows, b " +
                                std::to_string(b.size()) + " entries");
  }
  if (k < 1 || k > 8) throw std::invalid_argument("h_polytope_vertices: dimension " + std::to_string(k) + " not in 1..8");
  if (!A.allFinite() || !b.allFinite()) throw std::invalid_argument("h_polytope_vertices: A or b not finite");
  if (!(tol > 0.0) || !std::isfinite(tol)) throw std::invalid_argument("h_polytope_vertices: tolerance must be > 0");
  if (binomial(p, k) + binomial(p, k - 1) > 1e6) {
    throw std::invalid_argument("h_polytope_vertices: " + std::to_string(p) + " constraints in " + std::to_string(k) +
                                "-D are too many subsets to enumerate");
  }
}

// A y <= b with unit-normal rows: a_i·y ≤ b_i becomes a distance test, the
// same tolerance for every row.
struct UnitRows {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  double tol = 0.0;
  // L, the nearest facet's distance (0 when every b_i is 0).
  double floor_dist = 0.0;

  // Row i is tested at tol · max(|b_i|, ‖y‖∞, L): relative to its own offset
  // and to the rounding of a_i·y, never to the farthest row's offset (one far
  // facet - a joint whose column is nearly zero - would otherwise widen every
  // test until points outside P pass). L keeps a vertex at the origin from a
  // zero tolerance.
  double row_tol(int i, double y_size) const { return tol * std::max({std::abs(b[i]), y_size, floor_dist}); }

  bool feasible(const Eigen::VectorXd& y) const {
    const double y_size = y.cwiseAbs().maxCoeff();
    const Eigen::VectorXd slack = A * y - b;
    for (int i = 0; i < static_cast<int>(A.rows()); ++i) {
      if (slack[i] > row_tol(i, y_size)) return false;
    }
    return true;
  }
};

UnitRows unit_rows(const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in, double tol) {
  const int p = static_cast<int>(A_in.rows());
  UnitRows u;
  u.A = A_in;
  u.b = b_in;
  u.tol = tol;
  for (int i = 0; i < p; ++i) {
    const double nrm = u.A.row(i).norm();
    if (!(nrm > 0.0)) throw std::invalid_argument("h_polytope_vertices: row " + std::to_string(i) + " of A is zero");
    u.A.row(i) /= nrm;
    u.b[i] /= nrm;
  }
  for (int i = 0; i < p; ++i) {
    const double d = std::abs(u.b[i]);
    if (d > 0.0 && (u.floor_dist == 0.0 || d < u.floor_dist)) u.floor_dist = d;
  }
  return u;
}

// rank A = r < k: P = (P ∩ L⊥) + L with L = ker A, the lines P contains. P
// has no vertex and is unbounded unless empty, which the pointed part P ∩ L⊥
// decides (its constraints in coordinates of the row space of A).
HPolytopeStatus rank_deficient_status(const UnitRows& u, int r) {
  if (r == 0) {
    const bool origin_ok = (u.b.array() >= -u.tol * std::max(u.floor_dist, 1e-300)).all();
    return origin_ok ? HPolytopeStatus::kUnbounded : HPolytopeStatus::kEmpty;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(u.A, Eigen::ComputeFullV);
  const Eigen::MatrixXd U = svd.matrixV().leftCols(r);  // orthonormal basis of the row space
  const HPolytopeVertices reduced = h_polytope_vertices(u.A * U, u.b, u.tol);
  return reduced.status == HPolytopeStatus::kEmpty ? HPolytopeStatus::kEmpty : HPolytopeStatus::kUnbounded;
}

// Vertices: every k-subset of rows that is independent, solved, kept when
// feasible and not met before; with the rows active at each.
void enumerate_vertices(const UnitRows& u, HPolytopeVertices& out) {
  const Eigen::MatrixXd& A = u.A;
  const Eigen::VectorXd& b = u.b;
  const int p = static_cast<int>(A.rows());
  const int k = static_cast<int>(A.cols());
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
    if (!y.allFinite() || !u.feasible(y)) return;
    const double y_size = y.cwiseAbs().maxCoeff();
    for (const Eigen::VectorXd& v : out.vertices) {
      // a degenerate vertex met again
      if ((v - y).norm() <= 10.0 * u.tol * std::max({v.cwiseAbs().maxCoeff(), y_size, u.floor_dist})) return;
    }
    std::vector<int> act;
    const Eigen::VectorXd slack = A * y - b;
    for (int i = 0; i < p; ++i) {
      if (std::abs(slack[i]) <= 10.0 * u.row_tol(i, y_size)) act.push_back(i);
    }
    out.vertices.push_back(y);
    out.active.push_back(std::move(act));
  });
}

// Recession cone: an extreme ray lies in the null space of k-1 independent
// rows and satisfies A d ≤ 0 (either sign).
bool has_recession_ray(const UnitRows& u) {
  const Eigen::MatrixXd& A = u.A;
  const int p = static_cast<int>(A.rows());
  const int k = static_cast<int>(A.cols());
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
    if ((Ad.array() <= u.tol).all() || ((-Ad).array() <= u.tol).all()) unbounded = true;
  });
  return unbounded;
}

}  // namespace

HPolytopeVertices h_polytope_vertices(const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in, double tol) {
  check_arguments(A_in, b_in, tol);
  const UnitRows u = unit_rows(A_in, b_in, tol);
  HPolytopeVertices out;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu_all(u.A);
  if (lu_all.rank() < A_in.cols()) {
    out.status = rank_deficient_status(u, static_cast<int>(lu_all.rank()));
    return out;
  }
  enumerate_vertices(u, out);
  // rank A = k: a non-empty P is pointed and has at least one vertex.
  if (out.vertices.empty()) {
    out.status = HPolytopeStatus::kEmpty;
    return out;
  }
  out.status = has_recession_ray(u) ? HPolytopeStatus::kUnbounded : HPolytopeStatus::kOk;
  return out;
}

}  // namespace stiffrt::core
