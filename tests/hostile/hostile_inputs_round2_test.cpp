// The hostile table, round two (issue 21), input side: model files whose
// depth, loops, lengths or leftover xacro the loaders must refuse or survive,
// YAML tags and line endings, control characters in values, a stiffness the
// loop cannot hold, and a second sender's commands in a recorded log. Each
// row runs the real executable under `timeout` and names the exit code and
// the words of its one-line error (or report), as hostile_process_test.cpp.
// Rows are grouped by the mechanism that refuses them
// (docs/hostile-inputs.md).
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "stiffrt/common/printable.hpp"
#include "stiffrt/common/strict_yaml.hpp"
#include "demo_config.hpp"
#include "process_table.hpp"
#include "scratch_files.hpp"
#include "subprocess.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kConfigDir = STIFFRT_CONFIG_DIR;

std::string dir() {
  static const std::string d = stiffrt::test_support::scratch_dir("hostile2_");
  return d;
}

using stiffrt::test_support::slurp;

std::string write(const std::string& name, const std::string& text) {
  return stiffrt::test_support::write_file(dir(), name, text);
}

using stiffrt::test_support::decode_args;
using stiffrt::test_support::replace;
using stiffrt::test_support::replace_all;
using stiffrt::test_support::run_args;

// The 4-link demo with absolute paths, so that copies can live anywhere.
std::string demo_text() { return stiffrt::test_support::demo_config_text(kConfigDir); }

std::vector<std::string> analyze_model(const std::string& model, const std::string& q_deg,
                                       const std::string& tip = "") {
  std::vector<std::string> a = {"/usr/bin/timeout", "60", STIFFRT_ANALYZE_BIN, "model", "--config", model, "--q-deg", q_deg};
  if (!tip.empty()) a.insert(a.end(), {"--tip", tip});
  return a;
}

