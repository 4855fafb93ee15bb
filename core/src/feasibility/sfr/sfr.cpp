#include "stiffrt/core/feasibility/sfr.hpp"

#include "sfr_march_context.hpp"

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

const char* to_string(SfrMarchMode mode) {
  switch (mode) {
    case SfrMarchMode::kBracketed:
      return "bracketed";
    case SfrMarchMode::kFixedStep:
      return "fixed-step";
    case SfrMarchMode::kAdaptive:
      return "adaptive";
  }
  return "unknown";
}

namespace {

using sfr_detail::bad;
using sfr_detail::kTrackTolerance;
using sfr_detail::MarchContext;

// The fixed-step (eq. 3 as written, or direct) and the adaptive march of one
// ray: the last accepted point and the steps from it.
class SteppedMarch {
 public:
  SteppedMarch(MarchContext& c, const TaskVector& unit_direction)
      : c_(c), o_(c.options), adaptive_(o_.mode == SfrMarchMode::kAdaptive), n_(c.model.dof()), q_(c.q0),
        q_ws_(c.q0), tau_(c.tau0), tau_next_(n_), dq_(n_), f_(c.f0), e_(c.model.task_dim()) {
    ray_.direction = unit_direction;
    Kd_ = c.Kc * ray_.direction;
  }

  SfrRay run() {
    for (int i = 0; i < n_; ++i) {
      if (std::abs(tau_[i]) >= c_.limits[i]) return finish(0.0, q_, tau_, i, FeasibilityStatus::kOk);
    }
    if (!c_.update(q_)) return finish(0.0, q_, tau_, -1, FeasibilityStatus::kSingular);
    record(0.0, q_, tau_);
    while (true) {
      double h = step_length();
      if (s_ >= o_.max_extent_m) return finish(s_, q_, tau_, -1, FeasibilityStatus::kUnbounded);
      if (ray_.steps >= o_.max_steps) return finish(s_, q_, tau_, -1, FeasibilityStatus::kStepLimit);
      h = std::min(h, o_.max_extent_m - s_);
      const double s_next = s_ + h;
      JointVector q_next;
      TaskVector f_next;
      if (!step(h, s_next, q_next, f_next)) return finish(s_, q_, tau_, -1, FeasibilityStatus::kSingular);
      ++ray_.steps;
      double t_best = 2.0;
      const int j_best = first_crossing(t_best);
      const Refinement refinement = refine_crossing(j_best, t_best, h, q_next);
      if (refinement == Refinement::kSingular) return finish(s_, q_, tau_, -1, FeasibilityStatus::kSingular);
      if (refinement == Refinement::kRedo) continue;
      if (j_best >= 0) {
        const double t = std::clamp(t_best, 0.0, 1.0);
        return finish(s_ + t * h, q_ + t * (q_next - q_), tau_ + t * (tau_next_ - tau_), j_best, FeasibilityStatus::kOk);
      }
      tau_ = tau_next_;
      q_ = q_next;
      q_ws_ = q_next;
      f_ = f_next;
      s_ = s_next;
      record(s_, q_, tau_);
    }
  }

 private:
  enum class Refinement { kNone, kRedo, kSingular };

  void record(double at, const JointVector& qq, const JointVector& tt) {
    if (o_.record_trace) ray_.trace.push_back({at, qq, tt});
  }

  SfrRay finish(double at, const JointVector& qq, const JointVector& tt, int joint, FeasibilityStatus st) {
    ray_.extent_m = at;
    ray_.q_end = qq;
    ray_.tau_end_Nm = tt;
    ray_.saturating_joint = joint;
    ray_.status = st;
    record(at, qq, tt);
    return ray_;
  }

  // The next step's length: the refinement's forced length, the fixed step,
  // or (adaptive) a fraction of the predicted margin to the first limit.
  double step_length() {
    const bool need_dJtf = o_.load_term && o_.torque_update == SfrTorqueUpdate::kIncremental;
    if (need_dJtf || (adaptive_ && forced_h_ == 0.0)) jacobian_transpose_force_derivative(c_.model, f_, c_.ws);
    double h = o_.step_m;
    if (forced_h_ > 0.0) {
      h = forced_h_;
      forced_h_ = 0.0;
    } else if (adaptive_) {
      SfrMargin mg;
      c_.resolve(ray_.direction, dq_);  // joint motion per unit s along d
      const FeasibilityStatus st =
          predicted_sfr_margin_for_motion(c_.ws.J, c_.Kc, c_.limits, tau_, ray_.direction, &c_.ws.dJtf_dq, &dq_, mg);
      h = st == FeasibilityStatus::kOk ? std::clamp(o_.adaptive_fraction * mg.margin_m, o_.step_m, o_.max_step_m)
                                       : o_.max_step_m;
    }
    return h;
  }

