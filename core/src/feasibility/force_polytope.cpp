#include "stiffrt/core/feasibility/force_polytope.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "stiffrt/core/feasibility/polygon_geometry.hpp"

namespace stiffrt::core {

namespace {

constexpr double kFeasTol = 1e-9;

// Enumerates the vertices for a fixed dimension K (2 or 3) with fixed-size
// algebra: C(n, K) subsets of joints, one K x K inverse each, 2^K sign patterns.
template <int K>
void enumerate_vertices(const Eigen::MatrixXd& B, Polytope& out) {
  using MatK = Eigen::Matrix<double, K, K>;
  using VecK = Eigen::Matrix<double, K, 1>;
  const int n = static_cast<int>(B.rows());
  const double scale = B.cwiseAbs().maxCoeff();
  std::vector<VecK> found;
  std::vector<int> idx(K);
  for (int i = 0; i < K; ++i) idx[i] = i;
  const double det_floor = 1e-12 * std::pow(scale, K);
  while (true) {
    MatK S;
    for (int r = 0; r < K; ++r) S.row(r) = B.row(idx[r]);
    const double det = S.determinant();
    if (std::abs(det) > det_floor) {
      const MatK Sinv = S.inverse();
      for (int signs = 0; signs < (1 << K); ++signs) {
        VecK s;
        for (int r = 0; r < K; ++r) s[r] = (signs >> r) & 1 ? -1.0 : 1.0;
        const VecK y = Sinv * s;
        bool feasible = true;
        for (int j = 0; j < n && feasible; ++j) feasible = std::abs(B.row(j).dot(y)) <= 1.0 + kFeasTol;
        if (!feasible) continue;
        const double ytol = 1e-9 * (1.0 + y.norm());
        const bool dup = std::any_of(found.begin(), found.end(), [&](const VecK& f) { return (f - y).norm() < ytol; });
        if (!dup) found.push_back(y);
      }
    }
    // next K-subset of {0..n-1}
    int r = K - 1;
    while (r >= 0 && idx[r] == n - K + r) --r;
    if (r < 0) break;
    ++idx[r];
    for (int t = r + 1; t < K; ++t) idx[t] = idx[t - 1] + 1;
  }
  for (const VecK& y : found) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    v.head<K>() = y;
    std::vector<int> act;
    for (int j = 0; j < n; ++j) {
      const double c = B.row(j).dot(y);
      if (c >= 1.0 - 1e-7) act.push_back(2 * j);
      if (c <= -1.0 + 1e-7) act.push_back(2 * j + 1);
    }
    out.vertices.push_back(v);
    out.active.push_back(std::move(act));
  }
}

void measure_2d(Polytope& p) {
  std::vector<Eigen::Vector2d> v;
  for (const auto& x : p.vertices) v.push_back(x.head<2>());
  order_convex_polygon(v);
  p.measure = std::abs(polygon_area(v));
}

// Volume as the sum of pyramids from the origin over the faces; the face on
// constraint ±bᵢᵀy = 1 lies at distance 1/‖bᵢ‖ from the origin.
void faces_and_volume_3d(const Eigen::MatrixXd& B, Polytope& p) {
  const int n = static_cast<int>(B.rows());
  std::vector<Eigen::Vector3d> seen_planes;
  double volume = 0.0;
  for (int c = 0; c < 2 * n; ++c) {
    const Eigen::Vector3d b = (c % 2 == 0 ? 1.0 : -1.0) * B.row(c / 2).transpose();
    const double bn = b.norm();
    if (!(bn > 0.0)) continue;
    const Eigen::Vector3d foot = b / (bn * bn);  // closest point of the plane
    if (std::any_of(seen_planes.begin(), seen_planes.end(),
                    [&](const Eigen::Vector3d& s) { return (s - foot).norm() < 1e-9 * foot.norm(); })) {
      continue;  // a second joint with the same constraint plane
    }
    seen_planes.push_back(foot);
    std::vector<int> face;
    for (int k = 0; k < static_cast<int>(p.vertices.size()); ++k) {
      if (std::abs(b.dot(p.vertices[k]) - 1.0) < 1e-7) face.push_back(k);
    }
    if (face.size() < 3) continue;
    const Eigen::Vector3d nrm = b / bn;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k : face) centre += p.vertices[k];
    centre /= static_cast<double>(face.size());
    const Eigen::Vector3d e1 = (p.vertices[face[0]] - centre).normalized();
    const Eigen::Vector3d e2 = nrm.cross(e1);
    std::sort(face.begin(), face.end(), [&](int a, int bb) {
      const Eigen::Vector3d da = p.vertices[a] - centre, db = p.vertices[bb] - centre;
      return std::atan2(da.dot(e2), da.dot(e1)) < std::atan2(db.dot(e2), db.dot(e1));
    });
    double area = 0.0;
    for (std::size_t i = 0; i < face.size(); ++i) {
      const Eigen::Vector3d a = p.vertices[face[i]] - centre;
      const Eigen::Vector3d bb = p.vertices[face[(i + 1) % face.size()]] - centre;
      area += 0.5 * nrm.dot(a.cross(bb));
    }
    volume += area / bn / 3.0;
    p.faces.push_back(std::move(face));
  }
  p.measure = volume;
}