// `stiffrt-analyze region` on the paper's 2-link arm at pose A, plus `extra`.
std::vector<std::string> region_args(std::vector<std::string> extra) {
  std::vector<std::string> a = {"/usr/bin/timeout", "60", STIFFRT_ANALYZE_BIN, "region", "--config",
                                std::string(kConfigDir) + "/paper_2link.yaml", "--pose", "A"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// ---- URDFs: a two-joint arm, and what a row adds to it ------------------

std::string inertial(double mass) {
  return "<inertial><origin xyz=\"0.1 0 0\"/><mass value=\"" + std::to_string(mass) +
         "\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"/></inertial>";
}

// base_link -j1-> link1 -j2-> link2 (the tip), both joints about `axis`.
// `extra` goes inside <robot> (more links and joints).
std::string arm_urdf(const std::string& extra = "", const std::string& axis = "0 0 1",
                     const std::string& origin2 = "0.2 0 0") {
  const std::string limit = "<limit lower=\"-2\" upper=\"2\" effort=\"5\" velocity=\"3\"/>";
  return "<?xml version=\"1.0\"?>\n<robot name=\"arm\">\n"
         "<link name=\"base_link\"/>\n"
         "<link name=\"link1\">" + inertial(0.5) + "</link>\n"
         "<link name=\"link2\">" + inertial(0.4) + "</link>\n"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"base_link\"/><child link=\"link1\"/>"
         "<axis xyz=\"" + axis + "\"/>" + limit + "</joint>\n"
         "<joint name=\"j2\" type=\"revolute\"><parent link=\"link1\"/><child link=\"link2\"/>"
         "<origin xyz=\"" + origin2 + "\"/><axis xyz=\"0 0 1\"/>" + limit + "</joint>\n" +
         extra + "</robot>\n";
}

// `count` fixed links in a row below link1 (names grow with the depth, the
// order in which urdfdom's map used to tear the chain down recursively).
std::string deep_fixed_subtree(int count) {
  std::string s;
  s.reserve(static_cast<std::size_t>(count) * 110);
  char name[16], parent[16];
  for (int i = 0; i < count; ++i) {
    std::snprintf(name, sizeof name, "f%06d", i);
    if (i == 0) {
      std::snprintf(parent, sizeof parent, "link1");
    } else {
      std::snprintf(parent, sizeof parent, "f%06d", i - 1);
    }
    s += std::string("<link name=\"") + name + "\"/>\n<joint name=\"j" + name + "\" type=\"fixed\"><parent link=\"" +
         parent + "\"/><child link=\"" + name + "\"/></joint>\n";
  }
  return s;
}

std::string urdf(const std::string& name, const std::string& text) { return write(name + ".urdf", text); }

// ---- logs: a short recorded run of the demo --------------------------------

std::string recorded_log() {
  static const std::string path = stiffrt::test_support::record_demo_run(dir() + "/recorded.log", "0.6");
  return path;
}

// The recorded log with one more line after the first `after` frame lines
// that begin with "(" (the line's time stamp is that frame's).
std::string log_with(const std::string& name, const std::string& frame, std::size_t after) {
  std::istringstream in(slurp(recorded_log()));
  std::string out, line, stamp;
  std::size_t frames = 0;
  while (std::getline(in, line)) {
    out += line + "\n";
    if (line.rfind('(', 0) == 0 && ++frames == after) {
      stamp = line.substr(0, line.find(')') + 1);
      out += stamp + " a " + frame + "\n";  // bus a: joints 1 and 2 (drive ids 1 and 2)
    }
  }
  return write(name + ".log", out);
}

std::vector<std::string> replay_args(const std::string& log) {
  return {"/usr/bin/timeout", "60", STIFFRT_BIN, "replay", "--config", kConfigDir + "/demo_4link_sim.yaml", "--log",
          log, "--compare"};
}

// 001#7FFF7FF000000FFB: MIT torque code 0xFFB on drive 1 of bus a (joint 1,
// limited to 5 N·m): 17.96 N·m on the ±18 N·m torque range (the issue's frame).
const std::string kOverLimitCommand = "001#7FFF7FF000000FFB";

using Row = stiffrt::test_support::ProcessRow;

std::vector<Row> table() {
  return {
      // ---- the strict YAML loader: line endings, tags, control characters
      {"ConfigWithCrOnlyLineEndings",
       [] { return run_args(write("cr_only.yaml", replace_all(demo_text(), "\n", "\r"))); }, 2,
       "line 1, column"},  // the file's first lone CR ends its first comment line
      {"CrOnlyMessageSaysWhatItIs",
       [] { return run_args(write("cr_only2.yaml", replace_all(demo_text(), "\n", "\r"))); }, 2,
       "not followed by a line feed; expected LF or CRLF"},
      {"ConfigWithCrLfLineEndingsRuns",  // the neighbour: Windows line endings are fine
       [] { return run_args(write("crlf.yaml", replace_all(demo_text(), "\n", "\r\n"))); }, 0, "== stiffrt summary"},
      {"LoneCrBeforeCrLfInsideAValue",
       [] { return run_args(write("cr_value.yaml", replace(demo_text(), "torque_rate_Nm_s: 200\n", "torque_rate_Nm_s: 200\r\r\n"))); },
       2, "carriage return"},
      {"EscapedCrInAQuotedValueIsShown",
       [] { return run_args(write("cr_quoted.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s: \"200\\r\""))); },
       2, "got \"200\\r\""},
      {"EscapeSequenceInAValueIsShown",
       [] { return run_args(write("esc.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s: \"\\e[2J200\""))); },
       2, "got \"\\x1B[2J200\""},
      {"TagStrOnANumber",
       [] { return run_args(write("tag_str.yaml", replace(demo_text(), "torque_rate_Nm_s: 200", "torque_rate_Nm_s: !!str 200"))); },
       2, "a YAML tag (!!str)"},
      {"TagPythonObject",
       [] {
         return run_args(write("tag_py.yaml", replace(demo_text(), "torque_rate_Nm_s: 200",
                                                      "torque_rate_Nm_s: !!python/object/apply:os.system [\"true\"]")));
       },
       2, "a YAML tag (!!python/object/apply:os.system)"},
      {"TagLocal",
       [] { return run_args(write("tag_local.yaml", replace(demo_text(), "damping_ratio: 0.7", "damping_ratio: !foo 0.7"))); },
       2, "a YAML tag (!foo)"},
      {"TagNonSpecific",
       [] { return run_args(write("tag_bang.yaml", replace(demo_text(), "damping_ratio: 0.7", "damping_ratio: ! 0.7"))); },
       2, "a YAML tag (!)"},
      {"TagOnAMapping",
       [] { return run_args(write("tag_map.yaml", replace(demo_text(), "limits:\n", "limits: !!map\n"))); }, 2,
       "a YAML tag (!!map)"},
      {"TagInTheModelYaml",
       [] {
         const std::string model = write("tag_model.yaml", replace(slurp(kConfigDir + "/robots/paper_4link.yaml"),
                                                                   "torque_limit_Nm: 5.0", "torque_limit_Nm: !!float 5.0"));
         return run_args(write("tag_model_cfg.yaml", replace(demo_text(), "model: " + kConfigDir + "/robots/paper_4link.yaml",
                                                             "model: " + model)));
       },
       2, "a YAML tag (!!float)"},
      {"QuotedStringsStillWork",  // the neighbour: a quoted string value is no tag
       [] { return run_args(write("quoted_ok.yaml", replace(demo_text(), "fault_damping_Nms_rad: 0.02",
                                                            "fault_damping_Nms_rad: 0.02\n  fault_action: 'damping_only'"))); },
       0, "== stiffrt summary"},
      // ---- model plausibility: lengths, origins, axes
      {"UrdfOrigin1e300",
       [] { return analyze_model(urdf("origin_1e300", arm_urdf("", "0 0 1", "1e300 0 0")), "0,0"); }, 2,
       "implausible offset"},
      {"UrdfOriginJustInsideTheBound",
       [] { return analyze_model(urdf("origin_99", arm_urdf("", "0 0 1", "99 0 0")), "0,0"); }, 0, ""},
      {"UrdfInertialOrigin1e300",
       [] {
         return analyze_model(urdf("inertial_1e300", replace(arm_urdf(), "<origin xyz=\"0.1 0 0\"/>",
                                                             "<origin xyz=\"0 -1e300 0\"/>")),
                              "0,0");
       },
       2, "<inertial>"},
      {"UrdfAxisHugeButAxisLike",  // 0 1e300 0 is the y axis: normalised without overflow
       [] { return analyze_model(urdf("axis_huge", arm_urdf("", "0 1e300 0")), "0,0"); }, 0, ""},
      {"UrdfAxisZeroSaysWhatWasGiven",
       [] { return analyze_model(urdf("axis_zero", arm_urdf("", "0 0 0")), "0,0"); }, 2, "<axis xyz=\"0 0 0\">"},
      {"YamlLinkLength1e300",
       [] {
         const std::string model = write("len_1e300.yaml", replace(slurp(kConfigDir + "/robots/paper_4link.yaml"),
                                                                   "length_m: 0.2", "length_m: 1e300"));
         return analyze_model(model, "0,0,0,0");
       },
       2, "implausible"},
      {"YamlComAt1e300",
       [] {
         const std::string model = write("com_1e300.yaml", replace(slurp(kConfigDir + "/robots/paper_4link.yaml"),
                                                                   "com_m: [0.1, 0.0, 0.0]", "com_m: [1e300, 0.0, 0.0]"));
         return analyze_model(model, "0,0,0,0");
       },
       2, "implausible"},
      // ---- URDF structure: depth, loops, xacro
      {"DeepFixedSubtreeLoads",  // 20 000 fixed links in a row, about 2 MB: no recursion on the file's depth
       [] { return analyze_model(urdf("deep_fixed", arm_urdf(deep_fixed_subtree(20000))), "0,0", "link2"); }, 0,
       "2 joints"},
      {"DeepFixedSubtreeWithoutATipNamesTheLeaves",  // the same file: the fixed chain is a leaf too
       [] { return analyze_model(urdf("deep_fixed2", arm_urdf(deep_fixed_subtree(20000))), "0,0"); }, 2,
       "leaves 'f019999', 'link2'"},
      {"DeepXmlNesting",
       [] {
         std::string nest;
         for (int i = 0; i < 200000; ++i) nest += "<a>";
         for (int i = 0; i < 200000; ++i) nest += "</a>";
         return analyze_model(urdf("deep_xml", replace(arm_urdf(), "<link name=\"base_link\"/>",
                                                       "<link name=\"base_link\">" + nest + "</link>")),
                              "0,0");
       },
       2, "XML nested deeper than"},
      {"SelfParentedLinkOffTheChain",
       [] {
         return analyze_model(urdf("self_parent", arm_urdf("<link name=\"ghost\"/><joint name=\"jg\" type=\"fixed\">"
                                                           "<parent link=\"ghost\"/><child link=\"ghost\"/></joint>\n")),
                              "0,0");
       },
       2, "link 'ghost': is its own parent (joint 'jg')"},
      {"RingOfLinksOffTheChain",
       [] {
         return analyze_model(
             urdf("ring", arm_urdf("<link name=\"ra\"/><link name=\"rb\"/>"
                                   "<joint name=\"jab\" type=\"fixed\"><parent link=\"ra\"/><child link=\"rb\"/></joint>"
                                   "<joint name=\"jba\" type=\"fixed\"><parent link=\"rb\"/><child link=\"ra\"/></joint>\n")),
             "0,0");
       },
       2, "is on a loop of joints"},
      {"LeftoverXacroInclude",
       [] {
         return analyze_model(urdf("xacro_include", replace(arm_urdf(), "<robot name=\"arm\">",
                                                            "<robot name=\"arm\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">"
                                                            "<xacro:include filename=\"parts.xacro\"/>")),
                              "0,0");
       },
       2, "run xacro first"},
      {"LeftoverXacroMacroCall",
       [] {
         return analyze_model(urdf("xacro_macro", replace(arm_urdf(), "<link name=\"base_link\"/>",
                                                          "<link name=\"base_link\"/><xacro:finger side=\"left\"/>")),
                              "0,0");
       },
       2, "<xacro:finger> at line"},
      {"UnexpandedXacroExpression",
       [] { return analyze_model(urdf("xacro_expr", arm_urdf("", "0 0 1", "${length} 0 0")), "0,0"); }, 2,
       "unexpanded xacro expression"},
      // ---- a region step that never ends (bug 6), and its neighbours
      {"RegionStep1e300IsRefusedAtOnce",
       [] { return region_args({"--step", "1e-300"}); }, 2, "2e-06 <= step <= 0.1"},
      {"RegionStep1e8IsRefusedAtOnce", [] { return region_args({"--step", "1e-8"}); }, 2, "2e-06 <= step <= 0.1"},
      {"RegionWorkBeyondTheCallBudgetIsRefused",
       [] { return region_args({"--step", "2e-6", "--directions", "100000"}); }, 2, "at most 2.5e+08 a call"},
      {"RegionSmallestStepRuns", [] { return region_args({"--step", "2e-6", "--directions", "8"}); }, 0, "SFR (eq. 3 march)"},
      // ---- the loop's stability bound on Kc (issue 21, bug 5)
      {"DemoStiffness5000IsRefusedAtStart",
       [] {
         return run_args(write("kc5000.yaml", replace(demo_text(), "stiffness: [[1000, 0], [0, 1000]]",
                                                      "stiffness: [[5000, 0], [0, 5000]]")),
                         {"--lockstep", "--seconds", "2"});
       },
       2, "controller.stiffness: value [[5000, 0], [0, 5000]]: the loop cannot hold it at the start pose"},
      {"DemoStiffness3500IsRefusedByTheMargin",  // stable (s* ~ 4600 N/m) but not at 1.5 x
       [] {
         return run_args(write("kc3500.yaml", replace(demo_text(), "stiffness: [[1000, 0], [0, 1000]]",
                                                      "stiffness: [[3500, 0], [0, 3500]]")),
                         {"--lockstep", "--seconds", "2"});
       },
       2, "the stability margin being 1.5 (limits.stiffness_stability_margin)"},
      {"DemoStiffness2000Runs",  // the neighbour: inside the bound
       [] {
         return run_args(write("kc2000.yaml", replace(demo_text(), "stiffness: [[1000, 0], [0, 1000]]",
                                                      "stiffness: [[2000, 0], [0, 2000]]")),
                         {"--lockstep", "--seconds", "2"});
       },
       0, "== stiffrt summary"},
      {"StabilityMarginBelowOne",
       [] { return run_args(write("margin.yaml", replace(demo_text(), "torque_rate_Nm_s: 200",
                                                         "torque_rate_Nm_s: 200\n  stiffness_stability_margin: 0.5"))); },
       2, "limits.stiffness_stability_margin"},
      {"DriveLagBeyondOneHundredTicks",
       [] { return run_args(write("lag.yaml", replace(demo_text(), "torque_rate_Nm_s: 200",
                                                      "torque_rate_Nm_s: 200\n  drive_torque_lag_s: 0.2"))); },
       2, "limits.drive_torque_lag_s"},
      {"DriveArmatureOfTheWrongLength",
       [] { return run_args(write("armature_len.yaml", replace(demo_text(), "torque_rate_Nm_s: 200",
                                                               "torque_rate_Nm_s: 200\n  drive_armature_kgm2: [0.1, 0.1, 0.1]"))); },
       2, "limits.drive_armature_kgm2: got 3 entries"},
      {"DriveArmatureNegative",
       [] { return run_args(write("armature_neg.yaml", replace(demo_text(), "torque_rate_Nm_s: 200",
                                                               "torque_rate_Nm_s: 200\n  drive_armature_kgm2: -0.1"))); },
       2, "limits.drive_armature_kgm2"},
      // ---- a second sender's command in a log (bug 8)
      {"ReplayRTaggedOverLimitCommandFails",
       [] { return replay_args(log_with("r_tagged", kOverLimitCommand + " R", 700)); }, 1, "above the limit 5 N·m"},
      {"ReplayRTaggedCommandIsASecondSender",
       [] { return replay_args(log_with("r_tagged2", kOverLimitCommand + " R", 700)); }, 1,
       "second sender: 1 command frames"},
      {"ReplayRTaggedSmallCommandStillFails",  // within the limit, still not the loop's
       [] { return replay_args(log_with("r_tagged_small", "001#7FFF7FF000000800 R", 700)); }, 1,
       "the drive obeys whichever command came last"},
      {"ReplayTTaggedOverLimitCommandFails",  // the host's own, over the limit
       [] { return replay_args(log_with("t_tagged", kOverLimitCommand + " T", 700)); }, 1, "above the limit"},
      {"ReplayCleanLogPasses",  // the neighbour: the recorded run as it is
       [] { return replay_args(recorded_log()); }, 0, "result: PASS"},
      {"ReplayCaptureMarkedAllRPasses",  // a capture by another node: every frame R, no second sender
       [] {
         return replay_args(write("all_r.log", replace_all(slurp(recorded_log()), " T\n", " R\n")));
       },
       0, "result: PASS"},
      {"DecodeCrOnlyLog",
       [] { return decode_args(write("cr_only.log", replace_all(slurp(recorded_log()), "\n", "\r"))); }, 2,
       "CR-only line endings?"},
      {"DecodeRTaggedCommandIsReported",
       [] { return decode_args(log_with("r_tagged_decode", kOverLimitCommand + " R", 700)); }, 0,
       "warning: second sender: 1 command frames"},
  };
}

