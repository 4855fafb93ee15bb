// stiffrt-analyze region and sweep, run as programs: their numbers for the
// paper's 2-link arm against closed forms computed here (2-link kinematics,
// eq. (8), the SFP's min_i 1/|(Wτ Jᵀ Kc d)_i|, and the exact SFR by inverse
// kinematics), the SVG's structure, and one-line errors with exit 2.
#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

const std::vector<double> kL = {0.14, 0.12};  // Fig. 1
const Eigen::Vector2d kTauLim(3.0, 2.0);      // |τ1| ≤ 3, |τ2| ≤ 2 N·m
const std::string k2Link = "--config '" + kConfigDir + "paper_2link.yaml'";
const std::string kBare2Link = "--config '" + kConfigDir + "robots/paper_2link.yaml'";

Eigen::Vector2d deg2rad(double a, double b) { return {a * M_PI / 180.0, b * M_PI / 180.0}; }

nlohmann::json region_json(const std::string& args) {
  const RunResult r = run_cli("region " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

// Exact SFR extent along d: the end effector sits at x0 + s d (inverse
// kinematics, same elbow branch as q0), the force is Kc s d, the torques
// are J(q(s))ᵀ Kc s d; the first s where one reaches its limit (bisection).
double exact_sfr_extent(const Eigen::Vector2d& q0, const Eigen::Vector2d& d, int& joint) {
  const Eigen::Vector2d x0 = planar_fk(kL, q0);
  const Eigen::Matrix2d K = paper_kc();
  const double elbow = q0[1] >= 0 ? 1.0 : -1.0;
  auto ratio = [&](double s, Eigen::Vector2d& tau) {
    const Eigen::Vector2d p = x0 + s * d;
    const double c2 = (p.squaredNorm() - kL[0] * kL[0] - kL[1] * kL[1]) / (2 * kL[0] * kL[1]);
    if (std::abs(c2) > 1.0) return -1.0;  // left the workspace
    const double q2 = elbow * std::acos(c2);
    const double q1 = std::atan2(p.y(), p.x()) - std::atan2(kL[1] * std::sin(q2), kL[0] + kL[1] * std::cos(q2));
    tau = planar_jacobian(kL, Eigen::Vector2d(q1, q2)).transpose() * K * (s * d);
    return tau.cwiseAbs().cwiseQuotient(kTauLim).maxCoeff();
  };
  Eigen::Vector2d tau;
  double lo = 0.0, hi = 1e-5;
  while (ratio(hi, tau) < 1.0) {
    if (ratio(hi, tau) < 0) return -1.0;
    lo = hi;
    hi += 1e-5;
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratio(mid, tau) < 1.0 ? lo : hi) = mid;
  }
  ratio(hi, tau);
  tau.cwiseAbs().cwiseQuotient(kTauLim).maxCoeff(&joint);
  return hi;
}

struct Case {
  const char* pose;
  Eigen::Vector2d q;
};
const std::vector<Case> kPoses = {{"A", deg2rad(10, 110)}, {"B", deg2rad(31, 59)}};
const std::vector<Eigen::Vector2d> kDirections = {{0, -1}, {1, 0}, {-1, 0.5}, {0.3, -1}, {-0.6, -0.8}};

std::string dir_arg(const Eigen::Vector2d& d) {
  return "--direction " + std::to_string(d.x()) + "," + std::to_string(d.y());
}

// x0 is the closed-form 2-link forward kinematics at q0.
TEST(RegionCli, X0IsClosedFormForwardKinematics) {
  for (const auto& c : kPoses) {
    const auto j = region_json(k2Link + " --pose " + c.pose + " --directions 36");
    const Eigen::Vector2d x0 = planar_fk(kL, c.q);
    EXPECT_NEAR(j["x0_m"][0].get<double>(), x0.x(), 1e-12);
    EXPECT_NEAR(j["x0_m"][1].get<double>(), x0.y(), 1e-12);
  }
}

// SFP extent = min_i 1/|(Wτ Jᵀ Kc d)_i| with the closed-form J, and the SFE
// extent = eq. (8), for both poses and several directions (not unit-length).
TEST(RegionCli, SfpAndSfeExtentsMatchClosedForms) {
  const Eigen::Matrix2d K = paper_kc();
  const Eigen::Matrix2d W = kTauLim.cwiseInverse().asDiagonal();
  for (const auto& c : kPoses) {
    const Eigen::MatrixXd J = planar_jacobian(kL, c.q);
    for (const auto& d_raw : kDirections) {
      const auto j = region_json(k2Link + " --pose " + c.pose + " " + dir_arg(3.0 * d_raw) + " --directions 36");
      const Eigen::Vector2d d = d_raw.normalized();
      const Eigen::Vector2d t = (W * J.transpose() * K * d).cwiseAbs();
      int joint = 0;
      const double sfp = (1.0 / t.array()).minCoeff(&joint);
      EXPECT_NEAR(j["extent_m"]["sfp"].get<double>(), sfp, 1e-9 * sfp) << c.pose << " d=" << d.transpose();
      EXPECT_EQ(j["sfp_limiting_joint"].get<int>(), joint + 1);
      const double sigma = planar_sigma_eq8(J, K, kTauLim, d);  // eq. (5), (8)
      EXPECT_NEAR(j["extent_m"]["sfe"].get<double>(), sigma, 1e-9 * sigma);
      // The ellipse is inscribed in the polytope: σ ≤ SFP extent in every direction.
      EXPECT_LE(sigma, sfp * (1 + 1e-12));
    }
  }
}

// SFE semi-axes are 1/sqrt(eigenvalues) of A = Kc J Wτ² Jᵀ Kc and the axes its
// eigenvectors (up to sign), major first.
TEST(RegionCli, SfeAxesAreEigenvectorsOfEq5) {
  const Eigen::Matrix2d K = paper_kc();
  const Eigen::Matrix2d W = kTauLim.cwiseInverse().asDiagonal();
  for (const auto& c : kPoses) {
    const auto j = region_json(k2Link + " --pose " + c.pose + " --directions 36");
    const Eigen::MatrixXd J = planar_jacobian(kL, c.q);
    const Eigen::Matrix2d A = K * J * W * W * J.transpose() * K;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(A);  // ascending: major axis first
    for (int i = 0; i < 2; ++i) {
      const double semi = 1.0 / std::sqrt(eig.eigenvalues()[i]);
      EXPECT_NEAR(j["sfe"]["semi_axes_m"][i].get<double>(), semi, 1e-9 * semi);
      const Eigen::Vector2d axis(j["sfe"]["axes"][0][i].get<double>(), j["sfe"]["axes"][1][i].get<double>());
      EXPECT_NEAR(std::abs(axis.dot(eig.eigenvectors().col(i))), 1.0, 1e-9);
    }
  }
}

// The SFR extent of the eq. (3) march equals the exact answer (inverse
// kinematics + Jᵀ(q) Kc δx) to within the step's first-order error, the same
// joint saturates, and the error shrinks with the step.
TEST(RegionCli, SfrExtentMatchesInverseKinematicsAndConverges) {
  for (const auto& c : kPoses) {
    for (const auto& d : kDirections) {
      int joint = -1;
      const double exact = exact_sfr_extent(c.q, d.normalized(), joint);
      ASSERT_GT(exact, 0.0) << "closed form left the workspace";
      const auto coarse = region_json(k2Link + " --pose " + c.pose + " " + dir_arg(d) + " --directions 8 --step 1e-3");
      const auto fine = region_json(k2Link + " --pose " + c.pose + " " + dir_arg(d) + " --directions 8 --step 1e-5");
      const double e_coarse = std::abs(coarse["extent_m"]["sfr"].get<double>() - exact);
      const double e_fine = std::abs(fine["extent_m"]["sfr"].get<double>() - exact);
      EXPECT_LT(e_fine, 2e-3 * exact) << c.pose << " d=" << d.transpose() << " exact " << exact;
      EXPECT_LE(e_fine, e_coarse + 1e-9) << c.pose << " d=" << d.transpose();
      EXPECT_EQ(fine["saturating_joint"].get<int>(), joint + 1) << c.pose << " d=" << d.transpose();
    }
  }
}

// The SFR polygon through N boundary points at equal angles, all at radius in
// [min, max], has area between (N/2) r² sin(2π/N) for r = min and r = max.
TEST(RegionCli, SfrAreaIsBoundedByItsExtremeExtents) {
  for (const auto& c : kPoses) {
    const int n = 90;
    const auto j = region_json(k2Link + " --pose " + c.pose + " --directions " + std::to_string(n));
    const double rmin = j["sfr"]["min_extent_m"], rmax = j["sfr"]["max_extent_m"], area = j["sfr"]["area_m2"];
    const double k = 0.5 * n * std::sin(2 * M_PI / n);
    EXPECT_GT(rmin, 0.0);
    EXPECT_GE(area, k * rmin * rmin);
    EXPECT_LE(area, k * rmax * rmax);
    const double along = j["extent_m"]["sfr"];
    EXPECT_GE(along, rmin * (1 - 1e-9));
    EXPECT_LE(along, rmax * (1 + 1e-9));
  }
}

// A bare robot model with --kc gives the same answer as the analysis config.
TEST(RegionCli, BareModelWithKcEqualsAnalysisConfig) {
  const auto a = region_json(k2Link + " --q-deg 10,110 --direction 0,-1 --directions 36");
  const auto b = region_json(kBare2Link + " --kc 1000,200,200,2000 --q-deg 10,110 --direction 0,-1 --directions 36");
  EXPECT_EQ(a["extent_m"], b["extent_m"]);
  EXPECT_EQ(a["saturating_joint"], b["saturating_joint"]);
}

// --svg writes well-formed XML with the arm, SFR, SFP, SFE and force groups.
TEST(RegionCli, SvgIsWellFormedWithExpectedGroups) {
  expect_svg_groups("region " + k2Link + " --pose A --directions 72",
                    {"arm-q0", "sfr-xy", "sfp-xy", "sfe-xy", "sfr-force-xy", "force-polytope-xy", "force-ellipsoid-xy",
                     "legend", "axes"});
}

// Sweep (Fig. 2): each trace point lies on the ray (FK(q) = x0 + s d) and its
// eq. (3) torque agrees with the direct form Jᵀ(q) Kc s d to first order.
TEST(SweepCli, TracePointsAreOnTheRayAndTorquesMatchDirectForm) {
  nlohmann::json j;
  ASSERT_TRUE(run_json("sweep " + k2Link + " --poses A,B --json", j));
  ASSERT_EQ(j["curves"].size(), 2u);
  const Eigen::Vector2d d(0, -1);
  for (std::size_t c = 0; c < 2; ++c) {
    const auto& cur = j["curves"][c];
    const Eigen::Vector2d x0 = planar_fk(kL, kPoses[c].q);
    ASSERT_GT(cur["trace"].size(), 10u);
    for (const auto& p : cur["trace"]) {
      const Eigen::Vector2d q(p["q_rad"][0].get<double>(), p["q_rad"][1].get<double>());
      const double s = p["s_m"];
      EXPECT_LT((planar_fk(kL, q) - (x0 + s * d)).norm(), 1e-6);
      const Eigen::Vector2d tau_direct = planar_jacobian(kL, q).transpose() * paper_kc() * (s * d);
      const Eigen::Vector2d tau(p["tau_Nm"][0].get<double>(), p["tau_Nm"][1].get<double>());
      EXPECT_LT((tau - tau_direct).cwiseAbs().maxCoeff(), 0.01);
    }
    int joint = -1;
    const double exact = exact_sfr_extent(kPoses[c].q, d, joint);
    EXPECT_NEAR(cur["extent_m"].get<double>(), exact, 2e-3 * exact);
    EXPECT_EQ(cur["saturating_joint"].get<int>(), joint + 1);
  }
}

// A 6-D task (LWR 4 model file): the regions are the translational 3-D
// section, reported as volumes. The SFP extent along x is min_i 1/|(Wτ Jᵀ Kc e_x)_i|
// from the model's own Jacobian (stiffrt-analyze model), and the SFR volume
// lies between the balls of its smallest and largest extents.
TEST(RegionCli, SixDimensionalTaskReportsTranslationalVolumes) {
  const std::string lwr = "--config '" + kConfigDir + "robots/kuka_lwr4.yaml'";
  const std::string q = " --q-deg 0,30,0,-60,0,45,0";
  const auto j = region_json(lwr + " --kc 2500,2500,2500,250,250,250" + q + " --direction 1,0,0,0,0,0 --directions 200");
  ASSERT_TRUE(j["sfr"].contains("volume_m3")) << j.dump();
  ASSERT_TRUE(j["sfp"].contains("volume_m3")) << j.dump();
  EXPECT_FALSE(j["sfr"].contains("area_m2"));
  nlohmann::json mj;
  ASSERT_TRUE(run_json("model " + lwr + q + " --json", mj));
  Eigen::MatrixXd J(6, 7);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 7; ++c) J(r, c) = mj["jacobian"][r][c].get<double>();
  Eigen::VectorXd lim(7);
  for (int i = 0; i < 7; ++i) lim[i] = mj["torque_limits_Nm"][i].get<double>();
  Eigen::VectorXd kc(6);
  kc << 2500, 2500, 2500, 250, 250, 250;
  Eigen::VectorXd ex = Eigen::VectorXd::Zero(6);
  ex[0] = 1.0;
  const Eigen::VectorXd t = (J.transpose() * kc.asDiagonal() * ex).cwiseQuotient(lim).cwiseAbs();
  const double sfp = 1.0 / t.maxCoeff();
  EXPECT_NEAR(j["extent_m"]["sfp"].get<double>(), sfp, 1e-9 * sfp);
  const double rmin = j["sfr"]["min_extent_m"], rmax = j["sfr"]["max_extent_m"], vol = j["sfr"]["volume_m3"];
  EXPECT_GT(rmin, 0.0);
  EXPECT_GE(vol, 4.0 / 3.0 * M_PI * rmin * rmin * rmin);
  EXPECT_LE(vol, 4.0 / 3.0 * M_PI * rmax * rmax * rmax);
  EXPECT_EQ(j["sfe"]["semi_axes_m"].size(), 6u);
}

