#include "stiffrt/core/feasibility/sfr.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "stiffrt/core/model/dynamics.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core {

const char* to_string(RedundancyResolution r) {
  return r == RedundancyResolution::kMoorePenrose ? "moore-penrose" : "dynamically-consistent";
}

namespace {

// Distance from the ray (m, rad) below which a direct-torque equilibrium is
// taken as on it.
constexpr double kTrackTolerance = 1e-9;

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

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("SFR: " + what); }

// Everything a march needs that does not change from ray to ray.
struct MarchContext {
  MarchContext(const RobotModel& mdl, const JointVector& q_start, const TaskMatrix& K, const SfrOptions& opt)
      : model(mdl), q0(q_start), Kc(K), options(opt), ws(mdl) {
    const int n = model.dof();
    const int m = model.task_dim();
    if (q0.size() != n) bad("pose has " + std::to_string(q0.size()) + " joint angles; the model has " + std::to_string(n));
    if (!q0.allFinite()) bad("pose has NaN or inf entries");
    if (Kc.rows() != m || Kc.cols() != m) {
      bad("stiffness is " + std::to_string(Kc.rows()) + "x" + std::to_string(Kc.cols()) + "; expected " +
          std::to_string(m) + "x" + std::to_string(m));
    }
    const FeasibilityStatus ks = check_stiffness(Kc);
    if (ks != FeasibilityStatus::kOk) bad(std::string("stiffness: ") + to_string(ks));
    if (!(options.step_m > 0.0) || !std::isfinite(options.step_m)) bad("step " + std::to_string(options.step_m) + " must be > 0");
    if (!(options.max_extent_m > 0.0)) bad("max_extent must be > 0");
    if (options.adaptive && !(options.adaptive_fraction > 0.0 && options.max_step_m >= options.step_m)) {
      bad("adaptive step needs adaptive_fraction > 0 and max_step >= step");
    }
    f0 = options.f0.size() == 0 ? TaskVector::Zero(m) : options.f0;
    if (f0.size() != m || !f0.allFinite()) bad("initial force must have " + std::to_string(m) + " finite entries");
    limits = model.torque_limits();
    forward_kinematics(model, q0, ws);
    task_jacobian(model, ws);
    x0 = ws.x;
    R0 = ws.X_W_tool.linear();
    tau0.noalias() = ws.J.transpose() * f0;
    TaskMatrix JJt = ws.J * ws.J.transpose();
    Eigen::LLT<TaskMatrix> llt(JJt);
    if (llt.info() != Eigen::Success || !(llt.rcond() > 1e-12)) bad("the start pose is singular (J Jᵀ is not invertible)");
  }

  // Task error from the current configuration in ws to the point s along d.
  void task_error(const TaskVector& d, double s, TaskVector& e) const {
    const int m = model.task_dim();
    e.resize(m);
    if (model.task == TaskSpace::kPose6D) {
      e.head<3>() = x0.head<3>() + s * d.head<3>() - ws.x.head<3>();
      const Eigen::Vector3d w = s * d.tail<3>();
      const double angle = w.norm();
      Eigen::Matrix3d R_target = R0;
      if (angle > 0.0) R_target = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * R0;
      const Eigen::AngleAxisd err(R_target * ws.X_W_tool.linear().transpose());
      e.tail<3>() = err.angle() * err.axis();
    } else {
      e = x0 + s * d - ws.x;
    }
  }

