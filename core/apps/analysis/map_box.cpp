// The box and orientations of `stiffrt-analyze map` (map_box.hpp).
#include "analysis/map_box.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "cli.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/printable.hpp"
#include "stiffrt/common/strict_number.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/model/workspace.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(sep, start);
    out.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

std::string shown(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// One "a:b:d"; `which` names it in messages ("x range 'a:b:d'").
MapRange parse_range(const std::string& text, const std::string& which, double max_points) {
  const std::string where = "--box: " + which + " '" + common::printable(text, 80) + "'";
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 3) throw UsageError(where + ": expected start:end:step (three numbers)");
  double v[3];
  for (int k = 0; k < 3; ++k) {
    const std::optional<double> x = common::parse_decimal(parts[static_cast<std::size_t>(k)]);
    if (!x) {
      throw UsageError(where + ": '" + common::printable(parts[static_cast<std::size_t>(k)], 40) +
                       "' is not a finite decimal number");
    }
    v[k] = *x;
  }
  MapRange r{v[0], v[1], v[2], 1};
  if (!(r.step > 0.0)) throw UsageError(where + ": the step must be > 0, got " + shown(r.step));
  if (r.end < r.start) throw UsageError(where + ": the end " + shown(r.end) + " is below the start " + shown(r.start));
  // Positions start + i*step with i*step < span + step/2 (map_box.hpp); the
  // count as a double first, so that a huge one is refused, not converted.
  const double count = std::ceil((r.end - r.start) / r.step + 0.5);
  if (!(count <= max_points)) {
    throw UsageError(where + ": " + shown(count) + " positions, more than --max-points " + shown(max_points));
  }
  r.count = static_cast<std::size_t>(count);
  return r;
}

