// The hostile table, process part: each row gives the real executable a
// hostile or careless input and names the exit code and the words of the
// one-line error (or summary) it must produce. Rows are grouped by the
// mechanism that refuses them (docs/hostile-inputs.md):
//   strict YAML loader   duplicate keys anywhere, second documents, empty/null values, nesting
//   strict numbers       quoted numbers, hexadecimal, .inf, flags like --seconds 0x10
//   bounded reader       /dev/zero, FIFOs, directories, oversize files - for configs, models, logs
//   plausibility         physical quantities (torque limit, gravity, Kc) and faults on absent joints
//   replay/log checks    time going backwards, silences, empty/binary logs
//   integrity counters   --record-can to a full device
// Every command runs under `timeout 20`: a hang is exit 124, a failure.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "demo_config.hpp"
#include "process_table.hpp"
#include "scratch_files.hpp"
#include "subprocess.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kConfigDir = STIFFRT_CONFIG_DIR;

std::string dir() {
  static const std::string d = stiffrt::test_support::scratch_dir("hostile_");
  return d;
}

using stiffrt::test_support::slurp;

std::string write(const std::string& name, const std::string& text) {
  return stiffrt::test_support::write_file(dir(), name, text);
}

using stiffrt::test_support::decode_args;
using stiffrt::test_support::replace;
using stiffrt::test_support::run_args;

// The 4-link demo with absolute paths, so that copies can live anywhere.
std::string demo_text() { return stiffrt::test_support::demo_config_text(kConfigDir); }

// A config whose model (or joint map) is a modified copy of the shipped one.
std::string demo_with_model(const std::string& name, const std::string& model_text) {
  const std::string model = write(name + "_model.yaml", model_text);
  std::string t = demo_text();
  t = replace(t, "model: " + kConfigDir + "/robots/paper_4link.yaml", "model: " + model);
  return write(name + ".yaml", t);
}
std::string demo_with_joint_map(const std::string& name, const std::string& map_text) {
  const std::string map = write(name + "_joints.yaml", map_text);
  const std::string t = replace(demo_text(), "joint_bus_map: " + kConfigDir + "/sim/paper_4link_joints.yaml",
                                "joint_bus_map: " + map);
  return write(name + ".yaml", t);
}
std::string model_text() { return slurp(kConfigDir + "/robots/paper_4link.yaml"); }
std::string joint_map_text() { return slurp(kConfigDir + "/sim/paper_4link_joints.yaml"); }

// A short recorded run of the demo, the base of the log rows.
std::string recorded_log() {
  static const std::string path = stiffrt::test_support::record_demo_run(dir() + "/recorded.log", "0.2");
  return path;
}
std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> v;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}
std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}
// "(1234.567890) a 001#..." -> the same line at t + dt seconds.
std::string shifted(const std::string& line, double dt_s) {
  const auto close = line.find(')');
  const double t = std::stod(line.substr(1, close - 1)) + dt_s;
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.6f", t);
  return buf + line.substr(close);
}
std::vector<std::string> replay_args(const std::string& log) {
  return {"/usr/bin/timeout", "20", STIFFRT_BIN, "replay", "--config", kConfigDir + "/demo_4link_sim.yaml",
          "--log", log};
}

// A lockstep run of the demo with one `faults:` kind, recorded; the row
// then replays the record, whose safety checks (torque limits and rate) must
// pass: the fault action may not break a safety rule itself.
std::vector<std::string> record_fault_then_replay(const std::string& name, const std::string& faults,
                                                  const std::string& seconds) {
  const std::string config = write(name + ".yaml", demo_text() + "  faults: " + faults + "\n");
  const std::string log = dir() + "/" + name + ".log";
  const auto r = stiffrt::test::run({"/usr/bin/timeout", "120", STIFFRT_BIN, "--config", config, "--lockstep",
                                     "--seconds", seconds, "--record-can", log},
                                    name + "_record");
  if (r.exit_code != 0) throw std::runtime_error("recording " + name + " failed: " + r.err);
  return {"/usr/bin/timeout", "120", STIFFRT_BIN, "replay", "--config", config, "--log", log};
}

