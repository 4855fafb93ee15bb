// The bracketed SFR march (SfrMarchMode::kBracketed, the default).
//
// The torque along the ray is the direct one, τ(s) = Jᵀ(q(s)) (f0 + s Kc d),
// at equilibria q(s) tracked onto the ray x0 + s d (the quantity eq. (3)
// linearises step by step). The march has to find the FIRST s where some
// |τi(s)| reaches τlim,i. A long step that trusts the linear prediction of
// the margin (the adaptive march) fails in two ways, both seen on real arms:
// a torque that rises to its limit and turns back inside one step (a thin
// infeasible interval) is stepped over, and a torque whose rate changes sign
// is predicted to stay clear when it does not. Both are curvature effects,
// so each coarse step here is bounded by the worst case of a quadratic
// model of every joint's torque:
//   |τi(s + t)| ≤ |τi| ± τ'i t + ½ ci t²,   ci = 2 × the largest |τi''| seen
// on the previous step (from the torques and rates at both of its ends), and
// a step that turns out to have met more curvature than it assumed is
// redone. Where the best estimate predicts a crossing the step goes a little
// past it, so that a feasible start and an infeasible end bracket it; a
// cubic through both ends' torques and rates checks each accepted step for a
// crossing inside it. The bracket is then narrowed to a width of
// tolerance × extent: first around the crossing that the cubic Hermite
// interpolants of both ends predict (one equilibrium tracked either side of
// it usually closes the bracket), then, if that did not, by a safeguarded
// bisection (regula falsi with the Illinois modification, a plain halving
// whenever that stalls). Every bracket end is a tracked equilibrium, so the
// crossing is never taken from the interpolant alone.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sfr_march_context.hpp"
#include "stiffrt/core/model/kinematics.hpp"

namespace stiffrt::core::sfr_detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCurvatureSafety = 2.0;  // assumed curvature = this × the largest seen
constexpr double kOvershoot = 1.1;         // a predicted crossing is stepped past by 10 %
constexpr double kFirstStepFraction = 0.5; // of the linear prediction, before any curvature is known
constexpr double kGrowth = 2.0;            // a step is at most this × the previous one
constexpr double kSmallestStep_m = 1e-12;
constexpr int kNewtonCorrections = 4;
// A redundant arm's step is bounded by ½ h² |q''| ≤ this (rad or m, the
// largest joint, q'' from the last step), and redone shorter where the
// predicted configuration and the trapezoidal one, q(a) + ½ h (q'(a) +
// q'(b)), differ in the nullspace by more (the "miss"; see run()): where the
// self-motion turns quickly the path needs short steps, and the extents
// follow the path's accuracy. The miss is not left in the path: it is added
// to the next step's predictor (path_fix_), so that the self-motion follows
// the trapezoidal rule (local error h³ q'''/12, against 5 h³ q'''/12 for the
// two-step predictor). Measured on the 1000-ray comparison
// (docs/benchmarks.md): at the same steps the correction made the
// deviations from the reference five to eight times smaller, and with it
// 3e-3 is more accurate than 1e-3 was without it (LWR 4 paper pose 0.17 %
// instead of 0.32 %) in about 40 % (LWR 4) and 50 % (OpenArm) fewer steps.
// Looser settings (5e-3, 1e-2, a bound on the nullspace part of q'' only,
// a step from the miss alone) each ended one to four Panda rays 1.5-3 %
// early in the near-singular stretches described below; the whole q'' in
// the bound is what keeps the predictor within Newton's reach there.
constexpr double kPathTolerance = 3e-3;
// Newton stops this close to the ray (m, rad), and a point left further off
// than kConvergedTolerance is refused (the step was too long). 1e-6 m moves a
// torque by |∂τ/∂x| · 1e-6, below 1e-5 of the extent on every shipped arm,
// and the error does not accumulate: the next step's task error starts from
// where this point really is. (1e-7 cost more corrections and changed none
// of the 1000-ray comparison's deviations in the digits it prints.)
constexpr double kOnRay = 1e-6;
constexpr double kConvergedTolerance = 1e-6;
// A coarse step that does not track is halved down to tolerance × s (and
// this) before the ray is called singular (kSingular, extent = the last
// tracked point). Not further: the rays where the fixed-step reference loses
// the ray (Panda, LWR 4) pass through near-singular stretches where the
// equilibria on the ray still exist (checked: on the ray to 6e-8 m, τ = Jᵀ f,
// σmin(J) down to 3e-4, cond(J) ~5e3) but the configuration swings by up to
// 3 rad per mm of push (|dq/ds| ~3e3 rad/m) and the arm comes out in another
// posture; halving down to 1e-9 m crawled through them and reported torque
// limits up to 22 % beyond where the reference stops, a range no controller
// tracking Kc there would deliver. With the floor the march stops where the
// reference does.
constexpr double kShortestTrackedStep_m = 1e-9;
constexpr int kMaxRefinements = 100;

