#pragma once
// The columns of a capability map: one row per task point, the same names
// and values wherever a map is written (stiffrt-analyze map's CSV, the
// Python DataFrame of stiffrt.capability_map), so that a map from either is
// read the same way. Names follow `stiffrt-analyze optimize --json`.
//
//   x_m, y_m, z_m            the task point (planar tasks: z_m = 0)
//   orientation              6-D tasks: 0-based row of the orientations list
//   qw, qx, qy, qz           6-D tasks: the target orientation (unit quaternion)
//   reachable                1 when the IK reached the point within the limits
//   status                   ok | unreachable | singular
//   seed                     1-based seed that reached it (0: none)
//   ik_error                 ‖task error‖ left by the IK (m, rad)
//   sigma_initial_m, sigma_final_m                 eq. (8) along the push
//   sfr_extent_initial_m, sfr_extent_final_m       the SFR march (eq. 3)
//   force_max_initial_N, force_max_final_N         extent × pᵀ Kc p
//   force_gain               force_max_final_N / force_max_initial_N (NaN when
//                            the initial force is 0 or the point is not ok)
//   saturating_joint_initial, saturating_joint_final   1-based (0: none)
//   joint_margin_initial, joint_margin_final      distance to the nearest
//                            position limit (rad or m)
//   optimizer_iterations
//   q_initial_1 … q_initial_n, q_final_1 … q_final_n   (rad or m)
// Quantities that do not exist at a point (not ok) are NaN; integers and
// flags are exact in a double.
#include <string>
#include <vector>

#include "stiffrt/core/maps/capability_map.hpp"

namespace stiffrt::core {

// The column names, in order, for a model (n joints) and task kind.
std::vector<std::string> capability_columns(const RobotModel& model);

// One row, in the order of capability_columns: `orientation` is the
// orientation's index (ignored for planar and 3-D tasks). The status column
// holds the CapabilityStatus as a number (0 ok, 1 unreachable, 2 singular);
// writers print it with to_string.
void capability_row(const RobotModel& model, const TaskTarget& point, int orientation,
                    const CapabilityResult& result, std::vector<double>& row);

// Index of the `status` column (writers print it as text).
int capability_status_column(const RobotModel& model);

}  // namespace stiffrt::core
