// The process rows of the hostile tables (hostile_process_test.cpp,
// hostile_inputs_round2_test.cpp): a row builds its files, names the argv of
// a real executable, and the exit code and words it must give. What the
// tables share: the row and its check, the demo's run and decode command
// lines, and a short recorded run of the demo (also hostile_output_test.cpp).
// Needs the test's STIFFRT_BIN, STIFFRT_CAN_BIN and STIFFRT_CONFIG_DIR.
// Header-only.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "subprocess.hpp"

namespace stiffrt::test_support {

struct ProcessRow {
  std::string name;
  std::function<std::vector<std::string>()> command;  // builds its files, returns argv
  int exit_code;
  std::string words;  // must appear in stderr or stdout
};

// The row's name as the test's name.
inline std::string row_name(const ::testing::TestParamInfo<ProcessRow>& info) { return info.param.name; }

// Runs the row's command; its exit code and words must be the row's, and a
// refusal (exit 2) is one clear line, not a flood (a run's summary goes to
// stdout).
inline void expect_exit_code_and_words(const ProcessRow& row) {
  const auto r = stiffrt::test::run(row.command(), row.name);
  EXPECT_EQ(r.exit_code, row.exit_code) << "stderr: " << r.err << "\nstdout (tail): "
                                        << r.out.substr(r.out.size() > 800 ? r.out.size() - 800 : 0);
  EXPECT_NE((r.err + r.out).find(row.words), std::string::npos)
      << "expected the words '" << row.words << "'; stderr: " << r.err;
  if (row.exit_code == 2) {
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
  }
}

// `stiffrt --config CONFIG EXTRA...` under `timeout 20` (a hang is exit 124).
inline std::vector<std::string> run_args(const std::string& config,
                                         std::vector<std::string> extra = {"--lockstep", "--seconds", "0.01"}) {
  std::vector<std::string> a = {"/usr/bin/timeout", "20", STIFFRT_BIN, "--config", config};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// `stiffrt-can decode LOG` against the demo's joint map.
inline std::vector<std::string> decode_args(const std::string& log) {
  return {"/usr/bin/timeout", "20", STIFFRT_CAN_BIN, "decode", log, "--config",
          std::string(STIFFRT_CONFIG_DIR) + "/sim/paper_4link_joints.yaml"};
}

// A lockstep run of the shipped demo for `seconds`, recorded to `log` (the
// base that log rows modify), under `timeout 60`; throws when the recording
// fails. `tag` names the run's captured output.
inline std::string record_demo_run(const std::string& log, const std::string& seconds,
                                   const std::string& tag = "record") {
  const auto r = stiffrt::test::run({"/usr/bin/timeout", "60", STIFFRT_BIN, "--config",
                                     std::string(STIFFRT_CONFIG_DIR) + "/demo_4link_sim.yaml", "--lockstep",
                                     "--seconds", seconds, "--record-can", log},
                                    tag);
  if (r.exit_code != 0) throw std::runtime_error("test setup: recording failed: " + r.err);
  return log;
}

}  // namespace stiffrt::test_support
