// stiffrt-analyze map, run as a program: the rows of a 4-link map against
// point-by-point `region` / `optimize` runs and closed forms computed here
// (planar forward kinematics, eq. (8), the reach of the arm); the same bytes
// on any thread count and chunking; range semantics; the figure's structure;
// a 7-DOF map.
#include <functional>

#include "map_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

// The column contract, written out here (capability_table.hpp) for a planar arm of 4 joints.
TEST(AnalyzeMap, HeaderIsTheColumnContract) {
  int code = 0;
  const Csv c = parse_csv(run_map(k4Link + " --box 0.3:0.3:0.1,0.1:0.1:0.1", "header.csv", code));
  ASSERT_EQ(code, 0);
  const std::vector<std::string> want = {
      "x_m", "y_m", "z_m", "reachable", "status", "seed", "ik_error", "sigma_initial_m", "sigma_final_m",
      "sfr_extent_initial_m", "sfr_extent_final_m", "force_max_initial_N", "force_max_final_N", "force_gain",
      "saturating_joint_initial", "saturating_joint_final", "joint_margin_initial", "joint_margin_final",
      "optimizer_iterations", "q_initial_1", "q_initial_2", "q_initial_3", "q_initial_4", "q_final_1", "q_final_2",
      "q_final_3", "q_final_4"};
  EXPECT_EQ(c.header, want);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.text(0, "status"), "ok");
}

// Every row of a 99-point map: the IK posture puts the tool on the point
// (closed-form FK) within the joint limits; σ is eq. (8) at q_initial and
// q_final (closed form); points beyond the reach (0.8 m) are unreachable
// rows, not errors; well inside it they are reached. For every 7th ok row,
// `region` at q_initial and at q_final gives the same σ, SFR extent and
// saturating joint, `optimize` from q_initial the same initial values, and
// force_max = extent × pᵀ Kc p with pᵀ Kc p = 1000 N/m for p = x.
TEST(AnalyzeMap, FourLinkRowsEqualPointByPointRegionAndOptimize) {
  int code = 0;
  const Csv c = parse_csv(run_map(k4Link + kBox99, "four.csv", code));
  ASSERT_EQ(code, 0);
  ASSERT_EQ(c.rows.size(), 99u);
  const Eigen::Vector4d tau_lim(5, 4, 3, 2);
  int unreachable = 0, checked = 0;
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1));
    const Eigen::Vector2d p(c.num(i, "x_m"), c.num(i, "y_m"));
    EXPECT_DOUBLE_EQ(p.x(), 0.08 + (i % 9) * 0.08);  // x fastest
    EXPECT_DOUBLE_EQ(p.y(), -0.4 + (i / 9) * 0.08);
    if (p.norm() > 0.8 + 1e-9) {
      EXPECT_EQ(c.text(i, "status"), "unreachable");
      EXPECT_EQ(c.text(i, "reachable"), "0");
      EXPECT_EQ(c.text(i, "force_max_initial_N"), "nan");
      ++unreachable;
      continue;
    }
    if (p.norm() < 0.1 || p.norm() > 0.75) continue;
    ASSERT_EQ(c.text(i, "status"), "ok") << p.transpose();
    const Eigen::VectorXd qi = joints(c, i, "q_initial_", 4), qf = joints(c, i, "q_final_", 4);
    EXPECT_LT((planar_fk(kL, qi) - p).norm(), 1e-9);
    EXPECT_LT((planar_fk(kL, qf) - p).norm(), 1e-6);
    EXPECT_LE(qi.cwiseAbs().maxCoeff(), 2.967);
    EXPECT_LE(qf.cwiseAbs().maxCoeff(), 2.967 + 1e-12);
    const Eigen::Vector2d d(1, 0);
    const double si = planar_sigma_eq8(planar_jacobian(kL, qi), paper_kc(), tau_lim, d);
    const double sf = planar_sigma_eq8(planar_jacobian(kL, qf), paper_kc(), tau_lim, d);
    EXPECT_NEAR(c.num(i, "sigma_initial_m"), si, 1e-9 * si);
    EXPECT_NEAR(c.num(i, "sigma_final_m"), sf, 1e-9 * sf);
    EXPECT_NEAR(c.num(i, "force_max_initial_N"), 1000.0 * c.num(i, "sfr_extent_initial_m"), 1e-9);
    EXPECT_NEAR(c.num(i, "force_max_final_N"), 1000.0 * c.num(i, "sfr_extent_final_m"), 1e-9);
    if (i % 7 != 0) continue;
    ++checked;
    for (const auto& [q, which] : {std::pair{qi, std::string("initial")}, std::pair{qf, std::string("final")}}) {
      nlohmann::json j;
      ASSERT_TRUE(run_json("region --config '" + kConfigDir + "paper_4link.yaml' --q-deg " + deg_list(q) +
                               " --directions 8 --json", j));
      const double extent = c.num(i, "sfr_extent_" + which + "_m");
      EXPECT_NEAR(j["extent_m"]["sfr"].get<double>(), extent, 1e-4 * extent) << which;
      EXPECT_NEAR(j["extent_m"]["sfe"].get<double>(), c.num(i, "sigma_" + which + "_m"), 1e-9) << which;
      EXPECT_EQ(j["saturating_joint"].get<int>(), static_cast<int>(c.num(i, "saturating_joint_" + which))) << which;
    }
    nlohmann::json o;
    ASSERT_TRUE(run_json(
        "optimize --config '" + kConfigDir + "paper_4link.yaml' --q-deg " + deg_list(qi) + " --json", o));
    EXPECT_NEAR(o["sigma_initial_m"].get<double>(), c.num(i, "sigma_initial_m"), 1e-9 * si);
    EXPECT_NEAR(o["sfr_extent_initial_m"].get<double>(), c.num(i, "sfr_extent_initial_m"),
                1e-4 * c.num(i, "sfr_extent_initial_m"));
    EXPECT_EQ(o["saturating_joint_initial"].get<int>(), static_cast<int>(c.num(i, "saturating_joint_initial")));
  }
  EXPECT_EQ(unreachable, 2);  // (0.72, ±0.4): 0.82 m from the base
  EXPECT_GE(checked, 5);
}

