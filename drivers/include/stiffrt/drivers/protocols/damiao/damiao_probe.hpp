#pragma once
// The commissioning report of `stiffrt-can probe`: the survey of every
// Damiao motor (damiao_survey.hpp) as a table, one row per joint, and the
// problems check_damiao_motors() finds, one line each with its fix.
// Read-only: the survey never enables a motor nor writes a register.
#include <string>
#include <vector>

#include "stiffrt/drivers/protocols/damiao/damiao_check.hpp"

namespace stiffrt::drivers::damiao {

struct ProbeReport {
  std::vector<MotorSurvey> survey;
  std::vector<Problem> problems;
  std::string table;     // header + one row per damiao joint
  std::string findings;  // "problem: ... -> fix: ..." lines, or "no problems found"
  int exit_code = 0;     // 0 healthy, 1 any problem (errors and warnings alike)
};

ProbeReport probe_damiao_motors(const JointMapConfig& config, BusSet& buses, const std::function<void()>& pump,
                                const SurveyOptions& options = {});

std::string probe_table(const JointMapConfig& config, const std::vector<MotorSurvey>& survey);

}  // namespace stiffrt::drivers::damiao