class Hostile2 : public ::testing::TestWithParam<Row> {};

TEST_P(Hostile2, GivesItsExitCodeAndItsWords) { stiffrt::test_support::expect_exit_code_and_words(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Table, Hostile2, ::testing::ValuesIn(table()), stiffrt::test_support::row_name);

// Property: "0 1e300 0" and "0 1 0" are the same axis: the model terms agree.
TEST(Hostile2Model, HugeAxisIsTheUnitAxis) {
  const auto huge = stiffrt::test::run(analyze_model(urdf("axis_huge2", arm_urdf("", "0 1e300 0")), "10,20"), "huge");
  const auto unit = stiffrt::test::run(analyze_model(urdf("axis_unit2", arm_urdf("", "0 1 0")), "10,20"), "unit");
  ASSERT_EQ(huge.exit_code, 0) << huge.err;
  ASSERT_EQ(unit.exit_code, 0) << unit.err;
  EXPECT_EQ(replace_all(huge.out, "axis_huge2", "X"), replace_all(unit.out, "axis_unit2", "X"));
}

std::string yaml_error(const std::string& yaml) {
  try {
    stiffrt::common::load_strict_yaml(yaml, "t.yaml");
  } catch (const stiffrt::common::StrictYamlError& e) {
    return e.what();
  }
  return "";
}

// Property: every tag is refused on the event stream with its line and
// column, as written; quoted and block scalars (which yaml-cpp also tags "!")
// are not tags.
TEST(Hostile2Yaml, TagsAreRefusedWithTheirPlace) {
  EXPECT_NE(yaml_error("a: 1\nb: !!str 200\n").find("t.yaml: line 2, column 4: a YAML tag (!!str)"), std::string::npos)
      << yaml_error("a: 1\nb: !!str 200\n");
  EXPECT_NE(yaml_error("a: !foo 3\n").find("line 1, column 4: a YAML tag (!foo)"), std::string::npos);
  EXPECT_NE(yaml_error("a: ! 3\n").find("a YAML tag (!)"), std::string::npos);
  EXPECT_NE(yaml_error("a: !<tag:yaml.org,2002:int> 3\n").find("a YAML tag (!!int)"), std::string::npos);
  EXPECT_NE(yaml_error("a: !!python/object:os.system [x]\n").find("!!python/object:os.system"), std::string::npos);
  EXPECT_NE(yaml_error("--- !!map\na: 1\n").find("a YAML tag (!!map)"), std::string::npos);
  EXPECT_NE(yaml_error("a: !!seq [1]\n").find("a YAML tag (!!seq)"), std::string::npos);
  for (const char* fine : {"a: '3'\n", "a: \"3\"\n", "a: |\n  text\n", "a: >\n  text\n", "a: x!y\n", "a: [1, 2]\n"}) {
    EXPECT_EQ(yaml_error(fine), "") << fine;
  }
}

// Property: a lone CR is refused where it stands (line by LF, column);
// CRLF is fine.
TEST(Hostile2Yaml, LoneCarriageReturnsAreRefused) {
  EXPECT_NE(yaml_error("a: 1\rb: 2\r").find("t.yaml: line 1, column 5: a carriage return"), std::string::npos)
      << yaml_error("a: 1\rb: 2\r");
  EXPECT_NE(yaml_error("a: 1\nb: 2\r\r\n").find("line 2, column 5"), std::string::npos) << yaml_error("a: 1\nb: 2\r\r\n");
  EXPECT_NE(yaml_error("# only a comment\ra: 1\r").find("line 1, column 17"), std::string::npos);
  EXPECT_EQ(yaml_error("a: 1\r\nb: [1, 2]\r\n"), "");
}

// Property: control characters come back visible, the rest unchanged.
TEST(Hostile2Text, PrintableEscapesControlCharacters) {
  using stiffrt::common::printable;
  EXPECT_EQ(printable("200\r"), "200\\r");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("\x1b[2J\t\n\x7f"), "\\x1B[2J\\t\\n\\x7F");
  EXPECT_EQ(printable("N·m ok"), "N·m ok");
  EXPECT_EQ(printable("abcdef", 3), "abc...");
}

}  // namespace
