// ControllerConfig::validate: every bad value is refused at construction with
// a message that names the field, the element and what was expected.
#include "stiffrt/core/control/controller_config.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "stiffrt/core/control/controller.hpp"
#include "test_models.hpp"

namespace stiffrt::core {
namespace {

// Runs the Controller constructor and returns the ControllerConfigError text
// ("" if it did not throw that).
std::string construction_error(const RobotModel& model, const ControllerConfig& cfg) {
  try {
    Controller ctl(model, cfg);
  } catch (const ControllerConfigError& e) {
    return e.what();
  }
  return "";
}

struct BadCase {
  const char* name;
  std::function<void(ControllerConfig&)> mutate;
  std::vector<std::string> message_parts;
};

// Property: the default config for a model validates, and each broken field
// throws at construction naming that field and what was expected.
TEST(ControllerConfig, BadValuesThrowAtConstructionWithAClearMessage) {
  const RobotModel model = test::make_lwr4_like();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NO_THROW(default_controller_config(model).validate(model));
  EXPECT_EQ(construction_error(model, default_controller_config(model)), "");

  const std::vector<BadCase> cases = {
      {"Kc not SPD", [](ControllerConfig& c) { c.stiffness(2, 2) = -5.0; },
       {"stiffness", "positive definite"}},
      {"Kc not symmetric", [](ControllerConfig& c) { c.stiffness(0, 1) = 3.0; },
       {"stiffness", "symmetric", "(1, 2)"}},
      {"Kc NaN", [nan](ControllerConfig& c) { c.stiffness(4, 4) = nan; }, {"stiffness", "(5, 5)", "finite"}},
      {"Kc wrong size", [](ControllerConfig& c) { c.stiffness = TaskMatrix::Identity(3, 3); },
       {"stiffness", "6 x 6", "3 x 3"}},
      {"Kc empty", [](ControllerConfig& c) { c.stiffness.resize(0, 0); }, {"stiffness", "6 x 6"}},
      {"D not PSD", [](ControllerConfig& c) { c.damping = -TaskMatrix::Identity(6, 6); },
       {"damping", "semi-definite"}},
      {"negative damping ratio", [](ControllerConfig& c) { c.damping_ratio = -0.1; }, {"damping_ratio", ">= 0"}},
      {"negative nullspace gain", [](ControllerConfig& c) { c.nullspace_gain = -1.0; }, {"nullspace_gain"}},
      {"NaN nullspace gain", [nan](ControllerConfig& c) { c.nullspace_gain = nan; }, {"nullspace_gain", "nan"}},
      {"negative joint-limit zone", [](ControllerConfig& c) { c.joint_limit_zone_rad = -0.1; },
       {"joint_limit_zone_rad", ">= 0"}},
      {"zero joint-limit frequency", [](ControllerConfig& c) { c.joint_limit_frequency_Hz = 0.0; },
       {"joint_limit_frequency_Hz", "> 0"}},
      {"NaN joint-limit frequency", [nan](ControllerConfig& c) { c.joint_limit_frequency_Hz = nan; },
       {"joint_limit_frequency_Hz", "finite"}},
      {"negative torque gain", [](ControllerConfig& c) { c.torque_gain(1) = -0.5; },
       {"torque_gain", "joint 2", "-0.5"}},
      {"torque gain wrong size", [](ControllerConfig& c) { c.torque_gain = JointVector::Ones(3); },
       {"torque_gain", "7 entries"}},
      {"negative rate gain", [](ControllerConfig& c) { c.torque_rate_gain_s(6) = -1.0; },
       {"torque_rate_gain_s", "joint 7"}},
      {"negative nullspace damping", [](ControllerConfig& c) { c.nullspace_damping(0) = -1.0; },
       {"nullspace_damping", "joint 1"}},
      {"zero cutoff", [](ControllerConfig& c) { c.torque_rate_cutoff_Hz = 0.0; }, {"torque_rate_cutoff_Hz", "> 0"}},
      {"zero re-anchor bound", [](ControllerConfig& c) { c.reanchor_bound_Nm = 0.0; }, {"reanchor_bound_Nm"}},
      {"zero threshold", [](ControllerConfig& c) { c.disturbance_threshold = 0.0; }, {"disturbance_threshold"}},
      {"negative time constant", [](ControllerConfig& c) { c.disturbance_time_constant_s = -1.0; },
       {"disturbance_time_constant_s"}},
      {"zero fixed direction",
       [](ControllerConfig& c) {
         NullspaceTerm t;
         t.direction = TaskVector::Zero(6);
         c.fixed_terms.push_back(t);
       },
       {"fixed_terms[1].direction", "zero length"}},
      {"too many fixed terms",
       [](ControllerConfig& c) {
         NullspaceTerm t;
         t.direction = TaskVector::Ones(6);
         for (int i = 0; i < 6; ++i) c.fixed_terms.push_back(t);
       },
       {"fixed_terms", "at most 5"}},
  };
  for (const BadCase& bad : cases) {
    ControllerConfig cfg = default_controller_config(model);
    bad.mutate(cfg);
    const std::string message = construction_error(model, cfg);
    ASSERT_FALSE(message.empty()) << bad.name << " did not throw";
    EXPECT_NE(message.find(model.name), std::string::npos) << bad.name << ": " << message;
    for (const std::string& part : bad.message_parts) {
      EXPECT_NE(message.find(part), std::string::npos) << bad.name << ": '" << message << "' lacks '" << part << "'";
    }
  }
}

}  // namespace
}  // namespace stiffrt::core
