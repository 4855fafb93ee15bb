// stiffrt-analyze region: the stiffness feasibility of one pose — SFR (eq. 3
// march), SFP and SFE (eq. 5, 8) along a disturbance direction, the SFE
// axes, region areas/volumes — as text or JSON, and optionally the figure
// (Fig. 3/4 style).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "figures/region_section.hpp"
#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "figures/svg_plots.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<FlagSpec> region_flags() {
  auto f = analysis_flags();
  f.push_back({"--directions", "N", false, "number of SFR directions (default 360 in a plane, 400 in 3-D)"});
  f.push_back({"--step", "M", false, "SFR march step in metres (default 1e-4; error is O(step))"});
  f.push_back({"--svg", "FILE", false, "write the figure (arm | displacement regions | force regions)"});
  return f;
}

std::string usage() {
  return "usage: stiffrt-analyze region --config FILE (--q-deg a,b,... | --pose NAME) --direction dx,dy[,dz]\n"
         "                              [--kc ...] [--resolution pinv|dyn] [--directions N] [--step M]\n"
         "                              [--json] [--svg FILE]\n\n"
         "Stiffness feasibility at pose q0 for the Cartesian stiffness Kc: the extents along the\n"
         "direction of the SFR (relinearised law eq. (3) marched until a joint torque saturates),\n"
         "the SFP (|W Jt Kc dx| <= 1) and the SFE (eq. (8)); the saturating joint (1-based); the SFE\n"
         "semi-axes and axes; SFR/SFP areas (planar) or volumes (3-D; the translational part of a\n"
         "6-D task). Text is in metres.\n\nflags:\n" +
         flags_usage(region_flags());
}

int parse_direction_count(const Flags& flags, const std::string& name, int fallback) {
  if (!flags.has(name)) return fallback;
  const std::vector<double> v = parse_number_list(flags.value(name), name);
  check_direction_count(v.size() == 1 ? v[0] : 0.0, name, flags.value(name));
  return static_cast<int>(v[0]);
}

double parse_step(const Flags& flags) {
  if (!flags.has("--step")) return 1e-4;
  const std::vector<double> v = parse_number_list(flags.value("--step"), "--step");
  check_step(v.size() == 1 ? v[0] : 0.0, "--step", flags.value("--step"));
  return v[0];
}

template <typename Derived>
std::string fmt_vec(const Eigen::MatrixBase<Derived>& v) {
  std::ostringstream os;
  os << std::setprecision(6) << "[";
  for (int i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  return os.str() + "]";
}

int run_region(const std::vector<std::string>& args) {
  const std::vector<FlagSpec> spec = region_flags();
  const Flags flags = parse_flags(args, spec);
  if (flags.has("--help")) {
    std::cout << usage();
    return kExitOk;
  }
  const AnalysisInputs in = resolve_analysis_inputs(flags);
  const RobotModel& model = in.config.model;
  const int m = model.task_dim();
  const bool planar_region = m == 2;
  RegionRequest req;
  req.q0 = in.q0;
  req.Kc = in.Kc;
  req.direction = in.direction;
  req.resolution = in.resolution;
  req.directions = parse_direction_count(flags, "--directions", planar_region ? 360 : 400);
  req.step_m = parse_step(flags);
  const RegionReport rep = compute_region(model, req);
  const SfrOptions& opt = rep.options;
  const SfrRay& ray = rep.ray;
  const double sfp_ext = rep.sfp_extent_m;
  const int sfp_joint = rep.sfp_joint;
  const SfeAxes& axes = rep.axes;
  const double sigma = rep.sigma_m;
  const SfrRegion& region = rep.region;
  const Polytope& sfp_poly = rep.sfp;
  const TaskVector& x0 = rep.x0_m;
  const int directions = req.directions;

  if (flags.has("--svg")) {
    std::vector<PlaneSection> sections;
    for (const auto& pl : section_planes(model.task)) {
      sections.push_back(compute_plane_section(model, in.q0, in.Kc, pl[0], pl[1], planar_region ? directions : 180, opt));
    }
    std::ostringstream title;
    title << model.name << (in.pose_name.empty() ? "" : " configuration " + in.pose_name) << ", q0 = [";
    for (int i = 0; i < model.dof(); ++i) title << (i ? ", " : "") << std::setprecision(4) << in.q0[i] * 180 / M_PI;
    title << "] deg, SFR along the direction " << std::setprecision(4) << ray.extent_m * 1000 << " mm (joint "
          << ray.saturating_joint + 1 << ")";
    write_region_svg(flags.value("--svg"), title.str(), model, in.q0, in.direction, sections);
  }

  const int sat = ray.saturating_joint >= 0 ? ray.saturating_joint + 1 : 0;
  if (flags.has("--json")) {
    std::cout << region_json(model, req, rep, in.config.source, in.pose_name).dump(2) << "\n";
    return kExitOk;
  }
  std::ostringstream os;
  os << std::setprecision(6);
  os << "region: " << model.name << " (" << task_name(model.task) << ", " << model.dof() << " joints)"
     << (in.pose_name.empty() ? "" : ", configuration " + in.pose_name) << "\n";
  os << "  q0 [rad]            " << fmt_vec(in.q0) << "\n";
  os << "  x0 [m]              " << fmt_vec(x0) << "\n";
  os << "  direction (unit)    " << fmt_vec(in.direction) << "\n";
  os << "  redundancy resolution " << to_string(in.resolution) << ", step " << opt.step_m << " m\n";
  os << "extent along the direction [m]:\n";
  os << "  SFR (eq. 3 march)   " << ray.extent_m << "   saturating joint " << (sat ? std::to_string(sat) : "none")
     << (ray.status != FeasibilityStatus::kOk ? std::string(" (") + to_string(ray.status) + ")" : "") << "\n";
  os << "  SFP (linearised)    " << sfp_ext << "   limiting joint " << sfp_joint + 1 << "\n";
  os << "  SFE (eq. 8, sigma)  " << sigma << "\n";
  os << "SFE semi-axes [m] and axes (columns, major first):\n  " << fmt_vec(axes.semi_axes_m) << "\n";
  for (int r = 0; r < m; ++r) {
    os << "   ";
    for (int c = 0; c < m; ++c) os << std::fixed << std::setprecision(6) << std::setw(11) << axes.axes(r, c) << " ";
    os << std::defaultfloat << std::setprecision(6);
    os << "\n";
  }
  const char* unit = planar_region ? " m^2" : " m^3";
  const char* what = planar_region ? "area" : (m == 3 ? "volume" : "volume (translational section)");
  os << "SFR " << what << "  " << region.measure << unit << "   (" << region.rays.size() << " directions)\n";
  os << "SFR min/max extent  " << region.min_extent_m << " / " << region.max_extent_m << " m\n";
  os << "SFP " << what << "  " << sfp_poly.measure << unit << "\n";
  std::cout << os.str();
  return kExitOk;
}

const bool kRegistered =
    register_subcommand({"region", "stiffness feasibility (SFR, SFP, SFE) of one pose along a direction", run_region});

}  // namespace
}  // namespace stiffrt::core::cli