// A 6-D task's figure shows the SFR, SFP, SFE and force regions in each
// coordinate plane of translation (xy, xz, yz), as the paper's Fig. 11.
TEST(RegionCli, SixDimensionalSvgHasThreePlaneSections) {
  std::vector<std::string> groups;
  for (const std::string plane : {"xy", "xz", "yz"}) {
    for (const std::string g : {"sfr-", "sfp-", "sfe-", "sfr-force-", "force-polytope-", "force-ellipsoid-"}) {
      groups.push_back(g + plane);
    }
  }
  expect_svg_groups("region --config '" + kConfigDir +
                        "robots/kuka_lwr4.yaml' --kc 2500,2500,2500,250,250,250 --q-deg 0,30,0,-60,0,45,0"
                        " --direction 1,0,0,0,0,0 --directions 50",
                    groups);
}

TEST(SweepCliErrors, BadInputIsOneLineAndExit2) {
  expect_bad_inputs("sweep " + k2Link, {{"--poses A,Q", "no configuration 'Q'"},
                                        {"--pose A --direction 0,0", "zero length"},
                                        {"--pose A --bogus", "unknown flag --bogus"},
                                        {"--q-deg 1,2,3", "got 3 angles, the model has 2 joints"},
                                        {"--pose A --kc 1000,0,0,-1", "symmetric positive definite"}});
}

