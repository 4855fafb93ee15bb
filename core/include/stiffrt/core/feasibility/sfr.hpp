#pragma once
// Stiffness feasibility region (SFR): the exact region of Sec. II-A. Along a
// task direction d the end effector is displaced to x0 + s·d while the
// stiffness law δf = Kc δx holds; the configuration follows the displacement
// and the joint torques follow the relinearised law eq. (3),
//   τk = τk−1 + Jᵀ(qk−1) Kc δxk + ∂(Jᵀ fk−1)/∂q|qk−1 δqk,   fk = fk−1 + Kc δxk,
// from τ0 = Jᵀ(q0) f0, until the first joint reaches ±τlim,i (the crossing is
// interpolated within the last step). For a redundant arm δqk is the
// Moore–Penrose (J⁺) or the dynamically consistent (J̃ of eq. (11), M-weighted)
// resolution of the task step, corrected back onto the ray x0 + s·d.
// 6-D tasks: displacements are [translation; rotation vector], world frame.
// Analysis only (allocates); sfr_march throws std::invalid_argument for bad
// input (message names the value and what was expected).
#include <vector>

#include <Eigen/Core>

#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

enum class RedundancyResolution { kMoorePenrose, kDynamicallyConsistent };
const char* to_string(RedundancyResolution r);

// How the torque follows the march.
//  kIncremental: eq. (3) as written, accumulated step by step (first order).
//  kDirect: τk = Jᵀ(qk) fk evaluated at each nearby equilibrium, the quantity
//           eq. (3) linearises; only the crossing interpolation and the
//           ray-tracking error remain, so large (adaptive) steps stay accurate.
enum class SfrTorqueUpdate { kIncremental, kDirect };

// How the march advances along the ray.
//  kBracketed (default): the direct torque τ(s) = Jᵀ(q(s)) f(s) at
//    equilibria on the ray, sampled with coarse steps that no torque can
//    cross a limit within — each step is bounded by where the worst case of
//    a quadratic model (the torque, its rate dτ/ds and the largest curvature
//    seen so far, doubled) reaches ±τlim, and by max_step_m — so a thin
//    infeasible interval or a torque that turns back is not stepped over;
//    a cubic through both ends' torques and rates checks each step inside.
//    The first crossing found is bracketed by two equilibria either side of
//    where both ends' cubic Hermite interpolants put it (a safeguarded
//    bisection if they do not bracket it) to a relative width `tolerance`.
//    A ray that cannot be tracked with steps of tolerance × s ends kSingular
//    there (a near-singular stretch is not crawled through).
//  kFixedStep: eq. (3) with the fixed step step_m (the reference march;
//    first order, the extent error is O(step)).
//  kAdaptive: step = clamp(adaptive_fraction · predicted margin, step_m,
//    max_step_m) (predicted_sfr_margin), secant refinement of a crossing.
//    Kept for comparison: it trusts the linear prediction, so it can step
//    over an interval where a torque crosses its limit and comes back.
enum class SfrMarchMode { kBracketed, kFixedStep, kAdaptive };
const char* to_string(SfrMarchMode mode);

struct SfrOptions {
  SfrMarchMode mode = SfrMarchMode::kBracketed;
  // kFixedStep: the step (m or rad along d); kAdaptive: the smallest step.
  double step_m = 1e-4;
  double adaptive_fraction = 0.1;  // kAdaptive
  // kAdaptive: the largest step. kBracketed: the coarse step's upper bound.
  double max_step_m = 0.02;
  // kBracketed: the crossing is refined until the bracket is narrower than
  // tolerance · extent (and 1e-12 m).
  double tolerance = 1e-4;
  double max_extent_m = 2.0;  // give up (status kUnbounded) beyond this
  // The work of one ray is bounded: kFixedStep refuses a step with
  // max_extent_m / step_m > max_steps (std::invalid_argument); the other
  // modes end the ray with status kStepLimit after max_steps steps.
  int max_steps = 1000000;
  RedundancyResolution resolution = RedundancyResolution::kMoorePenrose;
  bool load_term = true;      // the ∂(Jᵀ f)/∂q δq term of eq. (3) (kIncremental)
  // kFixedStep / kAdaptive only (kBracketed always evaluates the direct torque).
  SfrTorqueUpdate torque_update = SfrTorqueUpdate::kIncremental;
  TaskVector f0;              // initial task force (empty: zero)
  bool record_trace = false;
};

struct SfrTracePoint {
  double s_m = 0.0;  // displacement along d
  JointVector q;
  JointVector tau_Nm;
};

struct SfrRay {
  TaskVector direction;       // unit
  double extent_m = 0.0;      // where the first joint saturates
  int saturating_joint = -1;  // 0-based (print +1); −1 if none within max_extent_m
  // kUnbounded: no limit within max_extent_m; kSingular: the ray left the
  // reachable workspace / met a singularity first (extent = last tracked point);
  // kStepLimit: max_steps ran out first (extent = last tracked point).
  FeasibilityStatus status = FeasibilityStatus::kOk;
  int steps = 0;
  JointVector q_end;          // configuration at the extent
  JointVector tau_end_Nm;     // torques at the extent (one is ±τlim)
  std::vector<SfrTracePoint> trace;  // when record_trace, one point per step
};

// One ray. Throws for a zero/NaN direction, a Kc that is not SPD, wrong sizes,
// step ≤ 0 (or, kFixedStep, more than max_steps steps to max_extent_m), bad
// tolerances, or a singular start pose.
SfrRay sfr_march(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc,
                 const TaskVector& direction, const SfrOptions& options = {});

struct SfrRegion {
  std::vector<SfrRay> rays;
  int dim = 0;                   // 2 (polygon) or 3 (star-shaped body)
  std::vector<int> axes;         // task coordinates spanned by the directions
  double measure = 0.0;          // area (2-D, polygon through the boundary points) or volume (3-D)
  double min_extent_m = 0.0;
  double max_extent_m = 0.0;
  int min_ray = -1;              // index of the shortest ray
  int max_ray = -1;
};

// Directions in the plane of task coordinates axes = {a, b} (a circle of
// `count` directions) — the whole region of a planar task, or a section of a
// 3-D/6-D one (Fig. 9/11).
SfrRegion sfr_region_plane(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, int count,
                           const std::vector<int>& axes = {0, 1}, const SfrOptions& options = {});

// Directions on an even sphere covering (Fibonacci) in task coordinates
// axes = {a, b, c} (default the translation of a 3-D or 6-D task); volume from
// the radial function.
SfrRegion sfr_region_3d(const RobotModel& model, const JointVector& q0, const TaskMatrix& Kc, int count,
                        const std::vector<int>& axes = {0, 1, 2}, const SfrOptions& options = {});

}  // namespace stiffrt::core
