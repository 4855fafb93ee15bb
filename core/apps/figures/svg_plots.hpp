#pragma once
// The analysis figures: region (Fig. 3/4 style: arm | displacement regions |
// force regions), optimize (Fig. 6/7: both arms | both regions) and sweep
// (Fig. 2: force and joint torques versus displacement).
#include <string>
#include <vector>

#include "figures/region_section.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"

namespace stiffrt::core::cli {

// Planar arm drawn with joints, links and tool point (world x-y, metres).
std::vector<Eigen::Vector2d> planar_arm_points(const RobotModel& model, const JointVector& q);

void write_region_svg(const std::string& path, const std::string& title, const RobotModel& model,
                      const JointVector& q0, const TaskVector& direction, const std::vector<PlaneSection>& sections);

void write_optimize_svg(const std::string& path, const std::string& title, const RobotModel& model,
                        const JointVector& q_initial, const JointVector& q_final, const TaskVector& direction,
                        const std::vector<PlaneSection>& initial, const std::vector<PlaneSection>& final_sections);

struct SweepCurve {
  std::string name;   // "A"
  SfrRay ray;         // with trace
};
void write_sweep_svg(const std::string& path, const std::string& title, const RobotModel& model,
                     const TaskMatrix& Kc, const TaskVector& direction, const std::vector<SweepCurve>& curves);

}  // namespace stiffrt::core::cli