Eigen::MatrixXd section(const Eigen::MatrixXd& B, const std::vector<int>& axes, const char* what) {
  if (axes.empty()) return B;
  Eigen::MatrixXd S(B.rows(), static_cast<Eigen::Index>(axes.size()));
  for (std::size_t k = 0; k < axes.size(); ++k) {
    if (axes[k] < 0 || axes[k] >= B.cols()) {
      std::ostringstream os;
      os << what << ": section axis " << axes[k] << " is outside the task space of dimension " << B.cols();
      throw std::invalid_argument(os.str());
    }
    S.col(static_cast<Eigen::Index>(k)) = B.col(axes[k]);
  }
  return S;
}

Eigen::VectorXd scaling(const JointVector& lim, int n, const char* what) {
  if (lim.size() != n) {
    std::ostringstream os;
    os << what << ": " << lim.size() << " torque limits for " << n << " joints";
    throw std::invalid_argument(os.str());
  }
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) {
    if (!(lim[i] > 0.0) || !std::isfinite(lim[i])) {
      std::ostringstream os;
      os << what << ": torque limit of joint " << i + 1 << " is " << lim[i] << "; expected > 0 and finite";
      throw std::invalid_argument(os.str());
    }
    w[i] = 1.0 / lim[i];
  }
  return w;
}

}  // namespace

Polytope box_preimage_polytope(const Eigen::MatrixXd& B) {
  const int k = static_cast<int>(B.cols());
  if (k != 2 && k != 3) {
    throw std::invalid_argument("polytope: dimension " + std::to_string(k) +
                                " is not supported; expected 2 or 3 (take a section of a 6-D task)");
  }
  if (!B.allFinite()) throw std::invalid_argument("polytope: matrix has NaN or inf entries");
  Eigen::FullPivLU<Eigen::MatrixXd> lu(B);
  lu.setThreshold(1e-10);
  if (lu.rank() < k) {
    throw std::invalid_argument("polytope: rank " + std::to_string(lu.rank()) + " < " + std::to_string(k) +
                                ": the region is unbounded (singular configuration)");
  }
  Polytope p;
  p.dim = k;
  if (k == 2) {
    enumerate_vertices<2>(B, p);
    measure_2d(p);
  } else {
    enumerate_vertices<3>(B, p);
    faces_and_volume_3d(B, p);
  }
  return p;
}

Polytope force_polytope(const TaskJacobian& J, const JointVector& torque_limits_Nm, const std::vector<int>& axes) {
  const Eigen::VectorXd w = scaling(torque_limits_Nm, static_cast<int>(J.cols()), "force polytope");
  const Eigen::MatrixXd B = w.asDiagonal() * Eigen::MatrixXd(J.transpose());  // Wτ Jᵀ
  return box_preimage_polytope(section(B, axes, "force polytope"));
}

Polytope sfp_polytope(const TaskJacobian& J, const TaskMatrix& Kc, const JointVector& torque_limits_Nm,
                      const std::vector<int>& axes) {
  if (Kc.rows() != J.rows() || Kc.cols() != J.rows()) {
    throw std::invalid_argument("SFP: stiffness is " + std::to_string(Kc.rows()) + "x" + std::to_string(Kc.cols()) +
                                " for a task of dimension " + std::to_string(J.rows()));
  }
  const Eigen::VectorXd w = scaling(torque_limits_Nm, static_cast<int>(J.cols()), "SFP");
  const Eigen::MatrixXd B = w.asDiagonal() * Eigen::MatrixXd(J.transpose()) * Eigen::MatrixXd(Kc);  // Wτ Jᵀ Kc
  return box_preimage_polytope(section(B, axes, "SFP"));
}

Ellipsoid force_ellipsoid(const TaskJacobian& J, const JointVector& torque_limits_Nm) {
  const Eigen::VectorXd w = scaling(torque_limits_Nm, static_cast<int>(J.cols()), "force ellipsoid");
  const Eigen::MatrixXd JW = Eigen::MatrixXd(J) * w.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JW * JW.transpose());  // eq. (4)
  const int m = static_cast<int>(J.rows());
  Ellipsoid e;
  e.axes = eig.eigenvectors();
  e.semi_axes.resize(m);
  const double tol = 1e-14 * eig.eigenvalues()[m - 1];
  for (int i = 0; i < m; ++i) {
    const double l = eig.eigenvalues()[i];
    e.semi_axes[i] = l > tol && l > 0.0 ? 1.0 / std::sqrt(l) : std::numeric_limits<double>::infinity();
  }
  return e;
}

}  // namespace stiffrt::core