// One point of the ray and its equilibrium.
struct RayPoint {
  double s = 0.0;
  JointVector q;
  JointVector tau;   // Jᵀ(q) f(s)
  JointVector dtau;  // dτ/ds (coarse points only)
  JointVector dq_ds; // P(q) d (coarse points only)
};

// Earliest t ≥ 0 with m = v t + ½ k t² (m ≥ 0 the distance to the limit,
// v the rate toward it, k ≥ 0 the curvature toward it); +inf if never.
double time_to_limit(double m, double v, double k) {
  if (m <= 0.0) return 0.0;
  const double den = v + std::sqrt(v * v + 2.0 * k * m);
  return den > 0.0 ? 2.0 * m / den : kInf;
}

class BracketedMarch {
 public:
  BracketedMarch(MarchContext& c, const TaskVector& d)
      : c_(c),
        o_(c.options),
        n_(c.model.dof()),
        d_(d),
        Kd_(c.Kc * d),
        curvature_(JointVector::Zero(c.model.dof())),
        redundant_(c.model.dof() > c.model.task_dim()) {
    ray_.direction = d;
  }

  SfrRay run();

 private:
  // Largest |τi|/τlim,i − 1 (≥ 0: at or past a limit) and its joint.
  double excess(const JointVector& tau, int* joint = nullptr) const {
    Eigen::Index j = 0;
    const double r = tau.cwiseAbs().cwiseQuotient(c_.limits).maxCoeff(&j);
    if (joint) *joint = static_cast<int>(j);
    return r - 1.0;
  }

  TaskVector force(double s) const { return c_.f0 + s * Kd_; }

  // The equilibrium at s, tracked from the configuration the workspace
  // holds (q_ws_): a predictor, then Newton corrections onto the ray. A
  // redundant arm's configuration follows the integral curve of
  // dq/ds = P(q) d (the resolution of eq. (3)'s steps); a long step must
  // integrate it to second order or the self-motion drifts off the fine
  // march's. `curve` (if given) is d²q/ds² from the last two points: the
  // predictor adds ½ h² q'' (a two-step Adams–Bashforth step, no extra
  // kinematics) and the last step's trapezoidal correction (path_fix_).
  // Newton's corrections onto the ray move q in the range of P only, so the
  // self-motion keeps what the predictor gave it. False when the step stops
  // tracking the ray (the ray left
  // the reachable workspace, met a singularity, or the step was too long to
  // converge): the caller shortens it.
  bool track(double s, RayPoint& p, const JointVector* curve = nullptr, double h = 0.0) {
    c_.task_error(d_, s, e_);
    const double dist = e_.norm();
    c_.resolve(e_, dq_);
    p.q = q_ws_ + dq_;
    if (curve) {
      p.q.noalias() += (0.5 * h * h) * *curve;
      p.q += path_fix_;
    }
    if (!c_.update(p.q)) return false;
    q_ws_ = p.q;
    c_.task_error(d_, s, e_);
    if (!(e_.norm() <= 0.5 * dist + 1e-9)) return false;
    for (int k = 0; k < kNewtonCorrections && e_.norm() > kOnRay; ++k) {
      c_.resolve(e_, dq_);
      p.q += dq_;
      if (!c_.update(p.q)) return false;
      q_ws_ = p.q;
      c_.task_error(d_, s, e_);
    }
    if (!(e_.norm() <= kConvergedTolerance)) return false;
    p.s = s;
    p.tau.noalias() = c_.ws.J.transpose() * force(s);
    ++ray_.steps;
    return true;
  }

