#pragma once
// Stiffness capability maps: over a set of task points, where can the arm
// hold the Cartesian stiffness Kc against a push, and how much does turning
// its redundant joints add? Per point:
//  1. inverse kinematics from the seed postures, within the joint limits
//     (inverse_kinematics.hpp); a point none of them reaches is marked;
//  2. at the reached posture q_initial: σ along the push (eq. 8), the exact
//     SFR extent along the push (the eq. 3 march, sfr.hpp) and the largest
//     push force resisted at Kc before a joint saturates,
//       force_max = SFR extent × pᵀ Kc p      (p the unit push direction:
//     the force of the stiffness law at the boundary point, along p);
//  3. for a redundant arm, the nullspace optimisation of eq. (9)–(11)
//     (nullspace_optimizer.hpp, end effector held, joint limits respected)
//     toward σ along the push, and the same quantities at q_final.
// Every result is a pure function of (model, settings, point): the numbers
// are bit-identical whatever the thread count, the chunking or the order in
// which points are computed. Analysis only (allocates, threads).
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "stiffrt/core/feasibility/feasibility_status.hpp"
#include "stiffrt/core/maps/inverse_kinematics.hpp"
#include "stiffrt/core/control/nullspace_optimizer.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core {

struct CapabilitySettings {
  TaskMatrix Kc;                    // m x m, SPD
  TaskVector push;                  // m entries, non-zero (normalised by check_capability_settings)
  std::vector<JointVector> seeds;   // IK seeds, tried in order (non-empty)
  InverseKinematicsOptions ik;
  SfrOptions sfr;                   // the march (and its redundancy resolution)
  NullspaceOptimizerOptions optimizer;  // respect_joint_limits is forced on
  bool optimize = true;             // false (or a non-redundant arm): final = initial
};

enum class CapabilityStatus {
  kOk,
  kUnreachable,  // no seed reached the point within the joint limits
  kSingular,     // reached, but J loses rank there (no finite σ or SFR)
};
const char* to_string(CapabilityStatus s);

struct CapabilityResult {
  CapabilityStatus status = CapabilityStatus::kUnreachable;
  int seed = -1;                    // 0-based index of the seed that reached the point
  double ik_error = 0.0;            // ‖task error‖ of q_initial (m, rad)
  JointVector q_initial, q_final;   // q_final = q_initial without optimisation
  double sigma_initial_m = 0.0, sigma_final_m = 0.0;
  double sfr_extent_initial_m = 0.0, sfr_extent_final_m = 0.0;
  double force_max_initial_N = 0.0, force_max_final_N = 0.0;
  int saturating_joint_initial = -1, saturating_joint_final = -1;  // 0-based, −1: none
  FeasibilityStatus sfr_status_initial = FeasibilityStatus::kOk, sfr_status_final = FeasibilityStatus::kOk;
  double joint_margin_initial = 0.0, joint_margin_final = 0.0;  // rad (m): distance to the nearest limit
  int optimizer_iterations = 0;
};

// Throws std::invalid_argument (message names the input) for a Kc that is
// not m x m SPD, a zero or non-finite push, no seeds or a seed of the wrong
// size; normalises the push.
void check_capability_settings(const RobotModel& model, CapabilitySettings& settings);

// One point (settings already checked).
CapabilityResult capability_at(const RobotModel& model, const CapabilitySettings& settings, const TaskTarget& point);

struct CapabilityRun {
  int threads = 1;                          // ≥ 1
  const std::atomic<bool>* stop = nullptr;  // set to stop early (e.g. SIGINT)
  // Called after each point with the number finished so far (under a lock,
  // from the thread that finished it).
  std::function<void(std::size_t done)> progress;
};

// results[i] for points[i], on `threads` threads (points are handed out in
// order). Returns how many leading points are finished: all of them, or on
// a stop the prefix [0, k) (points after k are left default).
std::size_t capability_map(const RobotModel& model, const CapabilitySettings& settings,
                           const std::vector<TaskTarget>& points, std::vector<CapabilityResult>& results,
                           const CapabilityRun& run = {});

}  // namespace stiffrt::core
