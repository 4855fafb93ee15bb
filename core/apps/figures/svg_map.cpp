// Heat maps of a capability map (svg_map.hpp).
#include "figures/svg_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "figures/svg_plots.hpp"
#include "figures/svg_writer.hpp"

namespace stiffrt::core::cli {
namespace {

constexpr double kPanelW = 300, kPanelH = 260, kBarW = 14, kColW = 420, kRowH = 340, kTop = 70, kLeft = 70;

// Viridis at five stops, interpolated linearly (perceptually ordered, and
// readable by people with the common colour-vision deficiencies).
std::string colour(double t) {
  static const std::array<std::array<double, 3>, 5> kStops = {
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 4.0;
  const int k = std::min(3, static_cast<int>(t));
  const double f = t - k;
  char buf[8];
  int c[3];
  for (int i = 0; i < 3; ++i) c[i] = static_cast<int>(std::lround(kStops[k][i] + f * (kStops[k + 1][i] - kStops[k][i])));
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

struct Scale {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double at(double v) const { return hi > lo ? (v - lo) / (hi - lo) : 0.5; }
};

enum class Quantity { kInitial, kFinal, kRatio };
const char* kQuantityId[] = {"initial", "final", "ratio"};
const char* kQuantityTitle[] = {"force_max before the optimisation", "force_max after the optimisation",
                                "ratio after / before"};

double value_of(const MapCell& r, Quantity q) {
  if (r.status != CapabilityStatus::kOk) return std::numeric_limits<double>::quiet_NaN();
  switch (q) {
    case Quantity::kInitial:
      return r.force_max_initial_N;
    case Quantity::kFinal:
      return r.force_max_final_N;
    case Quantity::kRatio:
      return r.force_max_initial_N > 0 ? r.force_max_final_N / r.force_max_initial_N
                                       : std::numeric_limits<double>::quiet_NaN();
  }
  return 0.0;
}

void colour_bar(SvgWriter& w, const SvgRect& panel, const Scale& s, const std::string& unit) {
  w.open_group("colour-bar", "colour-bar");
  const int steps = 40;
  const double x = panel.x + panel.w + 12, h = panel.h / steps;
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 0.5) / steps;
    w.rect({x, panel.y + panel.h - (k + 1) * h, kBarW, h + 0.3}, SvgStyle{"none", 0, colour(t), "", 1});
  }
  w.polyline({{x, panel.y}, {x + kBarW, panel.y}, {x + kBarW, panel.y + panel.h}, {x, panel.y + panel.h}},
             SvgStyle{"#444", 0.8, "none", "", 1}, true);
  const bool any = s.hi >= s.lo;
  for (const double t : {0.0, 0.5, 1.0}) {
    const std::string label = any ? fmt(s.lo + t * (s.hi - s.lo)) : "-";
    w.text({x + kBarW + 4, panel.y + panel.h - t * panel.h + 4}, label, 10);
  }
  w.text({x + kBarW / 2, panel.y - 6}, unit, 11, "middle");
  w.close_group();
}

struct Geometry {
  Eigen::Vector2d lo, hi;  // data bounds of every panel
};

Geometry panel_bounds(const MapBox& box, const RobotModel& model, const std::vector<Eigen::Vector2d>& arm) {
  std::vector<std::vector<Eigen::Vector2d>> sets(1);
  const MapRange& rx = box.ranges[0];
  const MapRange& ry = box.ranges[1];
  sets[0].push_back({rx.start - rx.step / 2, ry.start - ry.step / 2});
  sets[0].push_back({rx.at(rx.count - 1) + rx.step / 2, ry.at(ry.count - 1) + ry.step / 2});
  const Eigen::Vector3d base = model.X_W_base.translation();
  sets[0].push_back({base.x(), base.y()});
  sets.push_back(arm);
  Geometry g;
  bounds_of(sets, 0.06, g.lo, g.hi);
  return g;
}

void draw_arm_and_base(SvgWriter& w, const SvgPanel& p, const RobotModel& model, const std::vector<Eigen::Vector2d>& arm) {
  w.open_group("arm", "arm");
  p.curve(w, arm, SvgStyle{"#999", 2.0, "none", "", 1}, false);
  w.close_group();
  w.open_group("base", "base");
  const Eigen::Vector3d b3 = model.X_W_base.translation();
  const Eigen::Vector2d b = p.px({b3.x(), b3.y()});
  w.polyline({b + Eigen::Vector2d(-9, 8), b + Eigen::Vector2d(9, 8), b + Eigen::Vector2d(0, -6)},
             SvgStyle{"black", 1.2, "#bbb", "", 1}, true);
  w.close_group();
}

struct PanelJob {
  Quantity quantity;
  std::size_t slice_index, z_index;
  SvgRect box;
};

void draw_panel(SvgWriter& w, const PanelJob& job, const MapBox& box, const std::vector<MapCell>& results,
                std::size_t done, const Geometry& g, const Scale& scale, const RobotModel& model,
                const std::vector<Eigen::Vector2d>& arm, const std::string& slice_name) {
  w.open_group(std::string("panel-") + kQuantityId[static_cast<int>(job.quantity)] + "-" +
                   std::to_string(job.slice_index),
               "panel");
  const SvgPanel p(job.box, g.lo, g.hi, true);
  p.axes(w, std::string(kQuantityTitle[static_cast<int>(job.quantity)]) + slice_name, "x [m]", "y [m]");
  const MapRange& rx = box.ranges[0];
  const MapRange& ry = box.ranges[1];
  w.open_group("cells", "cells");
  for (std::size_t j = 0; j < ry.count; ++j) {
    for (std::size_t i = 0; i < rx.count; ++i) {
      const std::size_t index = (job.z_index * ry.count + j) * rx.count + i;
      const double v = index < done ? value_of(results[index], job.quantity) : std::nan("");
      const Eigen::Vector2d a = p.px({rx.at(i) - rx.step / 2, ry.at(j) + ry.step / 2});
      const Eigen::Vector2d b = p.px({rx.at(i) + rx.step / 2, ry.at(j) - ry.step / 2});
      const SvgRect cell{a.x(), a.y(), b.x() - a.x(), b.y() - a.y()};
      if (std::isfinite(v)) {
        w.rect(cell, SvgStyle{"none", 0, colour(scale.at(v)), "", 1}, "cell");
      } else {
        w.rect(cell, SvgStyle{"#ddd", 0.3, "none", "", 1}, "cell blank");
      }
    }
  }
  w.close_group();
  draw_arm_and_base(w, p, model, arm);
  colour_bar(w, job.box, scale, job.quantity == Quantity::kRatio ? "after/before" : "N");
  w.close_group();
}

}  // namespace

MapCell map_cell(const CapabilityResult& r) { return {r.status, r.force_max_initial_N, r.force_max_final_N}; }

std::vector<std::size_t> map_figure_slices(const MapBox& box) {
  const std::size_t nz = box.ranges.size() > 2 ? box.ranges[2].count : 1;
  std::vector<std::size_t> out;
  for (const std::size_t k : {std::size_t{0}, nz / 2, nz - 1}) {
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  }
  return out;
}

std::string map_svg(const std::string& title, const RobotModel& model, const MapBox& box,
                    const std::vector<MapCell>& results, std::size_t done, const JointVector& q_start) {
  const std::vector<std::size_t> slices = map_figure_slices(box);
  const std::vector<Eigen::Vector2d> arm = planar_arm_points(model, q_start);
  const Geometry g = panel_bounds(box, model, arm);
  Scale force, ratio;
  const std::size_t per_orientation = box.points() / std::max<std::size_t>(box.orientations.size(), 1);
  for (std::size_t i = 0; i < std::min(done, per_orientation); ++i) {
    force.add(value_of(results[i], Quantity::kInitial));
    force.add(value_of(results[i], Quantity::kFinal));
    ratio.add(value_of(results[i], Quantity::kRatio));
  }
  SvgWriter w(kLeft + 3 * kColW, kTop + kRowH * static_cast<double>(slices.size()) + 10);
  w.text({20, 24}, title, 14);
  std::string legend = "blank: unreachable or singular; triangle: the arm's base; grey: the arm at its start pose";
  if (box.orientations.size() > 1) {
    legend += "; orientation 1 of " + std::to_string(box.orientations.size()) + " (the first line of --orientations)";
  }
  w.text({20, 44}, legend, 11);
  for (std::size_t s = 0; s < slices.size(); ++s) {
    std::string slice_name;
    if (box.ranges.size() > 2) slice_name = ", z = " + fmt(box.ranges[2].at(slices[s])) + " m";
    for (int q = 0; q < 3; ++q) {
      const PanelJob job{static_cast<Quantity>(q), s, slices[s],
                         SvgRect{kLeft + q * kColW, kTop + static_cast<double>(s) * kRowH, kPanelW, kPanelH}};
      draw_panel(w, job, box, results, done, g, q == 2 ? ratio : force, model, arm, slice_name);
    }
  }
  return w.str();
}

}  // namespace stiffrt::core::cli
