// stiffrt-analyze map, run as a program: the rows of a 4-link map against
// point-by-point `region` / `optimize` runs and closed forms computed here
// (planar forward kinematics, eq. (8), the reach of the arm); the same bytes
// on any thread count; the clean stop (through the real SIGINT handler,
// raised by the test hook at a known point: no timing); the figure's
// structure; a 7-DOF map; one-line errors with exit 2; lost output exit 3.
#include <signal.h>
#include <sys/wait.h>

#include <cstdlib>
#include <functional>
#include <iomanip>
#include <map>
#include <sstream>

#include "cli_test_support.hpp"

namespace stiffrt::test_cli {
namespace {

const std::vector<double> kL = {0.2, 0.2, 0.2, 0.2};  // Sec. V-A
const std::string k4Link = "map --config '" + kConfigDir + "paper_4link.yaml'";
const std::string kBox99 = " --box 0.08:0.72:0.08,-0.4:0.4:0.08";  // 9 x 11 = 99 points

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, std::size_t> at;
  double num(std::size_t row, const std::string& col) const { return std::stod(rows[row][at.at(col)]); }
  const std::string& text(std::size_t row, const std::string& col) const { return rows[row][at.at(col)]; }
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Csv parse_csv(const std::string& text) {
  Csv c;
  std::vector<std::string> lines = split(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.empty()) return c;
  c.header = split(lines[0], ',');
  for (std::size_t i = 0; i < c.header.size(); ++i) c.at[c.header[i]] = i;
  for (std::size_t i = 1; i < lines.size(); ++i) c.rows.push_back(split(lines[i], ','));
  return c;
}

// Runs a map into a scratch CSV; its text (exit 0 asserted by the caller via `code`).
std::string run_map(const std::string& args, const std::string& name, int& code, std::string* err = nullptr) {
  const std::string out = temp_path(name);
  const RunResult r = run_cli(args + " --out '" + out + "'");
  code = r.exit_code;
  if (err) *err = r.err;
  std::string text = read_text(out);
  std::filesystem::remove(out);
  return text;
}

std::string deg_list(const Eigen::VectorXd& q) {
  std::ostringstream os;
  os << std::setprecision(17);
  for (int i = 0; i < q.size(); ++i) os << (i ? "," : "") << q[i] * 180.0 / M_PI;
  return os.str();
}

Eigen::VectorXd joints(const Csv& c, std::size_t row, const std::string& prefix, int n) {
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = c.num(row, prefix + std::to_string(j + 1));
  return q;
}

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

// Maps are computed 4096 points at a time: on a 6561-point map, 1 and 2
// threads give the same bytes, and the rows around the chunk boundary equal
// maps of that one point alone.
TEST(AnalyzeMap, ChunksDoNotChangeARow) {
  const std::string box = " --box 0:0.8:0.01,-0.4:0.4:0.01";
  int c1 = 0, c2 = 0;
  const std::string one = run_map(k4Link + box + " --threads 1", "c1.csv", c1);
  const std::string two = run_map(k4Link + box + " --threads 2", "c2.csv", c2);
  ASSERT_EQ(c1, 0);
  ASSERT_EQ(c2, 0);
  EXPECT_TRUE(one == two);
  const std::vector<std::string> lines = split(one, '\n');
  ASSERT_EQ(lines.size(), 6561u + 2u);  // header, rows, the empty piece after the last newline
  for (const std::size_t row : {std::size_t{4095}, std::size_t{4096}, std::size_t{4097}}) {
    const std::vector<std::string> f = split(lines[row + 1], ',');
    int code = 0;
    const std::string alone =
        run_map(k4Link + " --box " + f[0] + ":" + f[0] + ":1," + f[1] + ":" + f[1] + ":1", "alone.csv", code);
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

std::string stopped_run(const std::string& args, const char* after, int& code, std::string& err) {
  ::setenv("STIFFRT_MAP_TEST_STOP_AFTER", after, 1);
  const std::string text = run_map(args, "stop.csv", code, &err);
  ::unsetenv("STIFFRT_MAP_TEST_STOP_AFTER");
  return text;
}

// The run stops at the next point after SIGINT (raised by the test hook when
// 17 points are done, through the real handler): exit 130, one line saying
// how many, and the file holds exactly the first k rows of the full run.
TEST(AnalyzeMap, StopWritesTheFinishedRowsAndExits130) {
  int code = 0;
  const std::string full = run_map(k4Link + kBox99, "full.csv", code);
  ASSERT_EQ(code, 0);
  const std::vector<std::string> lines = split(full, '\n');
  std::string err;
  const std::string part = stopped_run(k4Link + kBox99 + " --threads 1", "17", code, err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("stopped after 17 of 99 points; "), std::string::npos) << err;
  EXPECT_NE(err.find("holds the first 17"), std::string::npos) << err;
  std::string prefix;
  for (int i = 0; i <= 17; ++i) prefix += lines[static_cast<std::size_t>(i)] + "\n";
  EXPECT_TRUE(part == prefix) << part;
  // Two threads: the other worker finishes its point, so k >= 17; still a prefix.
  const std::string part2 = stopped_run(k4Link + kBox99 + " --threads 2", "17", code, err);
  EXPECT_EQ(code, 130) << err;
  const std::size_t at = err.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << err;
  const int k = std::stoi(err.substr(at + 14));
  EXPECT_GE(k, 17);
  EXPECT_LT(k, 99);
  EXPECT_EQ(full.compare(0, part2.size(), part2), 0);
  EXPECT_EQ(static_cast<int>(split(part2, '\n').size()) - 2, k);  // header + k rows + trailing ""
  // SIGTERM stops the same way.
  const std::string part3 = stopped_run(k4Link + kBox99 + " --threads 1", "17,TERM", code, err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_TRUE(part3 == prefix);
}

// Progress goes to stderr only when asked (--progress) or on a terminal
// (here stderr is a file: nothing); with --progress the last line says all
// points are done, with the rate and the time left.
TEST(AnalyzeMap, ProgressOnlyWhenAskedOrOnATerminal) {
  int code = 0;
  std::string err;
  run_map(k4Link + kBox99, "quiet.csv", code, &err);
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(err.empty()) << err;
  run_map(k4Link + kBox99 + " --progress", "loud.csv", code, &err);
  ASSERT_EQ(code, 0);
  EXPECT_NE(err.find("map: 99/99 points (100.0 %), "), std::string::npos) << err;
  EXPECT_NE(err.find(" points/s, 0:00 left\n"), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos);  // lines, not a redrawn terminal line
}

// Ctrl-C from outside: the map runs with --progress into a pipe; once its
// first progress line arrives (the run is under way: no sleeping, no
// timing) the test sends SIGINT. Exit 130, and the file is byte for byte the
// run stopped by the hook after the same k points on one thread.
TEST(AnalyzeMap, SigintFromAnotherProcessKeepsTheFinishedRows) {
  const std::string out = temp_path("sigint.csv");
  const std::string args = k4Link + " --box 0:0.8:0.004,-0.4:0.4:0.004 --threads 2 --progress --out '" + out + "'";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execl("/bin/sh", "sh", "-c", ("exec '" + kExe + "' " + args + " >/dev/null").c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string err;
  bool signalled = false;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) {
    err.append(buf, static_cast<std::size_t>(n));
    if (!signalled && err.find("points/s") != std::string::npos) {
      ASSERT_EQ(err.find("40401/40401"), std::string::npos) << "the map ended before its first progress line";
      ::kill(pid, SIGINT);
      signalled = true;
    }
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(signalled) << err;
  ASSERT_TRUE(WIFEXITED(status)) << err;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err;
  const std::size_t at = err.find("stopped after ");
  ASSERT_NE(at, std::string::npos) << err;
  const std::string k = std::to_string(std::stoul(err.substr(at + 14)));
  EXPECT_NE(err.find("stopped after " + k + " of 40401 points; " + out + " holds the first " + k), std::string::npos)
      << err;
  const std::string part = read_text(out);
  std::filesystem::remove(out);
  int code = 0;
  std::string err2;
  const std::string reference =
      stopped_run(k4Link + " --box 0:0.8:0.004,-0.4:0.4:0.004 --threads 1", k.c_str(), code, err2);
  EXPECT_EQ(code, 130) << err2;
  EXPECT_TRUE(part == reference) << "k = " << k;
}

// On a terminal (a pseudo-terminal from script(1), bsdutils) the progress
// line is drawn without asking, redrawn in place with a carriage return.
TEST(AnalyzeMap, ProgressLineOnATerminal) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not installed";
  const std::string out = temp_path("tty.csv");
  const std::string inner = "'" + kExe + "' " + k4Link + kBox99 + " --out '" + out + "'";
  std::string quoted;  // the command for script -c, inside double quotes
  for (char ch : inner) {
    if (ch == '"' || ch == '\\' || ch == '$' || ch == '`') quoted += '\\';
    quoted += ch;
  }
  FILE* pipe = ::popen(("script -qec \"" + quoted + "\" /dev/null </dev/null").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buf[512];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
  const int status = ::pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  EXPECT_NE(text.find("\rmap: 99/99 points (100.0 %), "), std::string::npos) << text;
  std::filesystem::remove(out);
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

TEST(AnalyzeMap, BadInputsAreOneLineErrors) {
  const std::string out = " --out '" + temp_path("bad.csv") + "'";
  expect_bad_inputs(k4Link + out, {
      {"--box ''", "--box: empty"},
      {"--box 0:1:0.1", "1 ranges in '0:1:0.1'; the planar_xy task needs 2"},
      {"--box 0:1:0.1,0:1:0.1,0:1:0.1", "3 ranges"},
      {"--box 1:0:0.1,0:1:0.1", "x range '1:0:0.1': the end 0 is below the start 1"},
      {"--box 0:1:0,0:1:0.1", "the step must be > 0, got 0"},
      {"--box 0:1:0.1,0:1:-0.1", "y range '0:1:-0.1': the step must be > 0"},
      {"--box 0:1:nan,0:1:0.1", "'nan' is not a finite decimal number"},
      {"--box 0:1,0:1:0.1", "expected start:end:step"},
      {"--box 0:1:1e-12,0:1:1e-12", "positions, more than --max-points 1e+06"},
      {"--box 0:1:1e-6,0:1:1e-6", "positions, more than --max-points"},
      {"--box 0:1:1e-3,0:1:1e-3", "holds more than 1e+06 points (--max-points)"},
      {"--box 0:1:0.1,0:1:0.1 --max-points 100", "holds more than 100 points"},
      {"--box 0:1:0.1,0:1:0.1 --max-points 0", "--max-points: expected a whole number"},
      {"--box 0:1:0.1,0:1:0.1 --max-points 1e12", "--max-points: expected a whole number from 1 to 1e+08"},
      {"--box 0:1:0.1,0:1:0.1 --kc 1000,200,200,-2000", "symmetric positive definite"},
      {"--box 0:1:0.1,0:1:0.1 --direction 0,0", "zero length"},
      {"--box 0:1:0.1,0:1:0.1 --direction 1,0,0", "got 3 components"},
      {"--box 0:1:0.1,0:1:0.1 --threads 0", "--threads: expected one whole number from 1 to 256"},
      {"--box 0:1:0.1,0:1:0.1 --seeds 1.5", "--seeds: expected one whole number"},
      {"--box 0:1:0.1,0:1:0.1 --pose Z", "--pose: no configuration 'Z'"},
      {"--box 0:1:0.1,0:1:0.1 --orientations /dev/null", "--orientations: only for a 6-D task"},
  });
  // No direction anywhere: a bare model.
  expect_bad_input("map --config '" + kConfigDir + "robots/paper_4link.yaml' --kc 1000,1000 --box 0:1:0.1,0:1:0.1" + out,
                   "--direction: required");
}

TEST(AnalyzeMap, BadOrientationsFilesAreOneLineErrors) {
  const std::string lwr = "map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --box 0.4:0.4:1,0:0:1,0.5:0.5:1 --out '" +
                          temp_path("bad6.csv") + "' --orientations ";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"1 0 0 0\n0.5 0.5\n", ":2: 2 numbers; expected 4 (quaternion qw qx qy qz) or 3 (roll pitch yaw in degrees)"},
      {"0 0 0 0\n", ":1: the quaternion has zero length"},
      {"# only a comment\n\n", "no orientation"},
      {"1 0 0 x\n", ":1: 'x' is not a finite decimal number"},
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string path = scratch_file("orient" + std::to_string(i) + ".txt", files[i].first);
    expect_bad_input(lwr + "'" + path + "'", files[i].second);
    std::filesystem::remove(path);
  }
  expect_bad_input(lwr + "'" + temp_path("missing.txt") + "'", "--orientations: ");
  expect_bad_input("map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --box 0:1:0.1,0:1:0.1 --out x.csv",
                   "2 ranges in '0:1:0.1,0:1:0.1'; the pose_6d task needs 3");
}

// Orientations from a file: quaternion and roll-pitch-yaw lines give the
// same rotation; the orientation is the slowest index of the rows.
TEST(AnalyzeMap, OrientationsFileGivesOneBlockOfRowsEach) {
  const std::string path = scratch_file("orient.txt", "# qw qx qy qz, or roll pitch yaw (deg)\n0 1 0 0\n180, 0, 0\n");
  int code = 0;
  const Csv c = parse_csv(run_map("map --config '" + kConfigDir + "demo_lwr4_sim.yaml' --no-optimize --orientations '" +
                                      path + "' --box 0.4:0.5:0.1,0:0:1,0.4:0.4:1",
                                  "orient.csv", code));
  ASSERT_EQ(code, 0);
  ASSERT_EQ(c.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(c.num(i, "orientation"), static_cast<double>(i / 2));
    EXPECT_NEAR(std::abs(c.num(i, "qx")), 1.0, 1e-12);  // 180° about x, either way
  }
  EXPECT_EQ(c.num(1, "x_m"), 0.5);
  std::filesystem::remove(path);
}

// Output that cannot be written is exit 3 naming the file (no rows claimed).
TEST(AnalyzeMap, LostOutputIsExit3) {
  for (const std::string& args : {std::string(" --out /dev/full"),
                                  " --out '" + temp_path("ok.csv") + "' --figure /dev/full"}) {
    const RunResult r = run_cli(k4Link + " --box 0.3:0.4:0.1,0.1:0.1:1" + args);
    EXPECT_EQ(r.exit_code, 3) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  }
  std::filesystem::remove(temp_path("ok.csv"));
}

}  // namespace
}  // namespace stiffrt::test_cli
