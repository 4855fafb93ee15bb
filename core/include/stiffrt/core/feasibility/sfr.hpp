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

struct SfrOptions {
  // Fixed step (m or rad along d) when adaptive is false; the smallest step
  // when it is true. The march is first order: the extent error is O(step).
  double step_m = 1e-4;
  // Adaptive: step = clamp(adaptive_fraction · predicted margin, step_m,
  // max_step_m), so steps shrink toward the boundary (predicted_sfr_margin).
  bool adaptive = false;
  double adaptive_fraction = 0.1;
  double max_step_m = 0.01;
  double max_extent_m = 2.0;  // give up (status kUnbounded) beyond this
  RedundancyResolution resolution = RedundancyResolution::kMoorePenrose;
  bool load_term = true;      // the ∂(Jᵀ f)/∂q δq term of eq. (3) (kIncremental)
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
  // reachable workspace / met a singularity first (extent = last tracked point).
  FeasibilityStatus status = FeasibilityStatus::kOk;
  int steps = 0;
  JointVector q_end;          // configuration at the extent
  JointVector tau_end_Nm;     // torques at the extent (one is ±τlim)
  std::vector<SfrTracePoint> trace;  // when record_trace, one point per step
};

// One ray. Throws for a zero/NaN direction, a Kc that is not SPD, wrong sizes,
// step ≤ 0, or a singular start pose.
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