using Row = stiffrt::test_support::ProcessRow;

std::vector<Row> table() {
  return {
      // ---- strict YAML loader: duplicates, documents, empty values, nesting
      {"DuplicateFaultsInSimulation",
       [] { return run_args(write("dup_faults.yaml", demo_text() + "  faults: {corrupt: {rate: 0.001}}\n"
                                                                   "  faults: {silent: {joint: 2}}\n")); },
       2, "key 'faults' given twice"},
      {"DuplicateKeyInController",
       [] { return run_args(write("dup_ctl.yaml", replace(demo_text(), "  damping_ratio: 0.7\n",
                                                          "  damping_ratio: 0.7\n  damping_ratio: 0.1\n"))); },
       2, "key 'damping_ratio' given twice"},
      {"DuplicateKeyInJointMapFile",
       [] { return run_args(demo_with_joint_map("dup_map", replace(joint_map_text(), "stale_after_ticks: 3\n",
                                                                   "stale_after_ticks: 3\nstale_after_ticks: 9\n"))); },
       2, "key 'stale_after_ticks' given twice"},
      {"DuplicateKeyInModelYaml",
       [] { return run_args(demo_with_model("dup_model", model_text() + "name: twice\n")); }, 2, "given twice"},
      {"DuplicateKeyInsideAFlowMap",
       [] { return run_args(write("dup_flow.yaml", replace(demo_text(), "actuator: {time_constant_s: 0.0005}",
                                                           "actuator: {time_constant_s: 0.0005, time_constant_s: 0}"))); },
       2, "given twice"},
      {"SecondYamlDocument",
       [] { return run_args(write("two_docs.yaml", demo_text() + "\n---\nrobot: {model: other.yaml}\n")); }, 2,
       "a second YAML document"},
      {"EmptyValueTakesNoDefault",
       [] { return run_args(write("empty_value.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s:"))); },
       2, "'torque_rate_Nm_s' has no value"},
      {"NullValueTakesNoDefault",
       [] { return run_args(write("null_value.yaml", replace(demo_text(), "damping_ratio: 0.7", "damping_ratio: ~"))); },
       2, "'damping_ratio' has no value"},
      {"EmptyValueInSimulation",
       [] { return run_args(write("empty_sim.yaml", replace(demo_text(), "  seed: 1", "  seed:"))); }, 2,
       "'seed' has no value"},
      {"DeepFlowNesting",
       [] { return run_args(write("deep.yaml", demo_text() + "x: " + std::string(200, '[') + std::string(200, ']') + "\n")); },
       2, "nesting deeper than 64"},
      {"DeepBlockNesting",
       [] {
         std::string dashes;
         for (int i = 0; i < 5000; ++i) dashes += "- ";
         return run_args(write("deep_block.yaml", demo_text() + "x:\n  " + dashes + "1\n"));
       },
       2, "nesting deeper than 64"},
      {"YamlAnchorAndAlias",
       [] { return run_args(write("alias.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s: &r 200\n  other: *r"))); },
       2, "a YAML anchor (&r)"},
      // yaml-cpp 0.7's LoadAll looped for ever (about 200 MB/s) on a token that
      // cannot start a node in block context; now one error with its place.
      {"LoneCommaAtTopLevel", [] { return run_args(write("comma.yaml", ",\n")); }, 2, "line 1, column 1: not valid YAML"},
      {"CommaAfterTheLastSection",
       [] { return run_args(write("comma_end.yaml", demo_text() + "- x\n,\n")); }, 2, "not valid YAML"},
      // ---- feedback plausibility keys
      {"PlausibilityWindowAbove64",
       [] { return run_args(write("pl_window.yaml", replace(demo_text(), "safety:\n", "safety:\n  plausibility_window_ticks: 65\n"))); },
       2, "plausibility_window_ticks"},
      {"PlausibilityFaultTicksAboveTheWindow",
       [] {
         return run_args(write("pl_fault.yaml", replace(demo_text(), "safety:\n",
                                                        "safety:\n  plausibility_window_ticks: 10\n  plausibility_fault_ticks: 11\n")));
       },
       2, "plausibility_fault_ticks"},
      {"PositionJumpToleranceNegative",
       [] { return run_args(write("pl_tol.yaml", replace(demo_text(), "safety:\n", "safety:\n  position_jump_tolerance_rad: -0.1\n"))); },
       2, "position_jump_tolerance_rad"},
      {"PositionLimitMarginTooLarge",
       [] { return run_args(write("pl_margin.yaml", replace(demo_text(), "safety:\n", "safety:\n  position_limit_margin_rad: 0.5\n"))); },
       2, "position_limit_margin_rad"},
      {"PositionLimitMarginNegative",
       [] { return run_args(write("pl_margin2.yaml", replace(demo_text(), "safety:\n", "safety:\n  position_limit_margin_rad: -0.01\n"))); },
       2, "position_limit_margin_rad"},
      // ---- strict numbers
      {"QuotedNumberInLimits",
       [] { return run_args(write("quoted.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s: \"200\""))); },
       2, "quoted"},
      {"QuotedNumberInSimulation",
       [] { return run_args(write("quoted_sim.yaml", replace(demo_text(), "substeps: 10", "substeps: '10'"))); }, 2,
       "quoted"},
      {"QuotedNumberInJointMap",
       [] { return run_args(demo_with_joint_map("quoted_map", replace(joint_map_text(), "drive_id: 1}", "drive_id: \"1\"}"))); },
       2, "quoted"},
      {"QuotedNumberInModel",
       [] { return run_args(demo_with_model("quoted_model", replace(model_text(), "torque_limit_Nm: 5.0", "torque_limit_Nm: \"5.0\""))); },
       2, "quoted"},
      {"HexadecimalDoubleInConfig",
       [] { return run_args(write("hex.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s: 0xC8"))); },
       2, "limits.torque_rate_Nm_s"},
      {"SecondsHexadecimal", [] { return run_args(kConfigDir + "/demo_4link_sim.yaml", {"--lockstep", "--seconds", "0x10"}); },
       2, "--seconds: got '0x10'"},
      {"SecondsLeadingBlank", [] { return run_args(kConfigDir + "/demo_4link_sim.yaml", {"--lockstep", "--seconds", " 5"}); },
       2, "--seconds"},
      {"SecondsInfinite", [] { return run_args(kConfigDir + "/demo_4link_sim.yaml", {"--lockstep", "--seconds", "inf"}); },
       2, "--seconds"},
      {"SecondsBelowOneTick",
       [] { return run_args(kConfigDir + "/demo_4link_sim.yaml", {"--lockstep", "--seconds", "0.0001"}); }, 2,
       "less than one tick"},
      {"SecondsOneTickEnds",  // the positive control: a tiny duration ends the run
       [] { return run_args(kConfigDir + "/demo_4link_sim.yaml", {"--lockstep", "--seconds", "0.001"}); }, 0,
       "== stiffrt summary"},
      {"SimulatorSecondsHexadecimal",
       [] {
         return std::vector<std::string>{"/usr/bin/timeout", "20", STIFFRT_SIM_BIN, "--config",
                                         kConfigDir + "/sim/paper_4link.yaml", "--bus", "loopback:a", "--bus",
                                         "loopback:b", "--seconds", "0x10"};
       },
       2, "--seconds"},
      // ---- plausibility and cross-checks
      {"FaultOnAJointTheArmLacks",
       [] { return run_args(write("joint9.yaml", demo_text() + "  faults: {silent: {joint: 9}}\n")); }, 2,
       "faults.silent.joint: value '9': expected a joint of this arm, 1..4"},
      {"TorqueLimit1e300",
       [] { return run_args(demo_with_model("torque_1e300", replace(model_text(), "torque_limit_Nm: 5.0", "torque_limit_Nm: 1e300"))); },
       2, "implausible"},
      {"Gravity1e300",
       [] {
         std::string m = model_text();
         const auto at = m.find("gravity_mps2:");
         m.replace(at, m.find('\n', at) - at, "gravity_mps2: [0, -1e300, 0]");
         return run_args(demo_with_model("gravity_1e300", m));
       },
       2, "gravity"},
      {"StiffnessBelowTheLowerBound",
       [] { return run_args(write("soft.yaml", replace(demo_text(), "stiffness: [[1000, 0], [0, 1000]]", "stiffness: [[1, 0], [0, 1]]"))); },
       2, "too soft"},
      {"JointMapTickRateIsNotTheLoopRate",  // the budget would be checked at 100 Hz and run at 1000 Hz
       [] { return run_args(demo_with_joint_map("rate100", replace(joint_map_text(), "tick_rate_hz: 1000", "tick_rate_hz: 100"))); },
       2, "tick_rate_hz: 100 Hz differs from loop.rate_hz 1000"},
      {"TemperatureLimitWithoutStatusReplies",
       [] { return run_args(demo_with_joint_map("temp6", replace(joint_map_text(), "drive_id: 1}", "drive_id: 1, max_temperature_C: 80}"))); },
       2, "reply_len: 8"},
      // ---- the bounded reader: not a regular file, too large
      {"ConfigIsDevZeroSymlink",
       [] {
         const std::string p = dir() + "/zero.yaml";
         fs::remove(p);
         fs::create_symlink("/dev/zero", p);
         return run_args(p);
       },
       2, "is a character device"},
      {"ConfigIsAFifo",
       [] {
         const std::string p = dir() + "/fifo.yaml";
         fs::remove(p);
         ::mkfifo(p.c_str(), 0600);
         return run_args(p);
       },
       2, "is a FIFO"},
      {"ConfigIsADirectory", [] { return run_args(dir()); }, 2, "is a directory"},
      {"ConfigLargerThanTheCap",
       [] { return run_args(write("huge.yaml", "# " + std::string(5u << 20, 'x') + "\n")); }, 2, "4 MiB cap"},
      {"ModelIsADirectory",
       [] { return run_args(write("model_dir.yaml", replace(demo_text(), "model: " + kConfigDir + "/robots/paper_4link.yaml", "model: " + dir()))); },
       2, "is a directory"},
      {"ModelIsAFifo",
       [] {
         const std::string p = dir() + "/model_fifo.yaml";
         fs::remove(p);
         ::mkfifo(p.c_str(), 0600);
         return run_args(write("model_fifo_cfg.yaml", replace(demo_text(), "model: " + kConfigDir + "/robots/paper_4link.yaml", "model: " + p)));
       },
       2, "is a FIFO"},
      {"JointMapIsDevZero",
       [] { return run_args(write("map_zero.yaml", replace(demo_text(), "joint_bus_map: " + kConfigDir + "/sim/paper_4link_joints.yaml", "joint_bus_map: /dev/zero"))); },
       2, "character device"},
      {"SimulatorConfigIsDevZero",
       [] {
         return std::vector<std::string>{"/usr/bin/timeout", "20", STIFFRT_SIM_BIN, "--config", "/dev/zero", "--bus",
                                         "loopback:a"};
       },
       2, "character device"},
      // ---- logs: stiffrt-can decode and stiffrt replay
      {"DecodeDevZero", [] { return decode_args("/dev/zero"); }, 2, "character device"},
      {"DecodeEmptyFile", [] { return decode_args(write("empty.log", "")); }, 2, "no candump frame lines"},
      {"DecodeBinaryFile",
       [] { return decode_args(write("binary.log", std::string("\x7f" "ELF\x02\x01\x01\0\0\0\xff\xfe", 12) + "\n")); }, 2,
       "no candump frame lines"},
      {"DecodeMalformedLine", [] { return decode_args(write("malformed.log", "(1.000000) a 001#zz\n")); }, 2, "malformed.log:1"},
      {"DecodeDirectory", [] { return decode_args(dir()); }, 2, "is a directory"},
      {"ReplayDevZero", [] { return replay_args("/dev/zero"); }, 2, "character device"},
      {"ReplayTimestampBackwards",
       [] {
         auto l = lines_of(recorded_log());
         l[399] = shifted(l[399], 0.5);  // line 401 then goes 0.5 s back (up to 100 ms is still one run)
         return replay_args(write("backwards.log", join_lines(l)));
       },
       2, "goes backwards"},
      {"ReplayLineOneDayLater",
       [] {
         auto l = lines_of(recorded_log());
         l.push_back(shifted(l.front(), 86400.0));  // one valid host frame, a day later
         return replay_args(write("one_day.log", join_lines(l)));
       },
       2, "beyond the replay's cap of 2000000 ticks"},
      // ---- every fault kind: the recorded log passes the replay's safety checks
      {"FaultCorruptPassesReplay", [] { return record_fault_then_replay("f_corrupt", "{corrupt: {rate: 0.001}}", "60"); }, 0, ""},
      {"FaultDropPassesReplay", [] { return record_fault_then_replay("f_drop", "{drop: {rate: 0.01, burst: 3}}", "5"); }, 0, ""},
      {"FaultLatePassesReplay", [] { return record_fault_then_replay("f_late", "{late: {rate: 0.01, ticks: 2}}", "5"); }, 0, ""},
      {"FaultSilentPassesReplay",
       [] { return record_fault_then_replay("f_silent", "{silent: {joint: 2, start_tick: 1500}}", "5"); }, 0, ""},
      {"FaultStuckPassesReplay",
       [] { return record_fault_then_replay("f_stuck", "{stuck: {joint: 2, start_tick: 1500}}", "5"); }, 0, ""},
      {"FaultEncoderJumpPassesReplay",
       [] { return record_fault_then_replay("f_jump", "{encoder_jump: {joint: 3, start_tick: 1500, jump_rad: 0.5}}", "5"); },
       0, ""},
      {"FaultTorqueSpikePassesReplay",
       [] {
         return record_fault_then_replay("f_spike",
                                         "{torque_spike: {joint: 3, start_tick: 1500, duration_ticks: 5, spike_Nm: 2.0}}", "5");
       },
       0, ""},
      {"FaultDuplicatePassesReplay",
       [] { return record_fault_then_replay("f_dup", "{duplicate: {rate: 1.0}}", "5"); }, 0, ""},
      {"FaultDuplicateRecordSaysWhy",
       [] {
         (void)record_fault_then_replay("f_dup2", "{duplicate: {rate: 1.0}}", "3");
         return std::vector<std::string>{"/usr/bin/timeout", "60", STIFFRT_BIN, "--config", dir() + "/f_dup2.yaml",
                                         "--lockstep", "--seconds", "3"};
       },
       0, "feedback implausible in "},
      {"FaultBusDownPassesReplay",
       [] { return record_fault_then_replay("f_bus", "{bus_down: {start_tick: 1500, duration_ticks: 50}}", "5"); }, 0, ""},
      // ---- integrity counters
      {"RecordToDevFull",
       [] {
         return run_args(kConfigDir + "/demo_4link_sim.yaml", {"--lockstep", "--seconds", "0.2", "--record-can", "/dev/full"});
       },
       3, "the record is incomplete"},
  };
}

class Hostile : public ::testing::TestWithParam<Row> {};

TEST_P(Hostile, GivesItsExitCodeAndItsWords) { stiffrt::test_support::expect_exit_code_and_words(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Table, Hostile, ::testing::ValuesIn(table()), stiffrt::test_support::row_name);

}  // namespace
