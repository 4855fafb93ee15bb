// RobotModel::validate rejects each bad field with a message that names the
// source, the element and the value, and accepts every test model.
#include "stiffrt/core/model/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "test_models.hpp"

namespace stiffrt::test {
namespace {

using core::ModelError;
using core::RobotModel;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadCase {
  const char* what;
  std::function<void(RobotModel&)> spoil;
  std::vector<std::string> message_parts;
};

std::string validate_message(const RobotModel& model) {
  try {
    model.validate();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModelValidate, AcceptsEveryTestModel) {
  for (const RobotModel& m : all_test_models()) EXPECT_NO_THROW(m.validate()) << m.name;
}

TEST(RobotModelValidate, TorqueLimitsFollowTheJoints) {
  const RobotModel m = make_lwr4_like();
  const core::JointVector lim = m.torque_limits();
  ASSERT_EQ(lim.size(), 7);
  const double expected[7] = {176, 176, 100, 100, 100, 38, 38};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(lim[i], expected[i]);
}

// Each case spoils one field of the LWR-like model (source "<test lwr4_like>").
TEST(RobotModelValidate, RejectsEachBadField) {
  const Eigen::Matrix3d not_symmetric = (Eigen::Matrix3d() << 0.1, 0.02, 0, 0, 0.1, 0, 0, 0, 0.1).finished();
  const Eigen::Matrix3d not_psd = Eigen::Vector3d(0.1, 0.1, -0.01).asDiagonal();
  const Eigen::Matrix3d triangle = Eigen::Vector3d(0.01, 0.01, 0.05).asDiagonal();
  Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
  skewed.linear()(0, 1) = 0.3;
  Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
  mirrored.linear()(2, 2) = -1.0;

  const std::vector<BadCase> cases = {
      {"no joints",
       [](RobotModel& m) {
         m.joints.clear();
         m.links.clear();
       },
       {"chain", "0 joints", "1..8"}},
      {"too many joints",
       [](RobotModel& m) {
         m.joints.resize(9, m.joints[0]);
         m.links.resize(9, m.links[0]);
       },
       {"chain", "9 joints"}},
      {"missing inertia", [](RobotModel& m) { m.links.pop_back(); }, {"6 link inertias for 7 joints"}},
      {"planar with one joint",
       [](RobotModel& m) {
         m.joints.resize(1);
         m.links.resize(1);
         m.task = core::TaskSpace::kPlanarXY;
       },
       {"task", "planar"}},
      {"gravity NaN", [](RobotModel& m) { m.gravity_W.y() = kNaN; }, {"gravity", "not finite"}},
      {"base frame NaN", [](RobotModel& m) { m.X_W_base.translation().x() = kNaN; }, {"base frame", "not finite"}},
      {"tool frame not a rotation", [&](RobotModel& m) { m.X_last_tool = skewed; }, {"tool frame", "rotation"}},
      {"joint frame mirrored",
       [&](RobotModel& m) { m.joints[2].X_parent_joint = mirrored; },
       {"joint 3 'lwr_joint_3' origin", "rotation"}},
      {"joint origin NaN",
       [](RobotModel& m) { m.joints[1].X_parent_joint.translation().z() = kNaN; },
       {"joint 2 'lwr_joint_2' origin", "not finite"}},
      {"axis not unit",
       [](RobotModel& m) { m.joints[0].axis = Eigen::Vector3d(0, 0, 2); },
       {"joint 1 'lwr_joint_1'", "axis (0, 0, 2)", "unit"}},
      {"axis zero", [](RobotModel& m) { m.joints[0].axis.setZero(); }, {"joint 1", "axis (0, 0, 0)"}},
      {"axis NaN", [](RobotModel& m) { m.joints[0].axis.x() = kNaN; }, {"joint 1", "axis"}},
      {"torque limit zero",
       [](RobotModel& m) { m.joints[3].limits.torque_max_Nm = 0.0; },
       {"joint 4 'lwr_joint_4'", "torque limit 0", "> 0"}},
      {"torque limit negative",
       [](RobotModel& m) { m.joints[3].limits.torque_max_Nm = -5.0; },
       {"joint 4", "torque limit -5"}},
      {"torque limit infinite",
       [](RobotModel& m) { m.joints[3].limits.torque_max_Nm = kInf; },
       {"joint 4", "torque limit inf"}},
      {"torque limit NaN",
       [](RobotModel& m) { m.joints[3].limits.torque_max_Nm = kNaN; },
       {"joint 4", "torque limit nan"}},
      {"velocity limit zero",
       [](RobotModel& m) { m.joints[5].limits.velocity_max = 0.0; },
       {"joint 6", "velocity limit 0"}},
      {"velocity limit NaN",
       [](RobotModel& m) { m.joints[5].limits.velocity_max = kNaN; },
       {"joint 6", "velocity limit nan"}},
      {"position limits empty",
       [](RobotModel& m) { m.joints[6].limits.position_min = m.joints[6].limits.position_max; },
       {"joint 7", "position limits", "empty"}},
      {"position limit NaN",
       [](RobotModel& m) { m.joints[6].limits.position_max = kNaN; },
       {"joint 7", "position limits"}},
      {"viscous friction negative",
       [](RobotModel& m) { m.joints[0].viscous_friction = -0.1; },
       {"joint 1", "viscous friction -0.1"}},
      {"viscous friction NaN",
       [](RobotModel& m) { m.joints[0].viscous_friction = kNaN; },
       {"joint 1", "viscous friction nan"}},
      {"Coulomb friction negative",
       [](RobotModel& m) { m.joints[0].coulomb_friction_Nm = -1.0; },
       {"joint 1", "Coulomb friction -1"}},
      {"mass zero", [](RobotModel& m) { m.links[4].mass_kg = 0.0; }, {"link 5 'lwr_link_5'", "mass 0", "> 0"}},
      {"mass negative", [](RobotModel& m) { m.links[4].mass_kg = -2.0; }, {"link 5", "mass -2"}},
      {"mass NaN", [](RobotModel& m) { m.links[4].mass_kg = kNaN; }, {"link 5", "mass nan"}},
      {"mass infinite", [](RobotModel& m) { m.links[4].mass_kg = kInf; }, {"link 5", "mass inf"}},
      {"COM NaN", [](RobotModel& m) { m.links[2].com_m.y() = kNaN; }, {"link 3", "centre of mass"}},
      {"inertia NaN", [](RobotModel& m) { m.links[1].inertia_com_kgm2(1, 1) = kNaN; }, {"link 2", "inertia"}},
      {"inertia not symmetric",
       [&](RobotModel& m) { m.links[1].inertia_com_kgm2 = not_symmetric; },
       {"link 2", "not finite and symmetric", "0.02"}},
      {"inertia not PSD",
       [&](RobotModel& m) { m.links[1].inertia_com_kgm2 = not_psd; },
       {"link 2", "positive semi-definite", "-0.01"}},
      {"inertia violates triangle inequality",
       [&](RobotModel& m) { m.links[1].inertia_com_kgm2 = triangle; },
       {"link 2", "triangle inequality"}},
  };
  for (const BadCase& c : cases) {
    RobotModel m = make_lwr4_like();
    c.spoil(m);
    const std::string msg = validate_message(m);
    ASSERT_FALSE(msg.empty()) << c.what << ": accepted";
    EXPECT_NE(msg.find("<test lwr4_like>: "), std::string::npos) << c.what << ": " << msg;
    for (const std::string& part : c.message_parts) {
      EXPECT_NE(msg.find(part), std::string::npos) << c.what << ": '" << msg << "' lacks '" << part << "'";
    }
  }
}

TEST(RobotModelValidate, MessageUsesPlaceholderWhenSourceIsEmpty) {
  RobotModel m = make_paper_2link();
  m.source.clear();
  m.links[0].mass_kg = -1.0;
  EXPECT_NE(validate_message(m).find("<model>: link 1 'link1': mass -1"), std::string::npos) << validate_message(m);
}

}  // namespace
}  // namespace stiffrt::test