  // dτ/ds at p (the workspace holds p.q): Jᵀ Kc d + ∂(Jᵀ f)/∂q · dq/ds,
  // the rate of eq. (3).
  void rate(RayPoint& p) {
    jacobian_transpose_force_derivative(c_.model, force(p.s), c_.ws);
    c_.resolve(d_, p.dq_ds);
    p.dtau.noalias() = c_.ws.J.transpose() * Kd_;
    p.dtau.noalias() += c_.ws.dJtf_dq * p.dq_ds;
  }

  double next_step(const RayPoint& a, double previous_h) const;
  void learn_curvature(const RayPoint& a, const RayPoint& b, JointVector& seen) const;
  bool was_safe(const RayPoint& a, const JointVector& seen, double h) const;
  bool cubic_crossing(const RayPoint& a, const RayPoint& b, double& s_peak) const;
  double hermite_crossing(const RayPoint& a, const RayPoint& b) const;
  SfrRay refine(RayPoint a, RayPoint b);
  double path_miss(const RayPoint& a, const RayPoint& b, double h, const JointVector* curve, JointVector& curve_seen);

  SfrRay finish(double s, const JointVector& q, const JointVector& tau, int joint, FeasibilityStatus status) {
    ray_.extent_m = s;
    ray_.q_end = q;
    ray_.tau_end_Nm = tau;
    ray_.saturating_joint = joint;
    ray_.status = status;
    record(s, q, tau);
    return ray_;
  }
  void record(double s, const JointVector& q, const JointVector& tau) {
    if (o_.record_trace) ray_.trace.push_back({s, q, tau});
  }

  MarchContext& c_;
  const SfrOptions& o_;
  int n_;
  TaskVector d_, Kd_, e_;
  JointVector curvature_;  // per joint: the largest |τi''| of the last step (N·m/m²)
  bool curvature_known_ = false;
  bool redundant_;
  JointVector q_ws_, dq_;
  // The nullspace part of the last accepted step's miss (the trapezoidal
  // configuration minus the predicted one), added to the next predictor;
  // fix_range_ is scratch for its range part.
  JointVector path_fix_, fix_candidate_, fix_range_;
  // A step from the extrapolated predictor failed to track: retries from
  // the same point use the plain one (as the fixed-step march does). Where
  // the self-motion swings through a near-singular stretch the
  // extrapolation is the first thing that stops converging.
  bool plain_predictor_ = false;
  SfrRay ray_;
};

// The coarse step from a: no joint can reach its limit within it if its
// curvature stays within kCurvatureSafety × what was seen, unless the best
// estimate predicts a crossing, which the step then passes by kOvershoot.
double BracketedMarch::next_step(const RayPoint& a, double previous_h) const {
  double safe = kInf, predicted = kInf;
  for (int i = 0; i < n_; ++i) {
    const double up = c_.limits[i] - a.tau[i], down = c_.limits[i] + a.tau[i];
    const double v = a.dtau[i];
    const double k = curvature_known_ ? kCurvatureSafety * curvature_[i] : 0.0;
    safe = std::min({safe, time_to_limit(up, v, k), time_to_limit(down, -v, k)});
    predicted = std::min({predicted, time_to_limit(up, v, 0.0), time_to_limit(down, -v, 0.0)});
  }
  double h = curvature_known_ ? std::max(safe, std::min(kOvershoot * predicted, previous_h * kGrowth))
                              : kFirstStepFraction * predicted;
  h = std::min(h, o_.max_step_m);
  if (previous_h > 0.0) h = std::min(h, kGrowth * previous_h);
  return std::max(h, kSmallestStep_m);
}

