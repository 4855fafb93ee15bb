#pragma once
// Private to the SFR march (sfr.cpp, sfr_bracketed_march.cpp): the factored
// redundancy resolution of a march step and the per-region march context.
// Analysis only (allocates, throws std::invalid_argument through bad()).
#include <cmath>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core::sfr_detail {

// Distance from the ray (m, rad) below which a direct-torque equilibrium is
// taken as on it.
inline constexpr double kTrackTolerance = 1e-9;

[[noreturn]] void bad(const std::string& what);


// The resolution matrix P (n x m) of a march step, kept factored: P = B G⁻¹
// with B = Jᵀ, G = J Jᵀ (Moore–Penrose, J⁺) or B = M⁻¹ Jᵀ, G = J M⁻¹ Jᵀ
// (dynamically consistent, J̃ of eq. (11)). The march only ever applies P to
// a vector (a step's task error, the margin's direction), so G is factored
// once per configuration and each P v is a solve with G plus B y, instead of
// forming G⁻¹ and P = B G⁻¹ (for the 6-D task that was most of the march).
class Resolution {
 public:
  // B (n x m) and the factored G = J B for the configuration of J; false
  // when G is (nearly) singular (J loses rank). B is Jᵀ or M⁻¹ Jᵀ (an
  // expression, so that Jᵀ is copied once, into the member).
  template <typename BExpr>
  bool factor(const TaskJacobian& J, const BExpr& B_in) {
    m_ = static_cast<int>(J.rows());
    B_ = B_in;
    const JointTaskMatrix& B = B_;
    if (m_ == 6) return cholesky6(J);
    G_.noalias() = J * B;
    const TaskMatrix& G = G_;
    const double tr = G.trace();
    if (!(tr > 0.0)) return false;
    switch (m_) {
      case 1:
        Ginv_.resize(1, 1);
        Ginv_(0, 0) = 1.0 / G(0, 0);
        break;
      case 2:
        if (!closed_form_inverse<Eigen::Matrix2d>(G, tr)) return false;
        break;
      case 3:
        if (!closed_form_inverse<Eigen::Matrix3d>(G, tr)) return false;
        break;
      default:
        llt_.compute(G);
        if (llt_.info() != Eigen::Success) return false;
        return well_conditioned(llt_.matrixLLT().diagonal());
    }
    // m ≤ 3: P itself is as cheap to form as to apply in factors.
    P_.noalias() = B * Ginv_;
    return true;
  }

  // dq = P e = B G⁻¹ e.
  void apply(const TaskVector& e, JointVector& dq) const {
    const int n = static_cast<int>(B_.rows());
    if (m_ == 6) {
      Vec6 y;
      solve6(e, y);
      dq.resize(n);
      for (int i = 0; i < n; ++i) {
        double a = 0.0;
        for (int r = 0; r < 6; ++r) a += B_(i, r) * y[r];
        dq[i] = a;
      }
    } else if (m_ <= 3) {
      dq.noalias() = P_ * e;
    } else {
      const TaskVector y = llt_.solve(e);
      dq.noalias() = B_ * y;
    }
  }

 private:
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  using Vec6 = Eigen::Matrix<double, 6, 1>;

  // Cheap conditioning test from the Cholesky diagonal (rcond's L1 estimate
  // costs as much as the factorisation): the ratio² bounds how far G is from
  // losing rank.
  template <typename Diag>
  static bool well_conditioned(const Diag& d) {
    const double ratio = d.minCoeff() / d.maxCoeff();
    return ratio * ratio > 1e-12;
  }

  // m ≤ 3 (the planar and 3-D march's hot path): closed-form inverse.
  template <typename Mat>
  bool closed_form_inverse(const TaskMatrix& G, double tr) {
    const Mat Gf = G;
    const double det = Gf.determinant();
    if (!(det > 1e-12 * std::pow(tr, Mat::RowsAtCompileTime))) return false;
    Ginv_ = Gf.inverse();
    return true;
  }

