#pragma once
// The figure of `stiffrt-analyze map --figure`: heat maps of the largest
// push force resisted (force_max_initial_N, force_max_final_N) and their
// ratio (final / initial: what the nullspace optimisation adds) over x-y
// slices of the box: one slice for a planar task; for a spatial box the
// lowest, middle and highest z (each once), and for a 6-D task the first
// orientation. One row of three panels per slice, each with its colour bar
// (N; ratio without unit). The two force panels share one scale. The arm
// at its start pose and its base (a triangle) are drawn for scale.
// Points that are not ok (unreachable, singular) and points not computed
// (a stopped run) are blank cells: <rect class="cell blank">; every other
// cell is <rect class="cell">. Panel groups are named
// "panel-<initial|final|ratio>-<slice>" (slice 0, 1, ... from the lowest z).
#include <string>
#include <vector>

#include "analysis/map_box.hpp"
#include "stiffrt/core/maps/capability_map.hpp"

namespace stiffrt::core::cli {

// The z indices the figure draws (lowest, middle, highest; each once).
std::vector<std::size_t> map_figure_slices(const MapBox& box);

// What the figure needs of a point (a map keeps this for every point and
// lets the rest of its result go once its CSV row is written).
struct MapCell {
  CapabilityStatus status = CapabilityStatus::kUnreachable;
  double force_max_initial_N = 0.0, force_max_final_N = 0.0;
};
MapCell map_cell(const CapabilityResult& r);

// cells[i] for the points of map_points(box); the first `done` computed.
std::string map_svg(const std::string& title, const RobotModel& model, const MapBox& box,
                    const std::vector<MapCell>& cells, std::size_t done, const JointVector& q_start);

}  // namespace stiffrt::core::cli
