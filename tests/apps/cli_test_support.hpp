#pragma once
// Shared by the CLI tests: run the built stiffrt-analyze, capture stdout,
// stderr and the exit code (its JSON parsed, or a table of bad inputs each
// checked for exit 2 and one line); closed-form kinematics of the paper's
// planar arms.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <tinyxml2.h>

namespace stiffrt::test_cli {

inline const std::string kExe = STIFFRT_ANALYZE_EXE;
inline const std::string kConfigDir = STIFFRT_CONFIG_DIR "/";

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("stiffrt_cli_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// Runs stiffrt-analyze with `args` (already shell-quoted where needed).
inline RunResult run_cli(const std::string& args) {
  const std::string err_path = temp_path("stderr.txt");
  const std::string cmd = "'" + kExe + "' " + args + " 2>'" + err_path + "'";
  RunResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::filesystem::remove(err_path);
  return r;
}

// Bad input: exit 2, exactly one line on stderr containing `expected`, nothing on stdout.
inline void expect_bad_input(const std::string& args, const std::string& expected) {
  const RunResult r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\nstderr: " << r.err;
  int lines = 0;
  for (char c : r.err) lines += c == '\n';
  EXPECT_EQ(lines, 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "want '" << expected << "' in: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// One bad input of a table: the arguments after the table's prefix and the
// text its one-line error must contain.
struct BadInput {
  std::string args;
  std::string expected;
};

// expect_bad_input(prefix + " " + row.args, row.expected) for every row.
inline void expect_bad_inputs(const std::string& prefix, const std::vector<BadInput>& rows) {
  for (const BadInput& row : rows) expect_bad_input(prefix + " " + row.args, row.expected);
}

// Runs stiffrt-analyze `args` (with --json): success and its parsed output
// when it exits 0, else a failure naming the arguments and stderr.
inline ::testing::AssertionResult run_json(const std::string& args, nlohmann::json& out) {
  const RunResult r = run_cli(args);
  if (r.exit_code != 0) {
    return ::testing::AssertionFailure() << args << ": exit " << r.exit_code << "\nstderr: " << r.err;
  }
  out = nlohmann::json::parse(r.out);
  return ::testing::AssertionSuccess();
}

inline void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A scratch file (temp_path(name)) holding text; its path.
inline std::string scratch_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  write_file(path, text);
  return path;
}

// Planar serial arm with link lengths L (all joints about z, base at origin):
// closed-form tool position and 2 x n Jacobian.
inline Eigen::Vector2d planar_fk(const std::vector<double>& L, const Eigen::VectorXd& q) {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double a = 0;
  for (std::size_t i = 0; i < L.size(); ++i) {
    a += q[i];
    p += L[i] * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return p;
}

inline Eigen::MatrixXd planar_jacobian(const std::vector<double>& L, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(L.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n);
  for (int k = 0; k < n; ++k) {
    double a = 0;
    for (int i = 0; i < n; ++i) {
      a += q[i];
      if (i >= k) {
        J(0, k) -= L[i] * std::sin(a);
        J(1, k) += L[i] * std::cos(a);
      }
    }
  }
  return J;
}

// The paper's Kc of its 2- and 4-link examples: [[1, 0.2], [0.2, 2]] kN/m.
inline Eigen::Matrix2d paper_kc() {
  Eigen::Matrix2d K;
  K << 1000, 200, 200, 2000;
  return K;
}

// σ of eq. (8) along d (made unit) for a planar task: 1 / sqrt(uᵀ A u) with
// A = Kc J Wτ² Jᵀ Kc (eq. 5), Wτ = diag(1 / tau_limit).
inline double planar_sigma_eq8(const Eigen::MatrixXd& J, const Eigen::Matrix2d& K, const Eigen::VectorXd& tau_limit,
                               const Eigen::Vector2d& d) {
  const Eigen::MatrixXd W = tau_limit.cwiseInverse().asDiagonal();
  const Eigen::Matrix2d A = K * J * W * W * J.transpose() * K;
  const Eigen::Vector2d u = d.normalized();
  return 1.0 / std::sqrt(u.dot(A * u));
}

// Well-formed XML whose root is <svg>; the ids of every <g>.
inline std::vector<std::string> svg_group_ids(const std::string& path, bool& well_formed) {
  tinyxml2::XMLDocument doc;
  well_formed = doc.LoadFile(path.c_str()) == tinyxml2::XML_SUCCESS && doc.RootElement() != nullptr &&
                std::string(doc.RootElement()->Name()) == "svg";
  std::vector<std::string> ids;
  if (!well_formed) return ids;
  std::vector<const tinyxml2::XMLElement*> stack = {doc.RootElement()};
  while (!stack.empty()) {
    const auto* e = stack.back();
    stack.pop_back();
    if (std::string(e->Name()) == "g" && e->Attribute("id")) ids.emplace_back(e->Attribute("id"));
    for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
  }
  return ids;
}

inline bool contains(const std::vector<std::string>& v, const std::string& s) {
  for (const auto& x : v)
    if (x == s) return true;
  return false;
}

// Runs stiffrt-analyze `args` --svg <temp file>: exit 0, well-formed SVG,
// a <g> with each of the ids in `groups` and none with an id in `absent`.
inline void expect_svg_groups(const std::string& args, const std::vector<std::string>& groups,
                              const std::vector<std::string>& absent = {}) {
  const std::string svg = temp_path("figure.svg");
  const RunResult r = run_cli(args + " --svg '" + svg + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  bool ok = false;
  const auto ids = svg_group_ids(svg, ok);
  EXPECT_TRUE(ok) << svg << " is not well-formed SVG";
  for (const auto& id : groups) EXPECT_TRUE(contains(ids, id)) << id;
  for (const auto& id : absent) EXPECT_FALSE(contains(ids, id)) << id;
  std::filesystem::remove(svg);
}

}  // namespace stiffrt::test_cli
