#include "figures/svg_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "figures/svg_writer.hpp"

namespace stiffrt::core::cli {
namespace {

std::string grey(double level) {  // 0 = black .. 1 = white
  const int v = static_cast<int>(std::lround(std::clamp(level, 0.0, 1.0) * 255.0));
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", v, v, v);
  return buf;
}

}  // namespace

void write_trajectory_svg(const std::string& path, const std::string& title, const std::vector<TrajectoryPanel>& panels,
                          const TaskVector& direction, const std::vector<double>& sample_t_s) {
  const double pw = 330, ph = 330, mx = 80, top = 70;
  const double width = static_cast<double>(panels.size()) * (pw + mx) + 40;
  SvgWriter w(width, ph + top + 90);
  const std::size_t chars = title.size();
  w.text({20, 26}, title, std::clamp((width - 40.0) / (0.6 * static_cast<double>(std::max<std::size_t>(chars, 1))), 9.0, 15.0));
  const SvgStyle first{"#1f4fd1", 2.2, "none", "", 1}, last{"#d12f1f", 2.2, "none", "", 1},
      arrow{"#1a9a3a", 2.0, "none", "", 1};
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const TrajectoryPanel& p = panels[k];
    std::vector<std::vector<Eigen::Vector2d>> mm;
    for (const auto& poly : p.sfp_m) {
      std::vector<Eigen::Vector2d> v;
      for (const auto& x : poly) v.push_back(1000.0 * x);
      mm.push_back(std::move(v));
    }
    Eigen::Vector2d lo, hi;
    bounds_of(mm, 0.08, lo, hi);
    hi.y() += 0.3 * (hi.y() - lo.y());  // room for the legend above the polygons
    SvgPanel panel({mx + static_cast<double>(k) * (pw + mx), top, pw, ph}, lo, hi, true);
    w.open_group("sfp-" + p.plane, "panel");
    const std::string xa(1, p.plane[0]), ya(1, p.plane[1]);
    panel.axes(w, "SFP projected on " + p.plane, "δ" + xa + " [mm]", "δ" + ya + " [mm]");
    const std::size_t n = mm.size();
    // Intermediate poses first (underneath), then the first and the last on top.
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double level = 0.15 + 0.65 * static_cast<double>(i) / static_cast<double>(std::max<std::size_t>(n - 1, 1));
      w.open_group("sfp-" + p.plane + "-" + std::to_string(i), "sfp-intermediate");
      panel.curve(w, mm[i], SvgStyle{grey(level), 1.0, "none", "", 1}, true);
      w.close_group();
    }
    if (n > 0) {
      w.open_group("sfp-" + p.plane + "-initial", "sfp-initial");
      panel.curve(w, mm.front(), first, true);
      w.close_group();
    }
    if (n > 1) {
      w.open_group("sfp-" + p.plane + "-final", "sfp-final");
      panel.curve(w, mm.back(), last, true);
      w.close_group();
    }
    const Eigen::Vector2d d(direction[p.axes[0]], direction[p.axes[1]]);
    const double L = 0.45 * std::min(hi.x() - lo.x(), hi.y() - lo.y());
    if (d.norm() > 1e-9) panel.arrow(w, {0, 0}, L * d.normalized(), arrow);
    panel.legend(w, {{"initial", first}, {"final", last}, {"between (dark to light)", SvgStyle{grey(0.5), 1.0, "none", "", 1}},
                     {"disturbance", arrow}});
    w.close_group();
  }
  if (!sample_t_s.empty()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu poses from t = %.2f s to %.2f s of the run", sample_t_s.size(),
                  sample_t_s.front(), sample_t_s.back());
    w.text({20, ph + top + 70}, buf, 12);
  }
  w.save(path);
}

}  // namespace stiffrt::core::cli
