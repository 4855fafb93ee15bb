#include "analysis/trajectory_csv_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "cli.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// "<path>:<line>: <what>" (an ostringstream: GCC 12 warns falsely on long
// chains of string operator+).
[[noreturn]] void fail_at(const std::string& path, int line, const std::string& what) {
  std::ostringstream os;
  os << path << ":" << line << ": " << what;
  throw UsageError(os.str());
}

double cell_number(const std::string& path, int line, const std::string& column, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  fail_at(path, line, column + ": '" + text + "' is not a finite number");
}

}  // namespace

std::vector<TrajectorySample> read_trajectory_csv(const std::string& path, int dof) {
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot open the trajectory CSV for reading");
  std::string line;
  if (!std::getline(in, line)) throw UsageError(path + ":1: empty file; expected the header t_s,mode,q1_rad,...");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::string expected = "t_s,mode";
  std::vector<std::string> column(dof);
  for (int j = 0; j < dof; ++j) {
    std::ostringstream c;
    c << "q" << j + 1 << "_rad";
    column[j] = c.str();
    expected += "," + column[j];
  }
  if (line != expected) {
    throw UsageError(path + ":1: header '" + line + "'; expected '" + expected + "' (" + std::to_string(dof) +
                     " joints, as the model)");
  }
  std::vector<TrajectorySample> out;
  int n_line = 1;
  while (std::getline(in, line)) {
    ++n_line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (static_cast<int>(cells.size()) != dof + 2) {
      std::ostringstream os;
      os << cells.size() << " columns; expected " << dof + 2;
      fail_at(path, n_line, os.str());
    }
    TrajectorySample s;
    s.t_s = cell_number(path, n_line, "t_s", cells[0]);
    if (!out.empty() && !(s.t_s > out.back().t_s)) {
      fail_at(path, n_line, "t_s " + cells[0] + " does not rise");
    }
    s.mode = cells[1];
    s.q.resize(dof);
    for (int j = 0; j < dof; ++j) s.q[j] = cell_number(path, n_line, column[j], cells[j + 2]);
    out.push_back(std::move(s));
  }
  if (out.empty()) throw UsageError(path + ": no rows after the header");
  return out;
}

}  // namespace stiffrt::core::cli
