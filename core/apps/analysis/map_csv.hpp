#pragma once
// The CSV of `stiffrt-analyze map`: the header is capability_columns (the
// column contract shared with the Python DataFrame), then one row per point
// in the order of the points. Numbers are printed shortest round-trip exact
// (std::to_chars: reading a field back gives the same double, bit for bit);
// the status column as text (ok, unreachable, singular); a quantity that
// does not exist at a point as `nan` (pandas.read_csv and numpy read it as
// NaN). Lines end in "\n".
#include <cstddef>
#include <string>
#include <vector>

#include "stiffrt/core/maps/capability_map.hpp"

namespace stiffrt::core::cli {

// Writes the header and the first `rows` points; point i has the
// orientation i / points_per_orientation (6-D tasks: the orientation is the
// slowest index of the points).
std::string capability_csv(const RobotModel& model, const std::vector<TaskTarget>& points,
                           std::size_t points_per_orientation, const std::vector<CapabilityResult>& results,
                           std::size_t rows);

// One number as the CSV prints it.
void append_csv_number(std::string& out, double v);

}  // namespace stiffrt::core::cli