// Determinism: 1, 2 and 3 worker threads write the same bytes.
TEST(AnalyzeMap, ThreadCountDoesNotChangeAByte) {
  int c1 = 0, c2 = 0, c3 = 0;
  const std::string one = run_map(k4Link + kBox99 + " --threads 1", "t1.csv", c1);
  const std::string two = run_map(k4Link + kBox99 + " --threads 2", "t2.csv", c2);
  const std::string three = run_map(k4Link + kBox99 + " --threads 3", "t3.csv", c3);
  ASSERT_EQ(c1, 0);
  ASSERT_EQ(c2, 0);
  ASSERT_EQ(c3, 0);
  EXPECT_EQ(one.size(), two.size());
  EXPECT_TRUE(one == two);
  EXPECT_TRUE(one == three);
}

// Maps are computed 4096 points at a time: on a 4225-point map (without the
// optimisation, to keep it short under the sanitizers), 1 and 2 threads give
// the same bytes, and the rows around the chunk boundary equal maps of that
// one point alone.
TEST(AnalyzeMap, ChunksDoNotChangeARow) {
  const std::string box = " --no-optimize --box 0:0.8:0.0125,-0.4:0.4:0.0125";
  int c1 = 0, c2 = 0;
  const std::string one = run_map(k4Link + box + " --threads 1", "c1.csv", c1);
  const std::string two = run_map(k4Link + box + " --threads 2", "c2.csv", c2);
  ASSERT_EQ(c1, 0);
  ASSERT_EQ(c2, 0);
  EXPECT_TRUE(one == two);
  const std::vector<std::string> lines = split(one, '\n');
  ASSERT_EQ(lines.size(), 4225u + 2u);  // header, rows, the empty piece after the last newline
  for (const std::size_t row : {std::size_t{4095}, std::size_t{4096}, std::size_t{4097}}) {
    const std::vector<std::string> f = split(lines[row + 1], ',');
    int code = 0;
    const std::string one_point = " --box " + f[0] + ":" + f[0] + ":1," + f[1] + ":" + f[1] + ":1";
    const std::string alone = run_map(k4Link + " --no-optimize" + one_point, "alone.csv", code);
    ASSERT_EQ(code, 0);
    EXPECT_EQ(split(alone, '\n')[1], lines[row + 1]) << "row " << row;
  }
}

// a:b:d ends at the last point less than half a step beyond b: 0:0.3:0.1 is
// 4 points despite 3 × 0.1 rounding above 0.3; 0:1:0.4 ends at 0.8.
TEST(AnalyzeMap, RangesIncludeTheEndWithinHalfAStep) {
  int code = 0;
  const Csv a = parse_csv(run_map(k4Link + " --no-optimize --box 0.2:0.5:0.1,0.1:0.1:1", "r1.csv", code));
  ASSERT_EQ(code, 0);
  ASSERT_EQ(a.rows.size(), 4u);
  EXPECT_EQ(a.num(3, "x_m"), 0.2 + 3 * 0.1);
  const Csv b = parse_csv(run_map(k4Link + " --no-optimize --box 0:1:0.4,0.1:0.1:1", "r2.csv", code));
  ASSERT_EQ(b.rows.size(), 3u);
  EXPECT_EQ(b.num(2, "x_m"), 0.8);
  EXPECT_EQ(b.text(0, "optimizer_iterations"), "0");
}

