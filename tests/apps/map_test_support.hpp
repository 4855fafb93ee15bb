#pragma once
// Shared by the `stiffrt-analyze map` tests: the paper's 4-link config and a
// 99-point box, running a map into a scratch CSV, reading the CSV back, the
// run stopped by the test hook (STIFFRT_MAP_TEST_STOP_AFTER).
#include <cstdlib>
#include <iomanip>
#include <map>
#include <sstream>

#include "cli_test_support.hpp"

namespace stiffrt::test_cli {

inline const std::vector<double> kL = {0.2, 0.2, 0.2, 0.2};  // Sec. V-A
inline const std::string k4Link = "map --config '" + kConfigDir + "paper_4link.yaml'";
inline const std::string kBox99 = " --box 0.08:0.72:0.08,-0.4:0.4:0.08";  // 9 x 11 = 99 points

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, std::size_t> at;
  double num(std::size_t row, const std::string& col) const { return std::stod(rows[row][at.at(col)]); }
  const std::string& text(std::size_t row, const std::string& col) const { return rows[row][at.at(col)]; }
};

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline Csv parse_csv(const std::string& text) {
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
inline std::string run_map(const std::string& args, const std::string& name, int& code, std::string* err = nullptr) {
  const std::string out = temp_path(name);
  const RunResult r = run_cli(args + " --out '" + out + "'");
  code = r.exit_code;
  if (err) *err = r.err;
  std::string text = read_text(out);
  std::filesystem::remove(out);
  return text;
}

inline std::string deg_list(const Eigen::VectorXd& q) {
  std::ostringstream os;
  os << std::setprecision(17);
  for (int i = 0; i < q.size(); ++i) os << (i ? "," : "") << q[i] * 180.0 / M_PI;
  return os.str();
}

inline Eigen::VectorXd joints(const Csv& c, std::size_t row, const std::string& prefix, int n) {
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = c.num(row, prefix + std::to_string(j + 1));
  return q;
}
inline std::string stopped_run(const std::string& args, const char* after, int& code, std::string& err) {
  ::setenv("STIFFRT_MAP_TEST_STOP_AFTER", after, 1);
  const std::string text = run_map(args, "stop.csv", code, &err);
  ::unsetenv("STIFFRT_MAP_TEST_STOP_AFTER");
  return text;
}

}  // namespace stiffrt::test_cli