// The largest |τi''| on the step a → b per joint, from the torques and rates
// at both ends (the three estimates agree for a quadratic).
void BracketedMarch::learn_curvature(const RayPoint& a, const RayPoint& b, JointVector& seen) const {
  const double h = b.s - a.s;
  seen.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const double from_rates = std::abs(b.dtau[i] - a.dtau[i]) / h;
    const double from_start = 2.0 * std::abs(b.tau[i] - a.tau[i] - a.dtau[i] * h) / (h * h);
    const double from_end = 2.0 * std::abs(a.tau[i] - b.tau[i] + b.dtau[i] * h) / (h * h);
    seen[i] = std::max({from_rates, from_start, from_end});
  }
}

// In hindsight, with the curvature this step met: could a joint have
// reached its limit within it? (A step that passes a predicted crossing is
// judged by the cubic check instead.)
bool BracketedMarch::was_safe(const RayPoint& a, const JointVector& seen, double h) const {
  for (int i = 0; i < n_; ++i) {
    const double up = c_.limits[i] - a.tau[i], down = c_.limits[i] + a.tau[i];
    const double t = std::min(time_to_limit(up, a.dtau[i], seen[i]), time_to_limit(down, -a.dtau[i], seen[i]));
    if (t < h && !(time_to_limit(up, a.dtau[i], 0.0) < h || time_to_limit(down, -a.dtau[i], 0.0) < h)) return false;
  }
  return true;
}

// The cubic Hermite interpolant of each joint's torque on a → b (both
// feasible): true with s_peak where one of them exceeds its limit inside.
bool BracketedMarch::cubic_crossing(const RayPoint& a, const RayPoint& b, double& s_peak) const {
  const double h = b.s - a.s;
  double worst = -1.0;
  for (int i = 0; i < n_; ++i) {
    // H(t) = c0 + c1 t + c2 t² + c3 t³ on t ∈ [0, 1].
    const double p0 = a.tau[i], p1 = b.tau[i], m0 = a.dtau[i] * h, m1 = b.dtau[i] * h;
    const double c1 = m0, c2 = 3.0 * (p1 - p0) - 2.0 * m0 - m1, c3 = 2.0 * (p0 - p1) + m0 + m1;
    // H'(t) = c1 + 2 c2 t + 3 c3 t² = 0.
    double roots[2];
    int count = 0;
    if (std::abs(c3) < 1e-300) {
      if (std::abs(c2) > 1e-300) roots[count++] = -c1 / (2.0 * c2);
    } else {
      const double disc = c2 * c2 - 3.0 * c3 * c1;
      if (disc >= 0.0) {
        const double r = std::sqrt(disc);
        roots[count++] = (-c2 + r) / (3.0 * c3);
        roots[count++] = (-c2 - r) / (3.0 * c3);
      }
    }
    for (int k = 0; k < count; ++k) {
      const double t = roots[k];
      if (!(t > 0.0 && t < 1.0)) continue;
      const double value = p0 + t * (c1 + t * (c2 + t * c3));
      const double over = std::abs(value) / c_.limits[i] - 1.0;
      if (over >= 0.0 && over >= worst) {
        worst = over;
        s_peak = a.s + t * h;
      }
    }
  }
  return worst >= 0.0;
}

// The first crossing on a → b (a feasible with its rate, b at or past a
// limit with its rate) predicted by each joint's cubic Hermite interpolant:
// the earliest root in (a.s, b.s) over the joints past a limit at b (a few
// safeguarded Newton steps on the cubic; arithmetic only). A guess only: the
// caller tracks equilibria on both sides of it and keeps a true bracket.
double BracketedMarch::hermite_crossing(const RayPoint& a, const RayPoint& b) const {
  const double h = b.s - a.s;
  double t_best = 1.0;
  for (int i = 0; i < n_; ++i) {
    if (std::abs(b.tau[i]) < c_.limits[i]) continue;
    const double side = b.tau[i] > 0.0 ? 1.0 : -1.0;  // the limit crossed: side · τlim
    const double p0 = side * a.tau[i] - c_.limits[i], p1 = side * b.tau[i] - c_.limits[i];
    const double m0 = side * a.dtau[i] * h, m1 = side * b.dtau[i] * h;
    const double c2 = 3.0 * (p1 - p0) - 2.0 * m0 - m1, c3 = 2.0 * (p0 - p1) + m0 + m1;
    double lo = 0.0, hi = 1.0, t = p0 / (p0 - p1);  // p0 < 0 <= p1: start from the secant
    for (int k = 0; k < 8; ++k) {
      const double g = p0 + t * (m0 + t * (c2 + t * c3));
      (g < 0.0 ? lo : hi) = t;
      const double dg = m0 + t * (2.0 * c2 + 3.0 * t * c3);
      double next = dg != 0.0 ? t - g / dg : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      t = next;
    }
    t_best = std::min(t_best, t);
  }
  return a.s + t_best * h;
}