  // m = 6 (the 6-D task): the lower triangle of G = J B and its square-root
  // free Cholesky factorisation G = L D Lᵀ (unit lower L) in fixed-size loops
  // the compiler unrolls. Without the square roots the pivot chain is one
  // division per column (the factorisation is latency-bound at this size).
  // The same tests as the general branch: trace > 0, every pivot > 0, and
  // the Cholesky diagonal ratio (min/max)² > 1e-12, i.e. d_min/d_max > 1e-12.
  bool cholesky6(const TaskJacobian& J) {
    const int n = static_cast<int>(J.cols());
    Mat6 G;
    for (int c = 0; c < 6; ++c) {
      for (int r = c; r < 6; ++r) {
        double a = 0.0;
        for (int k = 0; k < n; ++k) a += J(r, k) * B_(k, c);
        G(r, c) = a;
      }
    }
    if (!(G.trace() > 0.0)) return false;
    Vec6 d;
    for (int j = 0; j < 6; ++j) {
      // W(i, k) = L(i, k) d_k for k < j, kept in the upper triangle of L6_.
      double dj = G(j, j);
      for (int k = 0; k < j; ++k) dj -= L6_(j, k) * L6_(k, j);
      if (!(dj > 0.0)) return false;
      d[j] = dj;
      inv_d6_[j] = 1.0 / dj;
      for (int i = j + 1; i < 6; ++i) {
        double a = G(i, j);
        for (int k = 0; k < j; ++k) a -= L6_(i, k) * L6_(k, j);
        L6_(j, i) = a;                // L(i, j) d_j
        L6_(i, j) = a * inv_d6_[j];   // L(i, j)
      }
    }
    return d.minCoeff() / d.maxCoeff() > 1e-12;
  }

  // y = G⁻¹ e = L⁻ᵀ D⁻¹ L⁻¹ e.
  void solve6(const TaskVector& e, Vec6& y) const {
    for (int i = 0; i < 6; ++i) {  // L w = e
      double a = e[i];
      for (int j = 0; j < i; ++j) a -= L6_(i, j) * y[j];
      y[i] = a;
    }
    for (int i = 5; i >= 0; --i) {  // Lᵀ y = D⁻¹ w
      double a = y[i] * inv_d6_[i];
      for (int j = i + 1; j < 6; ++j) a -= L6_(j, i) * y[j];
      y[i] = a;
    }
  }

  int m_ = 0;
  JointTaskMatrix B_;  // n x m: Jᵀ or M⁻¹ Jᵀ
  TaskMatrix G_;       // m ≠ 6: J B
  TaskMatrix Ginv_;    // m ≤ 3
  JointTaskMatrix P_;  // m ≤ 3: B G⁻¹
  Mat6 L6_;            // m = 6: L below the diagonal, L D above it
  Vec6 inv_d6_;        // m = 6: 1 / D
  Eigen::LLT<TaskMatrix> llt_;  // other m
};

// Everything a march needs that does not change from ray to ray.
struct MarchContext {
  // Checks the inputs (bad() names what is wrong) and evaluates the start pose.
  MarchContext(const RobotModel& mdl, const JointVector& q_start, const TaskMatrix& K, const SfrOptions& opt);

  // Task error from the current configuration in ws to the point s along d.
  void task_error(const TaskVector& d, double s, TaskVector& e) const;

  // Kinematics at q (and M for the dynamically consistent resolution), then
  // the factored resolution. False if J loses rank.
  bool update(const JointVector& q);

  // dq = P e for the configuration of the last update().
  void resolve(const TaskVector& e, JointVector& dq) const { resolution.apply(e, dq); }

  const RobotModel& model;
  JointVector q0;
  TaskMatrix Kc;
  SfrOptions options;
  Workspace ws;
  TaskVector f0;
  JointVector limits;
  TaskVector x0;
  Eigen::Matrix3d R0;
  JointVector tau0;
  Resolution resolution;  // P at the last update()
};

// The bracketed march (sfr_bracketed_march.cpp): coarse steps no longer than
// a curvature-safe bound bracket the first torque crossing, then a
// safeguarded bisection refines it.
SfrRay bracketed_march(MarchContext& c, const TaskVector& unit_direction);

}  // namespace stiffrt::core::sfr_detail
