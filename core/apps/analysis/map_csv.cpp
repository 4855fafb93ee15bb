// The capability map as CSV (map_csv.hpp).
#include "analysis/map_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "stiffrt/core/maps/capability_table.hpp"

namespace stiffrt::core::cli {

void append_csv_number(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, res.ptr);
}

std::string capability_csv_header(const RobotModel& model) {
  std::string out;
  const std::vector<std::string> columns = capability_columns(model);
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c];
  return out + "\n";
}

void append_capability_rows(std::string& out, const RobotModel& model, const std::vector<TaskTarget>& points,
                            std::size_t first, std::size_t points_per_orientation,
                            const std::vector<CapabilityResult>& results, std::size_t count) {
  const std::size_t status_column = static_cast<std::size_t>(capability_status_column(model));
  std::vector<double> row;
  for (std::size_t i = 0; i < count; ++i) {
    const int orientation = static_cast<int>((first + i) / std::max<std::size_t>(points_per_orientation, 1));
    capability_row(model, points[i], orientation, results[i], row);
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out += ',';
      if (c == status_column) {
        out += to_string(results[i].status);
      } else {
        append_csv_number(out, row[c]);
      }
    }
    out += '\n';
  }
}

}  // namespace stiffrt::core::cli
