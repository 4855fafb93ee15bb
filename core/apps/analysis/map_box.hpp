#pragma once
// The task points of `stiffrt-analyze map`: a box of positions given as
// ranges on the command line, times a list of orientations (6-D tasks) read
// from a file. Checked before anything is allocated, so that a box of 10^12
// points is a one-line error, not an out-of-memory kill.
//
// A range "a:b:d" is the positions a, a+d, a+2d, ... (each computed as
// a + i*d) up to the last one that lies less than half a step beyond b: the
// end b is included when the steps reach it within rounding (0:0.3:0.1 is 4
// points), and a span that is not a whole number of steps ends at the grid
// point nearest to b (0:1:0.3 ends at 0.9; 0:1:0.4 at 0.8). a = b is one
// point (a slice). Errors: b < a, d <= 0, non-finite numbers.
//
// Orientations file (6-D tasks): one orientation a line, numbers separated
// by blanks or commas; '#' starts a comment, blank lines are skipped:
//   4 numbers  qw qx qy qz       a quaternion (normalised here; not zero)
//   3 numbers  roll pitch yaw    degrees, R = Rz(yaw) Ry(pitch) Rx(roll)
// At most kMaxOrientations lines.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <optional>

#include "analysis/analysis_setup.hpp"
#include "stiffrt/core/maps/inverse_kinematics.hpp"
#include "stiffrt/core/model/robot_model.hpp"

namespace stiffrt::core::cli {

struct MapRange {
  double start = 0.0, end = 0.0, step = 0.0;
  std::size_t count = 1;                  // positions on this axis
  double at(std::size_t i) const { return start + static_cast<double>(i) * step; }
};

struct MapBox {
  std::vector<MapRange> ranges;            // 2 (planar) or 3 (x, y, z)
  std::vector<Eigen::Matrix3d> orientations;  // 6-D tasks: >= 1; else one identity
  std::size_t points() const;              // product of the counts, times the orientations
};

inline constexpr std::size_t kMaxOrientations = 100000;
inline constexpr double kDefaultMaxPoints = 1e6;
inline constexpr double kLargestMaxPoints = 1e8;

// "x0:x1:dx,y0:y1:dy[,z0:z1:dz]" for `model`'s task (2 ranges planar, 3
// otherwise). UsageError naming --box, the range and what was expected;
// refuses a box of more than max_points positions before building it.
std::vector<MapRange> parse_map_box(const std::string& text, const RobotModel& model, double max_points);

// The defaults every map writer shares (stiffrt-analyze map, Python's
// stiffrt.capability_map), so that the same points give the same rows:
//  - the start pose: configuration `name` of the config (UsageError naming
//    it and the known ones when absent), or without a name "initial", else
//    the first by name; nullopt when the config has none;
//  - the IK seeds: the start pose first, then `spread` postures (spread_seeds);
//  - the posture the defaults refer to without a start pose: the middle of
//    the joint ranges (spread_seeds' first);
//  - a 6-D task's orientation without a list: the tool's at that posture;
//  - a quaternion (w, x, y, z) normalised to a rotation, as the orientations
//    file's are (UsageError `where` for a zero or non-finite one).
std::optional<JointVector> map_start_pose(const AnalysisConfig& config, const std::optional<std::string>& name);
std::vector<JointVector> map_seeds(const RobotModel& model, const std::optional<JointVector>& start, int spread);
JointVector map_reference_posture(const RobotModel& model, const std::optional<JointVector>& start);
Eigen::Matrix3d map_default_orientation(const RobotModel& model, const std::optional<JointVector>& start);
Eigen::Matrix3d rotation_from_wxyz(const Eigen::Vector4d& q, const std::string& where);

// The orientations file; UsageError naming the file, line and what was expected.
std::vector<Eigen::Matrix3d> read_orientations(const std::string& path);

// --max-points: a whole number from 1 to kLargestMaxPoints.
double parse_max_points(const std::string& text);

// Checks the total (positions times orientations) against max_points.
void check_map_size(const MapBox& box, double max_points);

// The points in CSV order: x fastest, then y, then z, then the orientation;
// map_point(box, i) is the i-th of them, map_points(box, first, count) a run.
TaskTarget map_point(const MapBox& box, std::size_t i);
std::vector<TaskTarget> map_points(const MapBox& box, std::size_t first, std::size_t count);
// Points of one orientation (the product of the range counts).
std::size_t map_points_per_orientation(const MapBox& box);

}  // namespace stiffrt::core::cli
