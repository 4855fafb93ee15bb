#pragma once
// What a survey of the Damiao motors (damiao_survey.hpp) says against the
// joint map: one Problem per thing that is wrong, each with what was found
// and how to fix it. The runtime refuses to start on any error (start-up
// verification); `stiffrt-can probe` prints them all.
#include <cstddef>
#include <string>
#include <vector>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_survey.hpp"

namespace stiffrt::drivers::damiao {

enum class ProblemKind : std::uint8_t {
  kSilent,            // no answer at all
  kIncomplete,        // answered some reads, not all
  kLimits,            // PMAX / VMAX / TMAX differ from the config's ranges (a wrong motor: type)
  kIdsSwapped,        // two joints each answer as the other's motor
  kEscId,             // ESC_ID differs from drive_id
  kMasterId,          // MST_ID (or the id replies come from) differs from reply_id
  kControlMode,       // CTRL_MODE is not MIT
  kDriveFault,        // the state reply reports a fault code
  kClassicalReplies,  // FD bus, but the motor answers FD frames classically
};

struct Problem {
  std::size_t joint = 0;  // index in the joint map (the first, for a pair)
  ProblemKind kind = ProblemKind::kSilent;
  bool error = true;      // false: works, but worth fixing (the runtime warns)
  std::string what;       // "joint 3 j3 (DM4340): TMAX 10 N·m on the motor, 28 N·m in the config (motor: DM4310?)"
  std::string fix;        // what to change, and where
};

// The motor type whose PMAX, VMAX and TMAX are the ones read ("" if none).
std::string guess_motor_type(double pmax_rad, double vmax_rad_s, double tmax_Nm);

std::vector<Problem> check_damiao_motors(const JointMapConfig& config, const std::vector<MotorSurvey>& survey,
                                         const SurveyOptions& options = {});

// The start-up verification: survey every Damiao motor of the map and throw
// stiffrt::Error (kConfig) naming each error, one a line, when any; returns
// the warnings. Nothing when the map has no damiao joint. Not for the tick.
std::vector<Problem> verify_damiao_motors(const JointMapConfig& config, BusSet& buses,
                                          const std::function<void()>& pump, const SurveyOptions& options = {});

// "joint 3 j3 (DM4340)" as the messages name a joint.
std::string joint_label(const JointMapConfig& config, std::size_t joint);

}  // namespace stiffrt::drivers::damiao