  // Kinematics at q (and M for the dynamically consistent resolution), then
  // the factored resolution. False if J loses rank.
  bool update(const JointVector& q) {
    if (options.resolution == RedundancyResolution::kDynamicallyConsistent) mass_matrix(model, q, ws);
    forward_kinematics(model, q, ws);
    task_jacobian(model, ws);
    if (options.resolution == RedundancyResolution::kMoorePenrose) return resolution.factor(ws.J, ws.J.transpose());
    Eigen::LLT<JointMatrix> Mllt(ws.M);
    if (Mllt.info() != Eigen::Success) return false;
    JointTaskMatrix MinvJt = ws.J.transpose();
    Mllt.solveInPlace(MinvJt);
    return resolution.factor(ws.J, MinvJt);
  }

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

SfrRay march(MarchContext& c, const TaskVector& direction) {
  const int m = c.model.task_dim();
  const int n = c.model.dof();
  if (direction.size() != m) bad("direction has " + std::to_string(direction.size()) + " entries; expected " + std::to_string(m));
  if (!direction.allFinite()) bad("direction has NaN or inf entries");
  const double dn = direction.norm();
  if (!(dn > 1e-12)) bad("direction has zero length");
  const SfrOptions& o = c.options;
  SfrRay ray;
  ray.direction = direction / dn;
  const TaskVector& d = ray.direction;
  const TaskVector Kd = c.Kc * d;

  // q, tau, f, s: the last accepted point of the march. q_ws: the
  // configuration c.ws and c.resolution describe (q, except while a direct-torque
  // crossing is refined from the far end of the bracket).
  JointVector q = c.q0, q_ws = c.q0, tau = c.tau0, tau_next(n), dq(n);
  TaskVector f = c.f0, e(m);
  double s = 0.0;
  auto record = [&](double at, const JointVector& qq, const JointVector& tt) {
    if (o.record_trace) ray.trace.push_back({at, qq, tt});
  };
  auto finish = [&](double at, const JointVector& qq, const JointVector& tt, int joint, FeasibilityStatus st) {
    ray.extent_m = at;
    ray.q_end = qq;
    ray.tau_end_Nm = tt;
    ray.saturating_joint = joint;
    ray.status = st;
    record(at, qq, tt);
    return ray;
  };
  for (int i = 0; i < n; ++i) {
    if (std::abs(tau[i]) >= c.limits[i]) return finish(0.0, q, tau, i, FeasibilityStatus::kOk);
  }
  if (!c.update(q)) return finish(0.0, q, tau, -1, FeasibilityStatus::kSingular);
  record(0.0, q, tau);
  const bool need_dJtf = o.load_term && o.torque_update == SfrTorqueUpdate::kIncremental;
  double forced_h = 0.0;  // > 0: the next step's length (crossing refinement)
  int refinements = 0;
  while (true) {
    if (need_dJtf || (o.adaptive && forced_h == 0.0)) jacobian_transpose_force_derivative(c.model, f, c.ws);
    double h = o.step_m;
    if (forced_h > 0.0) {
      h = forced_h;
      forced_h = 0.0;
    } else if (o.adaptive) {
      SfrMargin mg;
      c.resolve(d, dq);  // joint motion per unit s along d
      const FeasibilityStatus st = predicted_sfr_margin_for_motion(c.ws.J, c.Kc, c.limits, tau, d, &c.ws.dJtf_dq, &dq, mg);
      h = st == FeasibilityStatus::kOk ? std::clamp(o.adaptive_fraction * mg.margin_m, o.step_m, o.max_step_m)
                                       : o.max_step_m;
    }
    if (s >= o.max_extent_m) return finish(s, q, tau, -1, FeasibilityStatus::kUnbounded);
    h = std::min(h, o.max_extent_m - s);
    const double s_next = s + h;
    c.task_error(d, s_next, e);  // h·d plus the drift from the ray so far
    c.resolve(e, dq);
    if (o.torque_update == SfrTorqueUpdate::kIncremental) {
      tau_next = tau;
      tau_next.noalias() += c.ws.J.transpose() * (h * Kd);  // eq. (3), first term
      if (o.load_term) tau_next.noalias() += c.ws.dJtf_dq * dq;  // eq. (3), load term
    }
    JointVector q_next = q_ws + dq;
    const TaskVector f_next = f + h * Kd;
    if (!c.update(q_next)) return finish(s, q, tau, -1, FeasibilityStatus::kSingular);
    // Near a singularity (the ray leaving the reachable workspace) the
    // resolved step stops tracking the ray: stop there and say so.
    c.task_error(d, s_next, e);
    if (!(e.norm() <= 0.5 * h + 1e-9)) return finish(s, q, tau, -1, FeasibilityStatus::kSingular);
    if (o.torque_update == SfrTorqueUpdate::kDirect) {
      // The direct torque is only as good as the equilibrium it is evaluated
      // at: a few Newton corrections put a long step's end back on the ray.
      for (int k = 0; k < 4 && e.norm() > kTrackTolerance; ++k) {
        c.resolve(e, dq);
        q_next += dq;
        if (!c.update(q_next)) return finish(s, q, tau, -1, FeasibilityStatus::kSingular);
        c.task_error(d, s_next, e);
      }
      tau_next.noalias() = c.ws.J.transpose() * f_next;
    }
    ++ray.steps;
    // First joint to cross its limit within this step (linear in the step).
    double t_best = 2.0;
    int j_best = -1;
    for (int i = 0; i < n; ++i) {
      if (std::abs(tau_next[i]) < c.limits[i]) continue;
      const double target = tau_next[i] > 0.0 ? c.limits[i] : -c.limits[i];
      const double t = (target - tau[i]) / (tau_next[i] - tau[i]);
      if (t < t_best) {
        t_best = t;
        j_best = i;
      }
    }
    // A long adaptive step that crosses a limit is not trusted to linear
    // interpolation: redo it as a short step to the interpolated crossing
    // (secant refinement, quadratic in the step), then interpolate.
    // Done refining once the crossing lies within the last step_m of the
    // step: the interpolation error is then of the order of that span.
    const bool crossing_at_end = (1.0 - std::clamp(t_best, 0.0, 1.0)) * h <= o.step_m;
    if (j_best >= 0 && o.adaptive && h > 2.0 * o.step_m && refinements < 4 && !crossing_at_end) {
      ++refinements;
      forced_h = std::max(o.step_m, std::clamp(t_best, 0.0, 1.0) * h * (1.0 + 1e-6));
      if (o.torque_update == SfrTorqueUpdate::kDirect) {
        // The direct torque depends only on the equilibrium on the ray, not
        // on the path to it: track back from the step's end (already close)
        // instead of re-evaluating the kinematics at q.
        q_ws = q_next;
      } else {
        if (!c.update(q)) return finish(s, q, tau, -1, FeasibilityStatus::kSingular);
        q_ws = q;
      }
      continue;
    }
    if (j_best >= 0) {
      const double t = std::clamp(t_best, 0.0, 1.0);
      return finish(s + t * h, q + t * (q_next - q), tau + t * (tau_next - tau), j_best, FeasibilityStatus::kOk);
    }
    tau = tau_next;
    q = q_next;
    q_ws = q_next;
    f = f_next;
    s = s_next;
    record(s, q, tau);
  }
}

void summarise(SfrRegion& r) {
  r.min_extent_m = std::numeric_limits<double>::infinity();
  r.max_extent_m = 0.0;
  for (int i = 0; i < static_cast<int>(r.rays.size()); ++i) {
    const double e = r.rays[i].extent_m;
    if (e < r.min_extent_m) {
      r.min_extent_m = e;
      r.min_ray = i;
    }
    if (e > r.max_extent_m) {
      r.max_extent_m = e;
      r.max_ray = i;
    }
  }
}

void check_axes(const RobotModel& model, const std::vector<int>& axes, std::size_t want) {
  if (axes.size() != want) bad("expected " + std::to_string(want) + " task axes, got " + std::to_string(axes.size()));
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (axes[i] < 0 || axes[i] >= model.task_dim()) {
      bad("task axis " + std::to_string(axes[i]) + " outside the task space of dimension " +
          std::to_string(model.task_dim()));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (axes[i] == axes[j]) bad("task axis " + std::to_string(axes[i]) + " given twice");
    }
  }
}

}  // namespace