const std::string kRegion2Link = "region " + k2Link;

TEST(RegionCliErrors, UnknownFlag) { expect_bad_inputs(kRegion2Link, {{"--pose A --bogus 1", "--bogus"}}); }

TEST(RegionCliErrors, WrongNumberOfJointAngles) {
  expect_bad_inputs(kRegion2Link, {{"--q-deg 10,20,30", "got 3 angles, the model has 2 joints"}});
}

TEST(RegionCliErrors, ZeroLengthDirection) { expect_bad_inputs(kRegion2Link, {{"--pose A --direction 0,0", "zero length"}}); }

TEST(RegionCliErrors, WrongDimensionDirection) {
  expect_bad_inputs(kRegion2Link, {{"--pose A --direction 1,0,0", "got 3 components"}});
}

TEST(RegionCliErrors, SingularPose) {
  expect_bad_inputs(kRegion2Link, {{"--q-deg 30,0", "singular"}, {"--q-deg 30,180", "singular"}});
}

TEST(RegionCliErrors, KcNotSpdOrWrongSize) {
  expect_bad_inputs(kRegion2Link, {{"--pose A --kc 1000,0,0,-5", "symmetric positive definite"},
                                   {"--pose A --kc 1000,200,300,2000", "symmetric positive definite"},
                                   {"--pose A --kc 1,2,3", "got 3 values"},
                                   {"--pose A --q-deg 1,2", "exactly one of"}});
  expect_bad_input("region " + kBare2Link + " --q-deg 10,110 --direction 0,-1", "--kc: required");
}

