// stiffrt-analyze model, run as a program: bad input gives one line on stderr
// and exit 2; the JSON output matches closed forms of the paper's 2-link arm.
#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace {

using stiffrt::test_cli::expect_bad_input;
using stiffrt::test_cli::expect_bad_inputs;
using stiffrt::test_cli::run_json;
using stiffrt::test_cli::RunResult;
const auto& run = stiffrt::test_cli::run_cli;
const std::string kConfig = STIFFRT_CONFIG_DIR "/robots/";
const std::string kData = STIFFRT_TEST_DATA_DIR "/";

const std::string k2Link = "--config '" + kConfig + "paper_2link.yaml'";

const std::string kModel2Link = "model " + k2Link;

TEST(AnalyzeModel, WrongNumberOfAnglesIsExit2) {
  expect_bad_inputs(kModel2Link, {{"--q-deg 10", "got 1 angles, the model has 2 joints"}, {"--q-deg 10,20,30", "got 3 angles"}});
}

TEST(AnalyzeModel, NonNumberAngleIsExit2) {
  expect_bad_inputs(kModel2Link, {{"--q-deg 10,abc", "item 2 'abc' is not a finite decimal number"},
                                  {"--q-deg 10,", "item 2 '' is not a finite decimal number"},
                                  {"--q-deg 10,inf", "'inf'"}});
}

TEST(AnalyzeModel, UnreadableFileIsExit2) {
  expect_bad_input("model --config /nonexistent/robot.yaml --q-deg 1,2", "/nonexistent/robot.yaml: cannot open");
}

TEST(AnalyzeModel, BadModelIsExit2NamingElementAndValue) {
  expect_bad_input("model --config '" + kData + "negative_mass.urdf' --q-deg 0", "link 'link_1'");
  expect_bad_input("model --config '" + kData + "unknown_key.yaml' --q-deg 0", "lenght_m");
}

TEST(AnalyzeModel, UnknownFlagIsExit2) {
  expect_bad_inputs(kModel2Link, {{"--q-deg 10,110 --frobnicate", "unknown flag --frobnicate"},
                                  {"10,110", "unexpected argument '10,110'"}});
}

TEST(AnalyzeModel, MissingFlagIsExit2) {
  expect_bad_input(kModel2Link, "missing required flag --q-deg");
  expect_bad_input("model --q-deg 1,2", "missing required flag --config");
  expect_bad_input(kModel2Link + " --q-deg", "--q-deg needs a value");
}

TEST(AnalyzeModel, UnknownOrNoCommandIsExit2) {
  expect_bad_input("frobnicate", "unknown command 'frobnicate'");
  expect_bad_input("", "no command given");
}

TEST(AnalyzeModel, HelpPrintsUsageAndExits0) {
  const RunResult top = run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("model"), std::string::npos) << top.out;
  const RunResult sub = run("model --help");
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("usage: stiffrt-analyze model --config FILE --q-deg"), std::string::npos) << sub.out;
  EXPECT_TRUE(sub.err.empty());
}

// Property: at the paper's configuration A, q = (10°, 110°), the JSON holds the
// closed-form planar FK x = L1 c1 + L2 c12, y = L1 s1 + L2 s12, its Jacobian,
// the two-link mass matrix of uniform rods (masses and inertias as in the
// YAML), zero gravity torque (horizontal arm) and the paper's torque limits.
TEST(AnalyzeModel, JsonOfPaper2LinkMatchesClosedForms) {
  nlohmann::json j;
  ASSERT_TRUE(run_json("model " + k2Link + " --q-deg 10,110 --json", j));
  const double L1 = 0.14, L2 = 0.12;
  const double q1 = 10.0 * M_PI / 180.0, q2 = 110.0 * M_PI / 180.0;
  const double c1 = std::cos(q1), s1 = std::sin(q1), c12 = std::cos(q1 + q2), s12 = std::sin(q1 + q2);
  constexpr double kTol = 1e-12;
  ASSERT_EQ(j.at("pose").at("xy_m").size(), 2u);
  EXPECT_NEAR(j["pose"]["xy_m"][0].get<double>(), L1 * c1 + L2 * c12, kTol);
  EXPECT_NEAR(j["pose"]["xy_m"][1].get<double>(), L1 * s1 + L2 * s12, kTol);
  EXPECT_NEAR(j["pose"]["R"][0][0].get<double>(), c12, kTol);
  EXPECT_NEAR(j["pose"]["R"][1][0].get<double>(), s12, kTol);
  const auto& J = j.at("jacobian");
  ASSERT_EQ(J.size(), 2u);
  ASSERT_EQ(J[0].size(), 2u);
  EXPECT_NEAR(J[0][0].get<double>(), -L1 * s1 - L2 * s12, kTol);
  EXPECT_NEAR(J[0][1].get<double>(), -L2 * s12, kTol);
  EXPECT_NEAR(J[1][0].get<double>(), L1 * c1 + L2 * c12, kTol);
  EXPECT_NEAR(J[1][1].get<double>(), L2 * c12, kTol);

  const double m1 = 0.3, m2 = 0.2, lc1 = 0.07, lc2 = 0.06, I1 = 4.975e-4, I2 = 2.45e-4;
  const double c2 = std::cos(q2);
  const double M11 = I1 + I2 + m1 * lc1 * lc1 + m2 * (L1 * L1 + lc2 * lc2 + 2 * L1 * lc2 * c2);
  const double M12 = I2 + m2 * (lc2 * lc2 + L1 * lc2 * c2);
  const double M22 = I2 + m2 * lc2 * lc2;
  const auto& M = j.at("mass_matrix");
  EXPECT_NEAR(M[0][0].get<double>(), M11, kTol);
  EXPECT_NEAR(M[0][1].get<double>(), M12, kTol);
  EXPECT_NEAR(M[1][0].get<double>(), M12, kTol);
  EXPECT_NEAR(M[1][1].get<double>(), M22, kTol);
  EXPECT_NEAR(j.at("gravity_Nm")[0].get<double>(), 0.0, kTol);
  EXPECT_NEAR(j.at("gravity_Nm")[1].get<double>(), 0.0, kTol);
  EXPECT_EQ(j.at("torque_limits_Nm"), nlohmann::json::parse("[3.0, 2.0]"));
  EXPECT_EQ(j.at("task"), "planar_xy");
}

// Property: the LWR 4 at q = 0 stands upright: flange at z = 0.11 + 4·0.2 +
// 0.19 + 0.078 m, identity rotation, a 6 x 7 Jacobian whose z joints give
// ω = e_z, and no gravity torque on the vertical (z) joints.
TEST(AnalyzeModel, JsonOfLwr4AtZeroIsUpright) {
  nlohmann::json j;
  ASSERT_TRUE(run_json("model --config '" + kConfig + "kuka_lwr4.yaml' --q-deg 0,0,0,0,0,0,0 --json", j));
  EXPECT_NEAR(j["pose"]["p_m"][2].get<double>(), 0.11 + 0.8 + 0.19 + 0.078, 1e-12);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(j["pose"]["R"][a][b].get<double>(), a == b ? 1.0 : 0.0, 1e-12);
  }
  ASSERT_EQ(j["jacobian"].size(), 6u);
  ASSERT_EQ(j["jacobian"][0].size(), 7u);
  for (int joint : {0, 2, 4, 6}) {
    EXPECT_NEAR(j["jacobian"][5][joint].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(j["gravity_Nm"][joint].get<double>(), 0.0, 1e-9);  // a vertical axis carries no gravity torque
  }
  EXPECT_EQ(j["torque_limits_Nm"], nlohmann::json::parse("[176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0]"));
}

}  // namespace
