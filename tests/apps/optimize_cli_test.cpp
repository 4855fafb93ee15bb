// stiffrt-analyze optimize, run as a program, on the paper's 4-link arm:
// σ (eq. 8, evaluated here from the closed-form planar Jacobian at the
// reported poses) grows, the end effector stays put (closed-form FK), the
// SFR along the disturbance grows; SVG structure; bad input is exit 2.
#include <nlohmann/json.hpp>
#include <tuple>

#include "cli_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

const std::vector<double> kL = {0.2, 0.2, 0.2, 0.2};  // Sec. V-A
const std::string k4Link = "--config '" + kConfigDir + "paper_4link.yaml'";

double sigma_eq8(const Eigen::VectorXd& q, const Eigen::Vector2d& d) {
  return planar_sigma_eq8(planar_jacobian(kL, q), paper_kc(), Eigen::Vector4d(5, 4, 3, 2), d);
}

Eigen::VectorXd vec(const nlohmann::json& a) {
  Eigen::VectorXd v(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) v[i] = a[i].get<double>();
  return v;
}

// For both named poses and a disturbance along x (Fig. 7) and along y.
TEST(OptimizeCli, RaisesSigmaAndKeepsTheEndEffector) {
  for (const char* pose : {"A", "D"}) {
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)}) {
      nlohmann::json j;
      ASSERT_TRUE(run_json("optimize " + k4Link + " --pose " + pose + " --direction " + std::to_string(d.x()) +
                                  "," + std::to_string(d.y()) + " --json", j));
      const Eigen::VectorXd qi = vec(j["q_initial_rad"]), qf = vec(j["q_final_rad"]);
      ASSERT_EQ(qi.size(), 4);
      ASSERT_EQ(qf.size(), 4);
      const double si = sigma_eq8(qi, d), sf = sigma_eq8(qf, d);
      EXPECT_NEAR(j["sigma_initial_m"].get<double>(), si, 1e-9 * si);
      EXPECT_NEAR(j["sigma_final_m"].get<double>(), sf, 1e-9 * sf);
      EXPECT_GT(sf, 1.2 * si) << pose << " d=" << d.transpose();  // a real improvement, not noise
      const double drift = (planar_fk(kL, qf) - planar_fk(kL, qi)).norm();
      EXPECT_LT(drift, 1e-6) << pose;
      EXPECT_LT(j["ee_drift_m"].get<double>(), 1e-6);
      EXPECT_GT(j["sfr_extent_final_m"].get<double>(), j["sfr_extent_initial_m"].get<double>()) << pose;
    }
  }
}

// The initial configuration is the one asked for.
TEST(OptimizeCli, InitialConfigurationIsTheGivenPose) {
  nlohmann::json j;
  ASSERT_TRUE(run_json("optimize " + k4Link + " --q-deg 60,-30,-40,-50 --direction 1,0 --json", j));
  const Eigen::VectorXd qi = vec(j["q_initial_rad"]);
  const double deg[] = {60, -30, -40, -50};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(qi[i], deg[i] * M_PI / 180.0, 1e-12);
}

TEST(OptimizeCli, SvgIsWellFormedWithBothArmsAndRegions) {
  expect_svg_groups("optimize " + k4Link + " --pose A",
                    {"arm-initial", "arm-final", "sfr-initial-xy", "sfr-final-xy", "sfe-initial-xy", "sfe-final-xy",
                     "legend"});
}

// Property: --planes xy draws only the xy plane of a spatial task (the
// paper's Fig. 9: SFR and SFE in xy before and after); without it, all three.
TEST(OptimizeCli, PlanesPicksTheDrawnPlanes) {
  const std::string coman = "optimize --config '" + kConfigDir + "paper_coman_like.yaml' --pose A --iterations 2";
  const std::string svg = temp_path("planes.svg");
  for (const auto& [planes, present, absent] :
       {std::tuple{std::string(" --planes xy"), std::vector<std::string>{"regions-xy", "sfr-initial-xy", "sfr-final-xy",
                                                                        "sfe-initial-xy", "sfe-final-xy"},
                   std::vector<std::string>{"regions-xz", "regions-yz"}},
        std::tuple{std::string(" --planes yz,xz"), std::vector<std::string>{"regions-yz", "regions-xz"},
                   std::vector<std::string>{"regions-xy"}}}) {
    SCOPED_TRACE(planes);
    expect_svg_groups(coman + planes, present, absent);
  }
  expect_bad_input(coman + " --planes xw --svg '" + svg + "'", "'xw' in 'xw' is not a plane of this task; expected a comma list of xy, xz, yz");
  expect_bad_input(coman + " --planes xy,xy --svg '" + svg + "'", "'xy' given twice");
  expect_bad_input(coman + " --planes xy", "only with --svg");
  expect_bad_input("optimize " + k4Link + " --pose A --planes xz --svg '" + svg + "'", "expected a comma list of xy");
}

TEST(OptimizeCliErrors, NonRedundantArm) {
  expect_bad_input("optimize --config '" + kConfigDir + "paper_2link.yaml' --pose A", "needs a redundant arm");
}

const std::string kOptimize4Link = "optimize " + k4Link;

TEST(OptimizeCliErrors, WrongNumberOfJointAngles) {
  expect_bad_inputs(kOptimize4Link, {{"--q-deg 10,20", "got 2 angles, the model has 4 joints"}});
}

TEST(OptimizeCliErrors, UnknownFlagAndBadIterations) {
  expect_bad_inputs(kOptimize4Link, {{"--pose A --fast", "--fast"}, {"--pose A --iterations 0", "--iterations"}});
}

TEST(OptimizeCliErrors, ZeroLengthDirection) {
  expect_bad_inputs(kOptimize4Link, {{"--pose A --direction 0,0", "zero length"}});
}

TEST(OptimizeCliErrors, SingularPoseAndBadKc) {
  expect_bad_inputs(kOptimize4Link, {{"--q-deg 0,0,0,0", "singular"},
                                     {"--pose A --kc 1000,2000,3000", "got 3 values"},
                                     {"--pose A --kc -1000,-2000", "symmetric positive definite"}});
}

}  // namespace
}  // namespace stiffrt::test_cli