TEST(RegionCliErrors, UnreadableConfig) {
  expect_bad_input("region --config /nonexistent/analysis.yaml --q-deg 1,2 --direction 0,1", "/nonexistent/analysis.yaml");
}

TEST(RegionCliErrors, AnalysisConfigIsStrict) {
  const std::string path = temp_path("analysis.yaml");
  write_file(path, "robot: " + kConfigDir + "robots/paper_2link.yaml\nstiffnes_N_per_m: [[1, 0], [0, 1]]\n");
  expect_bad_input("region --config '" + path + "' --q-deg 10,110 --direction 0,-1", "unknown key 'stiffnes_N_per_m'");
  write_file(path, "robot: " + kConfigDir + "robots/paper_2link.yaml\nstiffness_N_per_m: [[1000, 0], [0]]\n");
  expect_bad_input("region --config '" + path + "' --q-deg 10,110 --direction 0,-1", "stiffness_N_per_m[1]");
  write_file(path, "robot: " + kConfigDir + "robots/paper_2link.yaml\nstiffness_N_per_m: [[1000, 0], [0, 1000]]\n"
                   "configurations:\n  A: [10, 20, 30]\n");
  expect_bad_input("region --config '" + path + "' --pose A --direction 0,-1", "configurations.A: 3 angles");
  write_file(path, "robot: nowhere.yaml\n");
  expect_bad_input("region --config '" + path + "' --q-deg 10,110 --direction 0,-1", "cannot open");
  std::filesystem::remove(path);
}

TEST(RegionCliErrors, UnknownPoseName) { expect_bad_inputs(kRegion2Link, {{"--pose C", "no configuration 'C'"}}); }

TEST(RegionCliErrors, BadStepOrDirections) {
  expect_bad_inputs(kRegion2Link, {{"--pose A --step 0", "--step"}, {"--pose A --directions 2.5", "--directions"}});
}

// Bug 6 of issue 21: a step that would never end is refused at once, with
// the smallest step allowed; so is a call whose marches could take more
// than the per-call budget, and sweep takes the same bound.
TEST(RegionCliErrors, StepTooSmallToEndIsRefused) {
  for (const char* step : {"1e-300", "1e-8", "1e-6"}) {
    expect_bad_input(kRegion2Link + " --pose A --step " + step, "2e-06 <= step <= 0.1");
  }
  expect_bad_input(kRegion2Link + " --pose A --step 2e-6 --directions 100000", "at most 2.5e+08 a call");
  expect_bad_input("sweep " + k2Link + " --pose A --step 1e-300", "2e-06 <= step <= 0.1");
}

}  // namespace
}  // namespace stiffrt::test_cli
