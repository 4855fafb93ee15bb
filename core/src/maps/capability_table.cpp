// The columns of a capability map and one row's values (capability_table.hpp).
#include "stiffrt/core/maps/capability_table.hpp"

#include <limits>

#include <Eigen/Geometry>

namespace stiffrt::core {

namespace {

bool oriented(const RobotModel& model) { return model.task == TaskSpace::kPose6D; }

}  // namespace

std::vector<std::string> capability_columns(const RobotModel& model) {
  std::vector<std::string> names = {"x_m", "y_m", "z_m"};
  if (oriented(model)) names.insert(names.end(), {"orientation", "qw", "qx", "qy", "qz"});
  names.insert(names.end(), {"reachable", "status", "seed", "ik_error", "sigma_initial_m", "sigma_final_m",
                             "sfr_extent_initial_m", "sfr_extent_final_m", "force_max_initial_N", "force_max_final_N",
                             "force_gain", "saturating_joint_initial", "saturating_joint_final",
                             "joint_margin_initial", "joint_margin_final", "optimizer_iterations"});
  for (const char* which : {"q_initial_", "q_final_"}) {
    for (int j = 1; j <= model.dof(); ++j) names.push_back(which + std::to_string(j));
  }
  return names;
}

int capability_status_column(const RobotModel& model) { return oriented(model) ? 9 : 4; }

void capability_row(const RobotModel& model, const TaskTarget& point, int orientation, const CapabilityResult& r,
                    std::vector<double>& row) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const bool ok = r.status == CapabilityStatus::kOk;
  const auto if_ok = [&](double v) { return ok ? v : nan; };
  row.clear();
  row.push_back(point.position_m.x());
  row.push_back(point.position_m.y());
  row.push_back(model.task == TaskSpace::kPlanarXY ? 0.0 : point.position_m.z());
  if (oriented(model)) {
    const Eigen::Quaterniond quat(point.rotation);
    row.insert(row.end(), {static_cast<double>(orientation), quat.w(), quat.x(), quat.y(), quat.z()});
  }
  const bool reached = r.status != CapabilityStatus::kUnreachable;
  row.push_back(reached ? 1.0 : 0.0);
  row.push_back(static_cast<double>(static_cast<int>(r.status)));
  row.push_back(static_cast<double>(r.seed + 1));
  row.push_back(r.ik_error);
  row.push_back(if_ok(r.sigma_initial_m));
  row.push_back(if_ok(r.sigma_final_m));
  row.push_back(if_ok(r.sfr_extent_initial_m));
  row.push_back(if_ok(r.sfr_extent_final_m));
  row.push_back(if_ok(r.force_max_initial_N));
  row.push_back(if_ok(r.force_max_final_N));
  row.push_back(ok && r.force_max_initial_N > 0.0 ? r.force_max_final_N / r.force_max_initial_N : nan);
  row.push_back(ok ? static_cast<double>(r.saturating_joint_initial + 1) : nan);
  row.push_back(ok ? static_cast<double>(r.saturating_joint_final + 1) : nan);
  row.push_back(reached ? r.joint_margin_initial : nan);
  row.push_back(reached ? r.joint_margin_final : nan);
  row.push_back(static_cast<double>(r.optimizer_iterations));
  for (const JointVector* q : {&r.q_initial, &r.q_final}) {
    for (int j = 0; j < model.dof(); ++j) row.push_back(reached && q->size() == model.dof() ? (*q)[j] : nan);
  }
}

}  // namespace stiffrt::core
