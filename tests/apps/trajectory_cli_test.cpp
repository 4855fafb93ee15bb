// stiffrt-analyze trajectory and the --base/--tip flags, run as programs. The
// trajectory's σ (eq. 8) and SFP extent at the first and last active rows of
// a hand-written CSV are checked against a closed form of the two-joint arm
// of tests/core/data/frame_links.urdf (J written out here); its SVG is
// well-formed with the initial/final/intermediate groups of each plane.
#include <Eigen/LU>
#include <Eigen/QR>
#include <nlohmann/json.hpp>
#include <tuple>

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
  return scratch_file("trajectory.csv",
                      "t_s,mode,q1_rad,q2_rad\n"
                      "0.01,hold,0.3,0.4\n"
                      "0.02,active,0.3,0.4\n"
                      "0.03,active,0.4,0.5\n"
                      "0.04,active,0.5,0.55\n"
                      "0.05,active,0.6,0.6\n"
                      "0.06,shutdown,0.9,0.9\n");
}

// Property: the first and last active rows (not the hold or shutdown rows)
// are the initial and final poses, and their σ and SFP extent are the closed form.
TEST(TrajectoryCli, SigmaAndSfpAtBothEndsAreTheClosedForm) {
  const std::string csv = write_csv();
  nlohmann::json j;
  ASSERT_TRUE(run_json("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + csv + "' --json", j));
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
  // Two joints for six task coordinates: the SFP contains lines, its
  // projected extent is unbounded (null in JSON).
  EXPECT_TRUE(j["sfp_projected_extent_initial_m"].is_null()) << j.dump();
  // --until 0.04 drops the last active row: the final pose is t = 0.04.
  nlohmann::json k;
  ASSERT_TRUE(run_json("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --until 0.04 --csv '" + csv + "' --json", k));
  EXPECT_EQ(k["active_rows"].get<int>(), 3);
  double s2, e2;
  closed_form(0.5, 0.55, s2, e2);
  EXPECT_NEAR(k["sigma_final_m"].get<double>(), s2, 1e-12 * s2);
  std::filesystem::remove(csv);
}

const std::string kLwr = "--config '" STIFFRT_CONFIG_DIR "/robots/kuka_lwr4.yaml'";
const std::string kLwrKc = "--kc 3000,3000,3000,300,300,300";

// Three active poses of the LWR 4 (7 joints, 6-D task: one degree of redundancy).
std::string write_lwr_csv() {
  return scratch_file("lwr_trajectory.csv",
                      "t_s,mode,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad\n"
                      "0.50,active,-1.0769,-0.2321,0.3927,-0.7487,-1.6284,0.9250,-0.6632\n"
                      "0.60,active,-0.8,-0.2,0.3,-0.75,-1.7,0.95,-0.68\n"
                      "0.70,active,0.05,-0.2,-0.08,-0.75,-2.2,1.16,-0.8\n");
}

// The SFP's support along y, max δy over {|W Jᵀ Kc δx|∞ ≤ 1}, for a 7 x 6
// B = W Jᵀ Kc of rank 6 with left kernel w: by LP duality
// min_μ ‖g − μ w‖₁ with g = B⁺ᵀ e_y, minimised at a breakpoint μ = gᵢ/wᵢ.
double support_y(const Eigen::MatrixXd& J, const Eigen::VectorXd& kc, const Eigen::VectorXd& limits) {
  Eigen::MatrixXd B = J.transpose() * kc.asDiagonal();
  for (int i = 0; i < B.rows(); ++i) B.row(i) /= limits[i];
  const Eigen::VectorXd g = B.completeOrthogonalDecomposition().pseudoInverse().transpose() * Eigen::VectorXd::Unit(6, 1);
  const Eigen::VectorXd w = Eigen::FullPivLU<Eigen::MatrixXd>(B.transpose()).kernel().col(0);
  double best = 1e300;
  for (int i = 0; i < w.size(); ++i) {
    if (std::abs(w[i]) > 1e-12) best = std::min(best, (g - (g[i] / w[i]) * w).cwiseAbs().sum());
  }
  return best;
}

// Property: on the LWR 4 the projected SFP extent along y at the first and
// last pose is the closed-form support above, with J, the torque limits
// from `stiffrt-analyze model` (whose J is cross-checked against KDL in
// ctest); it is at least the extent along the ray (the ray lies in the SFP).
TEST(TrajectoryCli, ProjectedSfpExtentIsTheClosedFormSupport) {
  const std::string csv = write_lwr_csv();
  nlohmann::json j;
  ASSERT_TRUE(run_json("trajectory " + kLwr + " " + kLwrKc + " --direction 0,1,0 --csv '" + csv + "' --json", j));
  Eigen::VectorXd kc(6);
  kc << 3000, 3000, 3000, 300, 300, 300;
  // The CSV's first and last rows in degrees (12 digits).
  for (const auto& [q, key, ray] : {std::tuple{"-61.7018249576,-13.298350425,22.5000526148,-42.8973501214,-93.3004473591,52.9985960496,-37.9985609731",
                                               "sfp_projected_extent_initial_m", "sfp_extent_initial_m"},
                                    std::tuple{"2.86478897565,-11.4591559026,-4.58366236105,-42.9718346348,-126.050714929,66.4631042352,-45.8366236105",
                                               "sfp_projected_extent_final_m", "sfp_extent_final_m"}}) {
    nlohmann::json mj;
    ASSERT_TRUE(run_json("model " + kLwr + " --q-deg " + q + " --json", mj));
    Eigen::MatrixXd J(6, 7);
    for (int r6 = 0; r6 < 6; ++r6) {
      for (int c = 0; c < 7; ++c) J(r6, c) = mj["jacobian"][r6][c].get<double>();
    }
    Eigen::VectorXd lim(7);
    for (int i = 0; i < 7; ++i) lim[i] = mj["torque_limits_Nm"][i].get<double>();
    const double expected = support_y(J, kc, lim);
    EXPECT_NEAR(j[key].get<double>(), expected, 1e-9 * expected) << key;
    EXPECT_GE(j[key].get<double>(), j[ray].get<double>() * (1 - 1e-12)) << key;
  }
  std::filesystem::remove(csv);
}

// Property: the figure is well-formed SVG with the first (blue), last (red)
// and intermediate SFP projections of each of the xy, xz and yz planes in
// named groups; a model whose SFP is unbounded (two joints, a 6-D task) has
// no polygon to draw and says so.
TEST(TrajectoryCli, SvgIsWellFormedWithThreePlanes) {
  const std::string csv = write_lwr_csv();
  expect_svg_groups("trajectory " + kLwr + " " + kLwrKc + " --direction 0,1,0 --csv '" + csv + "'",
                    {"sfp-xy-initial", "sfp-xy-final", "sfp-xy-1", "sfp-xz-initial", "sfp-xz-final", "sfp-yz-initial",
                     "sfp-yz-final", "legend"});
  const std::string two = write_csv();
  expect_bad_input("trajectory " + kFrames + " " + kKc + " --direction 0,1,0 --csv '" + two + "' --svg '" +
                       temp_path("unbounded.svg") + "'",
                   "is unbounded");
  std::filesystem::remove(csv);
  std::filesystem::remove(two);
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