  // One step of length h to s_next along the ray: q_next, f_next and the
  // torques tau_next_ there. False where the ray leaves the reachable
  // workspace (J loses rank, or the resolved step stops tracking the ray).
  bool step(double h, double s_next, JointVector& q_next, TaskVector& f_next) {
    const TaskVector& d = ray_.direction;
    c_.task_error(d, s_next, e_);  // h·d plus the drift from the ray so far
    c_.resolve(e_, dq_);
    if (o_.torque_update == SfrTorqueUpdate::kIncremental) {
      tau_next_ = tau_;
      tau_next_.noalias() += c_.ws.J.transpose() * (h * Kd_);  // eq. (3), first term
      if (o_.load_term) tau_next_.noalias() += c_.ws.dJtf_dq * dq_;  // eq. (3), load term
    }
    q_next = q_ws_ + dq_;
    f_next = f_ + h * Kd_;
    if (!c_.update(q_next)) return false;
    // Near a singularity (the ray leaving the reachable workspace) the
    // resolved step stops tracking the ray: stop there and say so.
    c_.task_error(d, s_next, e_);
    if (!(e_.norm() <= 0.5 * h + 1e-9)) return false;
    if (o_.torque_update == SfrTorqueUpdate::kDirect) {
      // The direct torque is only as good as the equilibrium it is evaluated
      // at: a few Newton corrections put a long step's end back on the ray.
      for (int k = 0; k < 4 && e_.norm() > kTrackTolerance; ++k) {
        c_.resolve(e_, dq_);
        q_next += dq_;
        if (!c_.update(q_next)) return false;
        c_.task_error(d, s_next, e_);
      }
      tau_next_.noalias() = c_.ws.J.transpose() * f_next;
    }
    return true;
  }

  // First joint to cross its limit within this step (linear in the step):
  // its index and step fraction t_best, or -1.
  int first_crossing(double& t_best) const {
    int j_best = -1;
    for (int i = 0; i < n_; ++i) {
      if (std::abs(tau_next_[i]) < c_.limits[i]) continue;
      const double target = tau_next_[i] > 0.0 ? c_.limits[i] : -c_.limits[i];
      const double t = (target - tau_[i]) / (tau_next_[i] - tau_[i]);
      if (t < t_best) {
        t_best = t;
        j_best = i;
      }
    }
    return j_best;
  }

  // A long adaptive step that crosses a limit is not trusted to linear
  // interpolation: redo it as a short step to the interpolated crossing
  // (secant refinement, quadratic in the step), then interpolate.
  // Done refining once the crossing lies within the last step_m of the
  // step: the interpolation error is then of the order of that span.
  Refinement refine_crossing(int j_best, double t_best, double h, const JointVector& q_next) {
    const bool crossing_at_end = (1.0 - std::clamp(t_best, 0.0, 1.0)) * h <= o_.step_m;
    if (!(j_best >= 0 && adaptive_ && h > 2.0 * o_.step_m && refinements_ < 4 && !crossing_at_end)) {
      return Refinement::kNone;
    }
    ++refinements_;
    forced_h_ = std::max(o_.step_m, std::clamp(t_best, 0.0, 1.0) * h * (1.0 + 1e-6));
    if (o_.torque_update == SfrTorqueUpdate::kDirect) {
      // The direct torque depends only on the equilibrium on the ray, not
      // on the path to it: track back from the step's end (already close)
      // instead of re-evaluating the kinematics at q.
      q_ws_ = q_next;
    } else {
      if (!c_.update(q_)) return Refinement::kSingular;
      q_ws_ = q_;
    }
    return Refinement::kRedo;
  }

  MarchContext& c_;
  const SfrOptions& o_;
  const bool adaptive_;
  const int n_;
  SfrRay ray_;
  TaskVector Kd_;
  // q_, tau_, f_, s_: the last accepted point of the march. q_ws_: the
  // configuration c_.ws and c_.resolution describe (q_, except while a
  // direct-torque crossing is refined from the far end of the bracket).
  JointVector q_, q_ws_, tau_, tau_next_, dq_;
  TaskVector f_, e_;
  double s_ = 0.0;
  double forced_h_ = 0.0;  // > 0: the next step's length (crossing refinement)
  int refinements_ = 0;
};

SfrRay stepped_march(MarchContext& c, const TaskVector& unit_direction) {
  return SteppedMarch(c, unit_direction).run();
}

SfrRay march(MarchContext& c, const TaskVector& direction) {
  const int m = c.model.task_dim();
  if (direction.size() != m) bad("direction has " + std::to_string(direction.size()) + " entries; expected " + std::to_string(m));
  if (!direction.allFinite()) bad("direction has NaN or inf entries");
  // Scaled (stable) norm: [1e308, 1e308] overflows norm() to inf, yet has a direction.
  const double dn = direction.stableNorm();
  if (!(dn > 1e-12)) bad("direction has zero length");
  const TaskVector d = direction.stableNormalized();
  if (c.options.mode == SfrMarchMode::kBracketed) return sfr_detail::bracketed_march(c, d);
  return stepped_march(c, d);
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
