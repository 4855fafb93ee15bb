#pragma once
// In-code robot models for tests (no files, no loaders): the paper's planar
// arms, a KUKA-LWR-4-like 7-DOF arm and seeded random chains. Every model
// returned here passes RobotModel::validate().
#include <cstdint>
#include <random>
#include <vector>

#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::test {

// The paper's Fig. 1 arm: L1 = 0.14 m, L2 = 0.12 m, |τ| ≤ 3, 2 N·m, joints
// about z, moving in the x-y plane, task kPlanarXY. Gravity is the default
// −z, so g(q) ≡ 0 (the paper gives no masses; ours are uniform rods).
core::RobotModel make_paper_2link();

// The paper's Sec. V-A arm: four links of 0.2 m, |τ| ≤ 5, 4, 3, 2 N·m, like
// the 2-link arm otherwise.
core::RobotModel make_paper_4link();

// A 7-DOF KUKA-LWR-4-like arm: axes z, y, z, −y, z, y, z; segments 0.31 /
// 0.40 / 0.39 / 0.078 m; about 2 kg per segment; torque limits 176, 176, 100,
// 100, 100, 38, 38 N·m; task kPose6D at the flange.
core::RobotModel make_lwr4_like();
// A bent, non-singular pose of make_lwr4_like and its diagonal 6-D Kc
// (3000 N/m along x y z, 300 N·m/rad about them).
core::JointVector lwr4_like_bent_pose();
core::TaskMatrix lwr4_like_kc6();

// A random serial chain with `dof` joints drawn from `seed`: random unit axes,
// joint origins (rotation and up to 0.3 m offset), masses, COMs and valid
// inertias, random base and tool frames. With allow_prismatic about one joint
// in four is prismatic (joint 1 always is when dof ≥ 3, so every such chain has one).
core::RobotModel make_random_chain(int dof, std::uint32_t seed, core::TaskSpace task, bool allow_prismatic = true);

// The test models in groups, so a parameterised suite runs one test per
// group (not one process per model under ctest).
enum class ModelGroup { kPaper2Link, kPaper4Link, kLwr4Like, kRandomPlanar, kRandomPosition3D, kRandomPose6D };
inline constexpr int kModelGroupCount = 6;

// The random groups hold chains of 1..8 joints (2..8 for planar), each with
// and without prismatic joints.
std::vector<core::RobotModel> models_of(ModelGroup group);
const char* group_name(ModelGroup group);

// Every model of every group, for tests that check a property on all of them.
std::vector<core::RobotModel> all_test_models();

// A random pose inside the joint limits (revolute joints in [−π, π],
// prismatic in [−0.3, 0.3] m, each clipped to the limits).
core::JointVector random_q(const core::RobotModel& model, std::mt19937& rng);

// A random joint-space vector with entries in [−scale, scale].
core::JointVector random_joint_vector(int n, double scale, std::mt19937& rng);

}  // namespace stiffrt::test
