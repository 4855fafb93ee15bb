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

// The header line.
std::string capability_csv_header(const RobotModel& model);

// Appends the rows of points[i] with results[i], i < count. `first` is the
// index of points[0] in the whole map: point first + i has the orientation
// (first + i) / points_per_orientation (the orientation is the slowest
// index of a map's points).
void append_capability_rows(std::string& out, const RobotModel& model, const std::vector<TaskTarget>& points,
                            std::size_t first, std::size_t points_per_orientation,
                            const std::vector<CapabilityResult>& results, std::size_t count);

// One number as the CSV prints it.
void append_csv_number(std::string& out, double v);

}  // namespace stiffrt::core::cli
