#pragma once
// The SFR cases of the shipped arms (config/robots/): the paper's 2-link and
// 4-link arms at the poses of their analysis configs, and every 6/7-DOF arm
// at the start pose and stiffness of its demo config (config/demo_*_sim.yaml;
// the OpenArm's left arm, which has no demo, at the right arm's;
// the LWR also at the paper experiment's pose and Kc). Shared by the march
// accuracy test (sfr_reference_test.cpp) and the full comparison program
// (tests/bench/sfr_march_accuracy.cpp). Needs STIFFRT_CONFIG_DIR.
#include <ostream>
#include <string>
#include <vector>

#include "stiffrt/core/model/model_loader.hpp"
#include "stiffrt/core/model/robot_model.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/types.hpp"

namespace stiffrt::test {

struct ShippedSfrCase {
  std::string name;
  std::string model_file;      // under config/robots/
  std::vector<double> q_rad;
  std::vector<double> kc_diag;  // diagonal Kc (empty: the paper's [[1000, 200], [200, 2000]])
  core::RedundancyResolution resolution = core::RedundancyResolution::kMoorePenrose;
};

// GoogleTest names a failing case by this instead of its bytes.
inline void PrintTo(const ShippedSfrCase& c, std::ostream* os) { *os << c.name; }

inline std::vector<ShippedSfrCase> shipped_sfr_cases() {
  using core::RedundancyResolution;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const auto deg = [&](std::vector<double> v) {
    for (double& x : v) x *= kDeg;
    return v;
  };
  return {
      {"paper_2link A", "paper_2link.yaml", deg({10, 110}), {}, RedundancyResolution::kMoorePenrose},
      {"paper_2link B", "paper_2link.yaml", deg({31, 59}), {}, RedundancyResolution::kMoorePenrose},
      {"paper_4link A pinv", "paper_4link.yaml", deg({60, -30, -40, -50}), {}, RedundancyResolution::kMoorePenrose},
      {"paper_4link A dyn", "paper_4link.yaml", deg({60, -30, -40, -50}), {}, RedundancyResolution::kDynamicallyConsistent},
      {"paper_4link D dyn", "paper_4link.yaml", deg({-20, 70, 40, 30}), {}, RedundancyResolution::kDynamicallyConsistent},
      {"franka_panda", "franka_panda.yaml", {-0.0785, 0.5096, -0.8587, -2.1293, 0.0157, 0.3700, -2.1852},
       {1500, 1500, 1500, 20, 20, 20}},
      {"kinova_gen3", "kinova_gen3.yaml", {-1.7523, 0.8639, 2.0089, 1.8867, -1.3718, 1.4085, -1.0455},
       {1000, 1000, 1000, 5, 5, 5}},
      {"kuka_iiwa14", "kuka_iiwa14.yaml", {0.7854, 0.5236, -0.7854, -1.5708, -0.5236, 0.7854, 0.3491},
       {3000, 3000, 3000, 5, 5, 5}},
      {"kuka_iiwa14_third_torque", "kuka_iiwa14_third_torque.yaml",
       {0.7854, 0.5236, -0.7854, -1.5708, -0.5236, 0.7854, 0.3491}, {3000, 3000, 3000, 5, 5, 5}},
      {"kuka_lwr4 demo", "kuka_lwr4.yaml", {0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0}, {1500, 1500, 1500, 5, 5, 5}},
      {"kuka_lwr4 paper", "kuka_lwr4.yaml", {-1.0769, -0.2321, 0.3927, -0.7487, -1.6284, 0.9250, -0.6632},
       {3000, 3000, 3000, 300, 300, 300}},
      {"ur5e", "ur5e.yaml", {0.0, -1.571, 1.571, -1.571, -1.571, 0.0}, {2000, 2000, 2000}},
      // OpenArm v1.0: the start pose and Kc of config/demo_openarm_sim.yaml
      // (30, 10, -30, 60, 40, -20, 30 deg), the left arm at the same angles.
      {"openarm_v1_right", "openarm_v1_right.yaml", {0.5236, 0.1745, -0.5236, 1.0472, 0.6981, -0.3491, 0.5236},
       {300, 300, 300, 5, 5, 5}},
      {"openarm_v1_left", "openarm_v1_left.yaml", {0.5236, 0.1745, -0.5236, 1.0472, 0.6981, -0.3491, 0.5236},
       {300, 300, 300, 5, 5, 5}},
  };
}

inline core::RobotModel load_case_model(const ShippedSfrCase& c) {
  return core::load_robot_model(std::string(STIFFRT_CONFIG_DIR) + "/robots/" + c.model_file);
}

inline core::TaskMatrix case_kc(const ShippedSfrCase& c) {
  if (c.kc_diag.empty()) {
    core::TaskMatrix K(2, 2);
    K << 1000.0, 200.0, 200.0, 2000.0;
    return K;
  }
  core::TaskMatrix K = core::TaskMatrix::Zero(static_cast<int>(c.kc_diag.size()), static_cast<int>(c.kc_diag.size()));
  for (std::size_t i = 0; i < c.kc_diag.size(); ++i) K(static_cast<int>(i), static_cast<int>(i)) = c.kc_diag[i];
  return K;
}

inline core::JointVector case_q(const ShippedSfrCase& c) {
  core::JointVector q(static_cast<int>(c.q_rad.size()));
  for (std::size_t i = 0; i < c.q_rad.size(); ++i) q[static_cast<int>(i)] = c.q_rad[i];
  return q;
}

// The region of the case: the plane of a planar task, else the 3-D
// translational section (Fibonacci directions).
inline core::SfrRegion case_region(const core::RobotModel& model, const ShippedSfrCase& c, int count,
                                   core::SfrOptions options) {
  options.resolution = c.resolution;
  if (model.task_dim() == 2) return core::sfr_region_plane(model, case_q(c), case_kc(c), count, {0, 1}, options);
  return core::sfr_region_3d(model, case_q(c), case_kc(c), count, {0, 1, 2}, options);
}

// The reference march of issue 23: eq. (3) with a fixed 1e-5 m step.
inline core::SfrOptions reference_options() {
  core::SfrOptions o;
  o.mode = core::SfrMarchMode::kFixedStep;
  o.step_m = 1e-5;
  return o;
}

// The adaptive march the feasibility benchmark used to report (fast_options).
inline core::SfrOptions adaptive_options() {
  core::SfrOptions o;
  o.mode = core::SfrMarchMode::kAdaptive;
  o.step_m = 1e-6;
  o.adaptive_fraction = 1.1;
  o.max_step_m = 0.02;
  o.torque_update = core::SfrTorqueUpdate::kDirect;
  return o;
}

}  // namespace stiffrt::test