Eigen::Matrix3d orientation_from(const std::vector<double>& v, const std::string& where) {
  if (v.size() == 4) return rotation_from_wxyz(Eigen::Vector4d(v[0], v[1], v[2], v[3]), where);
  if (v.size() == 3) {
    const double k = M_PI / 180.0;
    return (Eigen::AngleAxisd(v[2] * k, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[1] * k, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(v[0] * k, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  throw UsageError(where + ": " + std::to_string(v.size()) +
                   " numbers; expected 4 (quaternion qw qx qy qz) or 3 (roll pitch yaw in degrees)");
}

}  // namespace

std::size_t MapBox::points() const {
  std::size_t n = orientations.empty() ? 1 : orientations.size();
  for (const MapRange& r : ranges) n *= r.count;
  return n;
}

double parse_max_points(const std::string& text) {
  const std::optional<double> v = common::parse_decimal(text);
  if (!v || *v != std::floor(*v) || *v < 1 || *v > kLargestMaxPoints) {
    throw UsageError("--max-points: expected a whole number from 1 to " + shown(kLargestMaxPoints) + ", got '" +
                     common::printable(text, 40) + "'");
  }
  return *v;
}

std::vector<MapRange> parse_map_box(const std::string& text, const RobotModel& model, double max_points) {
  const bool planar = model.task == TaskSpace::kPlanarXY;
  const std::size_t want = planar ? 2 : 3;
  if (text.empty()) throw UsageError("--box: empty; expected x0:x1:dx,y0:y1:dy" + std::string(planar ? "" : ",z0:z1:dz"));
  const std::vector<std::string> items = split(text, ',');
  if (items.size() != want) {
    throw UsageError("--box: " + std::to_string(items.size()) + " ranges in '" + common::printable(text, 80) + "'; the " +
                     task_name(model.task) + " task needs " + std::to_string(want) +
                     (planar ? " (x0:x1:dx,y0:y1:dy)" : " (x0:x1:dx,y0:y1:dy,z0:z1:dz)"));
  }
  std::vector<MapRange> ranges;
  double total = 1.0;
  for (std::size_t k = 0; k < want; ++k) {
    ranges.push_back(parse_range(items[k], std::string(1, "xyz"[k]) + " range", max_points));
    total *= static_cast<double>(ranges.back().count);
    if (total > max_points) {
      throw UsageError("--box: '" + common::printable(text, 80) + "' holds more than " + shown(max_points) +
                       " points (--max-points); use larger steps or raise --max-points");
    }
  }
  return ranges;
}

std::vector<Eigen::Matrix3d> read_orientations(const std::string& path) {
  std::string text;
  try {
    text = common::read_bounded_file(path, common::kMaxConfigBytes, "orientations file");
  } catch (const std::exception& e) {
    throw UsageError(std::string("--orientations: ") + e.what());
  }
  std::vector<Eigen::Matrix3d> out;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    line = line.substr(0, line.find('#'));
    for (char& c : line) c = (c == ',' || c == '\t' || c == '\r') ? ' ' : c;
    std::istringstream words(line);
    std::vector<double> v;
    const std::string where = "--orientations: " + path + ":" + std::to_string(number);
    for (std::string w; words >> w;) {
      const std::optional<double> x = common::parse_decimal(w);
      if (!x) throw UsageError(where + ": '" + common::printable(w, 40) + "' is not a finite decimal number");
      v.push_back(*x);
    }
    if (v.empty()) continue;
    if (out.size() >= kMaxOrientations) {
      throw UsageError(where + ": more than " + std::to_string(kMaxOrientations) + " orientations");
    }
    out.push_back(orientation_from(v, where));
  }
  if (out.empty()) throw UsageError("--orientations: " + path + ": no orientation (expected one a line)");
  return out;
}

void check_map_size(const MapBox& box, double max_points) {
  double total = static_cast<double>(box.orientations.empty() ? 1 : box.orientations.size());
  for (const MapRange& r : box.ranges) total *= static_cast<double>(r.count);
  if (total > max_points) {
    throw UsageError("--box times --orientations: " + shown(total) + " points, more than --max-points " +
                     shown(max_points));
  }
}

std::size_t map_points_per_orientation(const MapBox& box) {
  std::size_t per = 1;
  for (const MapRange& r : box.ranges) per *= r.count;
  return per;
}

TaskTarget map_point(const MapBox& box, std::size_t index) {
  const std::size_t nx = box.ranges[0].count, ny = box.ranges[1].count;
  const std::size_t per = map_points_per_orientation(box);
  const std::size_t in_box = index % per;
  TaskTarget t;
  t.position_m = {box.ranges[0].at(in_box % nx), box.ranges[1].at((in_box / nx) % ny),
                  box.ranges.size() > 2 ? box.ranges[2].at(in_box / (nx * ny)) : 0.0};
  if (!box.orientations.empty()) t.rotation = box.orientations[index / per];
  return t;
}

std::vector<TaskTarget> map_points(const MapBox& box, std::size_t first, std::size_t count) {
  std::vector<TaskTarget> points;
  points.reserve(count);
  for (std::size_t i = first; i < first + count; ++i) points.push_back(map_point(box, i));
  return points;
}

Eigen::Matrix3d rotation_from_wxyz(const Eigen::Vector4d& q, const std::string& where) {
  const double norm = q.norm();
  if (!(norm > 1e-9) || !std::isfinite(norm)) throw UsageError(where + ": the quaternion has zero length");
  return Eigen::Quaterniond(q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm).toRotationMatrix();
}

std::optional<JointVector> map_start_pose(const AnalysisConfig& config, const std::optional<std::string>& name) {
  const auto& poses = config.configurations_deg;
  auto it = poses.end();
  if (name) {
    it = poses.find(*name);
    if (it == poses.end()) {
      std::string known;
      for (const auto& kv : poses) known += (known.empty() ? "" : ", ") + kv.first;
      throw UsageError("--pose: no configuration '" + *name + "' in " + config.source +
                       " (known: " + (known.empty() ? "none" : known) + ")");
    }
  } else {
    it = poses.count("initial") ? poses.find("initial") : poses.begin();
  }
  if (it == poses.end() || it->second.size() != static_cast<std::size_t>(config.model.dof())) return std::nullopt;
  JointVector q(config.model.dof());
  for (int i = 0; i < q.size(); ++i) {
    const double v = it->second[static_cast<std::size_t>(i)];
    q[i] = config.model.joints[static_cast<std::size_t>(i)].type == JointType::kPrismatic ? v : v * M_PI / 180.0;
  }
  return q;
}

std::vector<JointVector> map_seeds(const RobotModel& model, const std::optional<JointVector>& start, int spread) {
  std::vector<JointVector> seeds;
  if (start) seeds.push_back(*start);
  for (const JointVector& q : spread_seeds(model, spread)) seeds.push_back(q);
  return seeds;
}

JointVector map_reference_posture(const RobotModel& model, const std::optional<JointVector>& start) {
  return start ? *start : spread_seeds(model, 0).front();
}

Eigen::Matrix3d map_default_orientation(const RobotModel& model, const std::optional<JointVector>& start) {
  Workspace ws(model);
  forward_kinematics(model, map_reference_posture(model, start), ws);
  return ws.X_W_tool.linear();
}

}  // namespace stiffrt::core::cli