// The figure: well-formed SVG with the three panels, one cell a point, the
// blank ones exactly the rows that are not ok; the base drawn.
TEST(AnalyzeMap, FigureHasThreePanelsAndBlanksTheRowsNotOk) {
  const std::string svg = temp_path("map.svg");
  int code = 0;
  const Csv c = parse_csv(run_map(k4Link + " --box 0:0.8:0.08,-0.4:0.4:0.08 --figure '" + svg + "'", "fig.csv", code));
  ASSERT_EQ(code, 0);
  int not_ok = 0;
  for (std::size_t i = 0; i < c.rows.size(); ++i) not_ok += c.text(i, "status") != "ok";
  EXPECT_GT(not_ok, 0);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, std::pair<int, int>> cells;  // panel id -> (cells, blank)
  std::vector<std::string> groups;
  std::function<void(const tinyxml2::XMLElement*, const std::string&)> walk = [&](const tinyxml2::XMLElement* e,
                                                                                   std::string panel) {
    const char* id = e->Attribute("id");
    if (std::string(e->Name()) == "g" && id) {
      groups.emplace_back(id);
      if (std::string(id).rfind("panel-", 0) == 0) panel = id;
    }
    const char* cls = e->Attribute("class");
    if (std::string(e->Name()) == "rect" && cls && std::string(cls).rfind("cell", 0) == 0) {
      ++cells[panel].first;
      cells[panel].second += std::string(cls) == "cell blank";
    }
    for (const auto* ch = e->FirstChildElement(); ch; ch = ch->NextSiblingElement()) walk(ch, panel);
  };
  walk(doc.RootElement(), "");
  for (const char* panel : {"panel-initial-0", "panel-final-0", "panel-ratio-0"}) {
    EXPECT_EQ(cells[panel].first, static_cast<int>(c.rows.size())) << panel;
    EXPECT_EQ(cells[panel].second, not_ok) << panel;
  }
  EXPECT_TRUE(contains(groups, "base"));
  EXPECT_TRUE(contains(groups, "colour-bar"));
  std::filesystem::remove(svg);
}

// The tool pose at config/demo_lwr4_sim.yaml's simulation.initial_q (rad).
nlohmann::json lwr_start_pose() {
  Eigen::VectorXd q(7);
  q << 0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0;
  nlohmann::json j;
  EXPECT_TRUE(run_json("model --config '" + kConfigDir + "robots/kuka_lwr4.yaml' --q-deg " + deg_list(q) + " --json", j));
  return j;
}

// A 7-DOF arm (the LWR 4 demo): an 18-point box around the start pose's tool
// point. Without --orientations every row holds the start orientation; every
// point is reached; force_max = extent × 1500 N/m (push along -z); the
// optimisation does not lower σ; the IK posture puts the tool on the point.
TEST(AnalyzeMap, SevenDofArmMapHasSensibleColumns) {
  const nlohmann::json start = lwr_start_pose();
  const double x = start["pose"]["p_m"][0], y = start["pose"]["p_m"][1], z = start["pose"]["p_m"][2];
  std::ostringstream box;
  box << std::setprecision(17) << " --box " << x - 0.05 << ":" << x + 0.05 << ":0.05," << y - 0.05 << ":" << y + 0.05
      << ":0.05," << z << ":" << z + 0.05 << ":0.05";
  int code = 0;
  const Csv c = parse_csv(
      run_map("map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --iterations 40" + box.str(), "lwr.csv", code));
  ASSERT_EQ(code, 0);
  ASSERT_EQ(c.rows.size(), 18u);
  ASSERT_EQ(c.header.size(), 3u + 5u + 16u + 14u);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) R(r, k) = start["pose"]["R"][r][k];
  const Eigen::Quaterniond q_start(R);
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i + 1));
    const Eigen::Quaterniond q(c.num(i, "qw"), c.num(i, "qx"), c.num(i, "qy"), c.num(i, "qz"));
    EXPECT_NEAR(std::abs(q.dot(q_start)), 1.0, 1e-12);
    EXPECT_EQ(c.text(i, "orientation"), "0");
    ASSERT_EQ(c.text(i, "status"), "ok");
    EXPECT_GT(c.num(i, "sigma_initial_m"), 0.0);
    EXPECT_GE(c.num(i, "sigma_final_m"), c.num(i, "sigma_initial_m") * (1 - 1e-12));
    EXPECT_NEAR(c.num(i, "force_max_initial_N"), 1500.0 * c.num(i, "sfr_extent_initial_m"), 1e-9);
    EXPECT_NEAR(c.num(i, "force_gain"), c.num(i, "force_max_final_N") / c.num(i, "force_max_initial_N"), 1e-12);
    EXPECT_GE(c.num(i, "joint_margin_final"), 0.0);
    if (i % 6 == 0) {  // the IK posture puts the tool on the point (model at q_initial)
      nlohmann::json m;
      ASSERT_TRUE(run_json("model --config '" + kConfigDir + "robots/kuka_lwr4.yaml' --q-deg " +
                               deg_list(joints(c, i, "q_initial_", 7)) + " --json", m));
      EXPECT_NEAR(m["pose"]["p_m"][0].get<double>(), c.num(i, "x_m"), 1e-8);
      EXPECT_NEAR(m["pose"]["p_m"][1].get<double>(), c.num(i, "y_m"), 1e-8);
      EXPECT_NEAR(m["pose"]["p_m"][2].get<double>(), c.num(i, "z_m"), 1e-8);
    }
  }
}

}  // namespace
}  // namespace stiffrt::test_cli
