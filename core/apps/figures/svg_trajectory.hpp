#pragma once
// The figure of `stiffrt-analyze trajectory` (the paper's Fig. 11): the SFP
// projected on the xy, xz and yz planes at poses along a joint trajectory -
// the first pose blue, the last red, the ones between in grey from dark
// (early) to light (late).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stiffrt/core/model/types.hpp"

namespace stiffrt::core::cli {

struct TrajectoryPanel {
  std::array<int, 2> axes{0, 1};
  std::string plane;                                  // "xy"
  std::vector<std::vector<Eigen::Vector2d>> sfp_m;    // one convex polygon (counter-clockwise) per sampled pose, in time order
};

void write_trajectory_svg(const std::string& path, const std::string& title, const std::vector<TrajectoryPanel>& panels,
                          const TaskVector& direction, const std::vector<double>& sample_t_s);

}  // namespace stiffrt::core::cli
