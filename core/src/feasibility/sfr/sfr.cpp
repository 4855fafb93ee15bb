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

// The fixed-step (eq. 3 as written, or direct) and the adaptive march.
SfrRay stepped_march(MarchContext& c, const TaskVector& unit_direction) {
  const int m = c.model.task_dim();
  const int n = c.model.dof();
  const SfrOptions& o = c.options;
  const bool adaptive = o.mode == SfrMarchMode::kAdaptive;
  SfrRay ray;
  ray.direction = unit_direction;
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
    if (need_dJtf || (adaptive && forced_h == 0.0)) jacobian_transpose_force_derivative(c.model, f, c.ws);
    double h = o.step_m;
    if (forced_h > 0.0) {
      h = forced_h;
      forced_h = 0.0;
    } else if (adaptive) {
      SfrMargin mg;
      c.resolve(d, dq);  // joint motion per unit s along d
      const FeasibilityStatus st = predicted_sfr_margin_for_motion(c.ws.J, c.Kc, c.limits, tau, d, &c.ws.dJtf_dq, &dq, mg);
      h = st == FeasibilityStatus::kOk ? std::clamp(o.adaptive_fraction * mg.margin_m, o.step_m, o.max_step_m)
                                       : o.max_step_m;
    }
    if (s >= o.max_extent_m) return finish(s, q, tau, -1, FeasibilityStatus::kUnbounded);
    if (ray.steps >= o.max_steps) return finish(s, q, tau, -1, FeasibilityStatus::kStepLimit);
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
    if (j_best >= 0 && adaptive && h > 2.0 * o.step_m && refinements < 4 && !crossing_at_end) {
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