SfrRay sfr_march(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc,
                 const TaskVector& direction, const SfrOptions& options) {
  MarchContext c(model, q0, Kc, options);
  return march(c, direction);
}

SfrRegion sfr_region_plane(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, int count,
                           const std::vector<int>& axes, const SfrOptions& options) {
  check_axes(model, axes, 2);
  MarchContext c(model, q0, Kc, options);
  SfrRegion r;
  r.dim = 2;
  r.axes = axes;
  r.rays.reserve(static_cast<std::size_t>(std::max(count, 0)));
  std::vector<Eigen::Vector2d> boundary;
  boundary.reserve(r.rays.capacity());
  for (const Eigen::Vector2d& u : circle_directions(count)) {
    TaskVector d = TaskVector::Zero(model.task_dim());
    d[axes[0]] = u.x();
    d[axes[1]] = u.y();
    r.rays.push_back(march(c, d));
    boundary.push_back(r.rays.back().extent_m * u);
  }
  r.measure = polygon_area(boundary);  // directions are ordered counter-clockwise
  summarise(r);
  return r;
}

SfrRegion sfr_region_3d(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, int count,
                        const std::vector<int>& axes, const SfrOptions& options) {
  check_axes(model, axes, 3);
  MarchContext c(model, q0, Kc, options);
  SfrRegion r;
  r.dim = 3;
  r.axes = axes;
  r.rays.reserve(static_cast<std::size_t>(std::max(count, 0)));
  std::vector<double> radii;
  radii.reserve(r.rays.capacity());
  for (const Eigen::Vector3d& u : fibonacci_sphere(count)) {
    TaskVector d = TaskVector::Zero(model.task_dim());
    for (int k = 0; k < 3; ++k) d[axes[k]] = u[k];
    r.rays.push_back(march(c, d));
    radii.push_back(r.rays.back().extent_m);
  }
  r.measure = star_volume_from_radii(radii);
  summarise(r);
  return r;
}

}  // namespace stiffrt::core