// a feasible, b at or past a limit: narrow the bracket to the crossing.
// First a guess from both ends' torques and rates (hermite_crossing) with
// equilibria tracked just either side of it: where the guess is good (the
// usual case, its error is O(h⁴)) that pair is the final bracket, two
// tracks instead of a bisection's five to seven. Then regula falsi.
SfrRay BracketedMarch::refine(RayPoint a, RayPoint b) {
  rate(b);  // both callers leave the workspace at b
  const double guess = hermite_crossing(a, b);
  const double half_width = 0.4 * o_.tolerance * guess;
  RayPoint p;
  for (double s : {guess + half_width, guess - half_width}) {
    if (!(s > a.s && s < b.s) || ray_.steps >= o_.max_steps || !track(s, p)) break;
    if (excess(p.tau) >= 0.0) {
      b = p;
    } else {
      a = p;
      break;  // feasible: the bracket closed on the infeasible side already, or the guess was late
    }
  }
  double ga = excess(a.tau), gb = excess(b.tau);
  int kept = 0;  // +1: b kept last time, −1: a kept (Illinois)
  double width_before = 2.0 * (b.s - a.s);
  for (int it = 0; it < kMaxRefinements && b.s - a.s > o_.tolerance * b.s + kSmallestStep_m; ++it) {
    const double w = b.s - a.s;
    double s = a.s + w * (-ga) / (gb - ga);
    if (!(s > a.s && s < b.s) || w > 0.5 * width_before) s = a.s + 0.5 * w;  // stalled: halve
    if (it % 2 == 0) width_before = w;
    if (ray_.steps >= o_.max_steps) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kStepLimit);
    if (!track(s, p)) {
      // From the far end the step may be too long to track: from a, once.
      if (!c_.update(a.q)) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kSingular);
      q_ws_ = a.q;
      if (!track(s, p)) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kSingular);
    }
    const double g = excess(p.tau);
    if (g >= 0.0) {
      b = p;
      gb = g;
      if (kept == -1) ga *= 0.5;
      kept = -1;
    } else {
      a = p;
      ga = g;
      if (kept == 1) gb *= 0.5;
      kept = 1;
    }
  }
  ga = excess(a.tau);
  int joint = -1;
  gb = excess(b.tau, &joint);
  const double t = std::clamp(-ga / (gb - ga), 0.0, 1.0);
  return finish(a.s + t * (b.s - a.s), a.q + t * (b.q - a.q), a.tau + t * (b.tau - a.tau), joint,
                FeasibilityStatus::kOk);
}

// The self-motion's curvature on the step a → b (into curve_seen) and the
// nullspace part of its miss (into fix_candidate_; the workspace holds b):
// the trapezoidal configuration minus the predicted one, where the predictor
// used `curve` (a plain predictor step, curve null, missed by all of
// ½ h² q''). Only the nullspace part, (I − P J) at b, is an error of the
// path: Newton puts the range part back on the ray by itself, and near a
// singularity it is most of the miss (q' = P d grows along the range of P).
// Counting it too cost the LWR 4 and the OpenArm 20-50 % more steps at the
// same accuracy. Returns the miss's largest joint.
double BracketedMarch::path_miss(const RayPoint& a, const RayPoint& b, double h, const JointVector* curve,
                                 JointVector& curve_seen) {
  curve_seen = (b.dq_ds - a.dq_ds) / h;
  fix_candidate_ = (0.5 * h * h) * (curve ? JointVector(curve_seen - *curve) : curve_seen);
  c_.resolve(c_.ws.J * fix_candidate_, fix_range_);
  fix_candidate_ -= fix_range_;
  return fix_candidate_.cwiseAbs().maxCoeff();
}

