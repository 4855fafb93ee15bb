#pragma once
// Reads the joint trajectory CSV that `stiffrt --lockstep --trajectory-csv`
// writes (header t_s,mode,q1_rad,...,qn_rad; one row per sample).
#include <string>
#include <vector>

#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core::cli {

struct TrajectorySample {
  double t_s = 0.0;
  std::string mode;  // safety mode name: boot, connect, hold, active, fault, shutdown
  JointVector q;     // rad (m for prismatic joints)
};

// Throws UsageError naming the file, the line and what was expected (a
// header with `dof` joint columns, numbers in every row, rising time).
std::vector<TrajectorySample> read_trajectory_csv(const std::string& path, int dof);

}  // namespace stiffrt::core::cli
