#pragma once
// Closed-form planar n-link arm (revolute joints about z, link lengths L) for
// the feasibility tests: FK, Jacobian, ∂(Jᵀ u)/∂q, and 2-link inverse
// kinematics. Written from the textbook formulas, independent of the library.
#include <cmath>
#include <vector>

#include "stiffrt/core/model/types.hpp"

namespace stiffrt::test {

struct PlanarArm {
  std::vector<double> L;

  int n() const { return static_cast<int>(L.size()); }

  // Absolute link angle θ_k = q_0 + … + q_k.
  std::vector<double> theta(const core::JointVector& q) const {
    std::vector<double> t(L.size());
    double s = 0.0;
    for (int k = 0; k < n(); ++k) t[k] = (s += q[k]);
    return t;
  }

  core::TaskVector fk(const core::JointVector& q) const {
    const auto t = theta(q);
    core::TaskVector x = core::TaskVector::Zero(2);
    for (int k = 0; k < n(); ++k) {
      x[0] += L[k] * std::cos(t[k]);
      x[1] += L[k] * std::sin(t[k]);
    }
    return x;
  }

  // J_{x,i} = −Σ_{k≥i} L_k sin θ_k, J_{y,i} = Σ_{k≥i} L_k cos θ_k.
  core::TaskJacobian jacobian(const core::JointVector& q) const {
    const auto t = theta(q);
    core::TaskJacobian J = core::TaskJacobian::Zero(2, n());
    for (int i = 0; i < n(); ++i)
      for (int k = i; k < n(); ++k) {
        J(0, i) -= L[k] * std::sin(t[k]);
        J(1, i) += L[k] * std::cos(t[k]);
      }
    return J;
  }

  // (∂(Jᵀ u)/∂q)_{ij} = u_x ∂J_{x,i}/∂q_j + u_y ∂J_{y,i}/∂q_j with
  // ∂J_{x,i}/∂q_j = −Σ_{k≥max(i,j)} L_k cos θ_k, ∂J_{y,i}/∂q_j = −Σ_{k≥max(i,j)} L_k sin θ_k.
  core::JointMatrix dJtu_dq(const core::JointVector& q, const core::TaskVector& u) const {
    const auto t = theta(q);
    core::JointMatrix D = core::JointMatrix::Zero(n(), n());
    for (int i = 0; i < n(); ++i)
      for (int j = 0; j < n(); ++j)
        for (int k = std::max(i, j); k < n(); ++k) D(i, j) -= L[k] * (u[0] * std::cos(t[k]) + u[1] * std::sin(t[k]));
    return D;
  }

  // 2-link inverse kinematics on the elbow branch with the sign of q2 given.
  core::JointVector ik2(const core::TaskVector& x, double elbow_sign) const {
    const double c2 = (x.squaredNorm() - L[0] * L[0] - L[1] * L[1]) / (2.0 * L[0] * L[1]);
    const double q2 = elbow_sign * std::acos(std::max(-1.0, std::min(1.0, c2)));
    const double q1 = std::atan2(x[1], x[0]) - std::atan2(L[1] * std::sin(q2), L[0] + L[1] * std::cos(q2));
    core::JointVector q(2);
    q << q1, q2;
    return q;
  }
};

inline double deg(double d) { return d * M_PI / 180.0; }

// A two-link configuration given in degrees.
inline core::JointVector q2(double a_deg, double b_deg) {
  core::JointVector q(2);
  q << deg(a_deg), deg(b_deg);
  return q;
}

// The paper's Fig. 1 example: L = 0.14, 0.12 m, |τ1| ≤ 3, |τ2| ≤ 2 N·m,
// Kc = [[1, 0.2], [0.2, 2]] kN/m.
inline core::TaskMatrix paper_kc() {
  core::TaskMatrix K(2, 2);
  K << 1000.0, 200.0, 200.0, 2000.0;
  return K;
}
inline core::JointVector paper_limits() {
  core::JointVector l(2);
  l << 3.0, 2.0;
  return l;
}

}  // namespace stiffrt::test