SfrRay BracketedMarch::run() {
  RayPoint a;
  a.s = 0.0;
  a.q = c_.q0;
  a.tau = c_.tau0;
  int joint = -1;
  if (excess(a.tau, &joint) >= 0.0) return finish(0.0, a.q, a.tau, joint, FeasibilityStatus::kOk);
  if (!c_.update(a.q)) return finish(0.0, a.q, a.tau, -1, FeasibilityStatus::kSingular);
  q_ws_ = a.q;
  rate(a);
  record(0.0, a.q, a.tau);
  RayPoint b;
  JointVector seen, curve = JointVector::Zero(n_), curve_seen(n_);
  path_fix_ = JointVector::Zero(n_);
  double h_prev = 0.0;
  double h_cap = kInf;  // after a step was redone: the next one is shorter
  while (true) {
    if (a.s >= o_.max_extent_m) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kUnbounded);
    if (ray_.steps >= o_.max_steps) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kStepLimit);
    double h = std::min({next_step(a, h_prev), h_cap, o_.max_extent_m - a.s});
    const double curve_max = curve.cwiseAbs().maxCoeff();
    if (redundant_ && curve_max > 0.0) h = std::min(h, std::sqrt(2.0 * kPathTolerance / curve_max));
    if (q_ws_ != a.q) {  // a step from a was redone: back to a's kinematics
      if (!c_.update(a.q)) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kSingular);
      q_ws_ = a.q;
    }
    const bool extrapolate = redundant_ && !plain_predictor_;
    if (!track(a.s + h, b, extrapolate ? &curve : nullptr, h)) {
      // The plain predictor is tried before the floor is: a ray is singular
      // only where even it stops tracking.
      if (h <= std::max(kShortestTrackedStep_m, o_.tolerance * a.s) && !extrapolate) {
        return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kSingular);
      }
      plain_predictor_ = redundant_;
      h_cap = 0.5 * h;
      ++ray_.steps;
      continue;
    }
    if (excess(b.tau) >= 0.0) return refine(a, b);
    rate(b);
    if (redundant_) {
      // The self-motion's curvature on this step; where it differs from the
      // one predicted with by more than the tolerance allows, redo shorter.
      const double miss = path_miss(a, b, h, extrapolate ? &curve : nullptr, curve_seen);
      if (miss > kPathTolerance && h > kShortestTrackedStep_m) {
        curve = curve_seen;
        h_cap = h * std::max(0.2, 0.9 * std::sqrt(kPathTolerance / miss));
        continue;
      }
    }
    learn_curvature(a, b, seen);
    if (curvature_known_ && h > kSmallestStep_m && !was_safe(a, seen, h)) {
      curvature_ = curvature_.cwiseMax(seen);  // more curvature than assumed: redo shorter
      h_cap = 0.5 * h;
      continue;
    }
    double s_peak = a.s;
    if (cubic_crossing(a, b, s_peak)) {
      RayPoint p;
      if (!track(s_peak, p)) {  // redo the step shorter
        h_cap = 0.5 * h;
        continue;
      }
      if (excess(p.tau) >= 0.0) return refine(a, p);
      // A false alarm: b stands (the workspace now holds p, track() follows q_ws_).
    }
    curvature_ = seen;
    curvature_known_ = true;
    if (redundant_) {
      curve = curve_seen;
      path_fix_ = fix_candidate_;
      plain_predictor_ = false;
    }
    h_prev = h;
    h_cap = kInf;
    a = b;
    record(a.s, a.q, a.tau);
    if (q_ws_ != a.q) {
      if (!c_.update(a.q)) return finish(a.s, a.q, a.tau, -1, FeasibilityStatus::kSingular);
      q_ws_ = a.q;
    }
  }
}

}  // namespace

SfrRay bracketed_march(MarchContext& c, const TaskVector& unit_direction) {
  return BracketedMarch(c, unit_direction).run();
}

}  // namespace stiffrt::core::sfr_detail
