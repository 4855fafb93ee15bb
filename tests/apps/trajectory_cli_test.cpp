// stiffrt-analyze trajectory and the --base/--tip flags, run as programs. The
// trajectory's σ (eq. 8) and SFP extent at the first and last active rows of
// a hand-written CSV are checked against a closed form of the two-joint arm
// of tests/core/data/frame_links.urdf (J written out here); its SVG is
// well-formed with the initial/final/intermediate groups of each plane.
#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

const std::string kFrames = "--config '" STIFFRT_TEST_DATA_DIR "/frame_links.urdf'";
const std::string kKc = "--kc 1000,1500,2000,10,10,10";

// frame_links.urdf: joint 1 about z at (0, 0, 0.3); joint 2 about the turned
// y axis at (0, 0, 0.5); the tool at (0.25, 0, 0.1) in link 2. Rows [v; ω].
Eigen::Matrix<double, 6, 2> frames_jacobian(double q1, double q2) {
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(q1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R2 = R1 * Eigen::AngleAxisd(q2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d p1(0, 0, 0.3), p2(0, 0, 0.5);
  const Eigen::Vector3d p = p2 + R2 * Eigen::Vector3d(0.25, 0, 0.1);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), y = R1 * Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 6, 2> J;
  J.col(0) << z.cross(p - p1), z;
  J.col(1) << y.cross(p - p2), y;
  return J;
}

// σ = (dᵀ Kc J W² Jᵀ Kc d)^(-1/2) and the SFP extent min_i 1/|(W Jᵀ Kc d)_i|, with W = diag(1/10, 1/10).
void closed_form(double q1, double q2, double& sigma, double& sfp) {
  const Eigen::Matrix<double, 6, 2> J = frames_jacobian(q1, q2);
  Eigen::Matrix<double, 6, 1> k;
  k << 1000, 1500, 2000, 10, 10, 10;
  const Eigen::Matrix<double, 6, 6> K = k.asDiagonal();
  Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
  d[1] = 1.0;
  const Eigen::Vector2d b = 0.1 * (J.transpose() * K * d);
  sigma = 1.0 / std::sqrt(b.squaredNorm());
  sfp = 1.0 / b.cwiseAbs().maxCoeff();
}

std::string write_csv() {
  const std::string path = temp_path("trajectory.csv");
  write_file(path,
             "t_s,mode,q1_rad,q2_rad\n"
             "0.01,hold,0.3,0.4\n"
             "0.02,active,0.3,0.4\n"
             "0.03,active,0.4,0.5\n"
             "0.04,active,0.5,0.55\n"
             "0.05,active,0.6,0.6\n"
             "0.06,shutdown,0.9,0.9\n");
  return path;
}

// Property: the first and last active rows (not the hold or shutdown rows)
// are the initial and final poses, and their σ and SFP extent are the closed form.
TEST(TrajectoryCli, SigmaAndSfpAtBothEndsAreTheClosedForm) {
  const std::string csv = write_csv();
  const RunResult r = run_cli("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + csv + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["active_rows"].get<int>(), 4);
  ASSERT_EQ(j["poses"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["poses"][0]["t_s"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(j["poses"][3]["t_s"].get<double>(), 0.05);
  double s0, e0, s1, e1;
  closed_form(0.3, 0.4, s0, e0);
  closed_form(0.6, 0.6, s1, e1);
  EXPECT_NEAR(j["sigma_initial_m"].get<double>(), s0, 1e-12 * s0);
  EXPECT_NEAR(j["sfp_extent_initial_m"].get<double>(), e0, 1e-12 * e0);
  EXPECT_NEAR(j["sigma_final_m"].get<double>(), s1, 1e-12 * s1);
  EXPECT_NEAR(j["sfp_extent_final_m"].get<double>(), e1, 1e-12 * e1);
  // --until 0.04 drops the last active row: the final pose is t = 0.04.
  const RunResult u = run_cli("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --until 0.04 --csv '" + csv + "' --json");
  ASSERT_EQ(u.exit_code, 0) << u.err;
  const auto k = nlohmann::json::parse(u.out);
  EXPECT_EQ(k["active_rows"].get<int>(), 3);
  double s2, e2;
  closed_form(0.5, 0.55, s2, e2);
  EXPECT_NEAR(k["sigma_final_m"].get<double>(), s2, 1e-12 * s2);
  std::filesystem::remove(csv);
}

// Property: the figure is well-formed SVG with the first (blue), last (red)
// and intermediate SFP of each of the xy, xz and yz planes in named groups.
TEST(TrajectoryCli, SvgIsWellFormedWithThreePlanes) {
  const std::string csv = write_csv();
  expect_svg_groups("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + csv + "'",
                    {"sfp-xy-initial", "sfp-xy-final", "sfp-xy-1", "sfp-xz-initial", "sfp-xz-final", "sfp-yz-initial",
                     "sfp-yz-final", "legend"});
  std::filesystem::remove(csv);
}

TEST(TrajectoryCliErrors, BadCsvNamesFileLineAndValue) {
  const std::string csv = temp_path("bad.csv");
  write_file(csv, "t_s,mode,q1_rad\n0.01,active,0.3\n");
  expect_bad_input("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + csv + "'",
                   "expected 't_s,mode,q1_rad,q2_rad'");
  write_file(csv, "t_s,mode,q1_rad,q2_rad\n0.01,active,0.3,0.4\n0.02,active,0.3,abc\n");
  expect_bad_input("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + csv + "'",
                   ":3: q2_rad: 'abc' is not a finite number");
  write_file(csv, "t_s,mode,q1_rad,q2_rad\n0.01,hold,0.3,0.4\n");
  expect_bad_input("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + csv + "'",
                   "fewer than 2 rows in mode active");
  std::filesystem::remove(csv);
}

// Property: --tip on `model` picks the chain of a branching URDF (three
// leaves): tcp gives two joints, finger_left three; without it the error
// lists the leaves and names the flag.
TEST(ChainFlags, TipPicksTheChainAndAmbiguityNamesTheFlag) {
  const std::string tree = "--config '" STIFFRT_TEST_DATA_DIR "/gripper_tree.urdf'";
  RunResult r = run_cli("model " + tree + " --tip tcp --q-deg 0,0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  // q = 0: the TCP sits 0.2 + 0.3 + 0.3 + 0.1 m above the world origin.
  EXPECT_NEAR(j["pose"]["p_m"][2].get<double>(), 0.9, 1e-12) << r.out;
  r = run_cli("model " + tree + " --tip finger_left --q-deg 0,0,0.01 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("model " + tree + " --base link_1 --tip tcp --q-deg 0 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_bad_input("model " + tree + " --q-deg 0,0", "--tip LINK");
  expect_bad_input("region " + tree + " --q-deg 0,0 --kc 1000,1000,1000,10,10,10 --direction 0,1,0",
                   "'finger_left', 'finger_right', 'tcp'");
}

}  // namespace
}  // namespace stiffrt::test_cli
