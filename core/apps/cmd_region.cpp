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
  f.push_back({"--step", "M", false,
               "fixed SFR march step in metres (2e-6..0.1; error O(step)); default: the bracketed march"});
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
  if (!flags.has("--step")) return 0.0;  // the default march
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

void write_figure(const std::string& path, const RobotModel& model, const AnalysisInputs& in, const RegionRequest& req,
                  const RegionReport& rep) {
  const bool planar_region = model.task_dim() == 2;
  std::vector<PlaneSection> sections;
  for (const auto& pl : section_planes(model.task)) {
    sections.push_back(
        compute_plane_section(model, in.q0, in.Kc, pl[0], pl[1], planar_region ? req.directions : 180, rep.options));
  }
  std::ostringstream title;
  title << model.name << (in.pose_name.empty() ? "" : " configuration " + in.pose_name) << ", q0 = [";
  for (int i = 0; i < model.dof(); ++i) title << (i ? ", " : "") << std::setprecision(4) << in.q0[i] * 180 / M_PI;
  title << "] deg, SFR along the direction " << std::setprecision(4) << rep.ray.extent_m * 1000 << " mm (joint "
        << rep.ray.saturating_joint + 1 << ")";
  write_region_svg(path, title.str(), model, in.q0, in.direction, sections);
}

void print_text(const RobotModel& model, const AnalysisInputs& in, const RegionReport& rep) {
  const int m = model.task_dim();
  const bool planar_region = m == 2;
  const SfrOptions& opt = rep.options;
  const SfrRay& ray = rep.ray;
  const int sat = ray.saturating_joint >= 0 ? ray.saturating_joint + 1 : 0;
  std::ostringstream os;
  os << std::setprecision(6);
  os << "region: " << model.name << " (" << task_name(model.task) << ", " << model.dof() << " joints)"
     << (in.pose_name.empty() ? "" : ", configuration " + in.pose_name) << "\n";
  os << "  q0 [rad]            " << fmt_vec(in.q0) << "\n";
  os << "  x0 [m]              " << fmt_vec(rep.x0_m) << "\n";
  os << "  direction (unit)    " << fmt_vec(in.direction) << "\n";
  os << "  redundancy resolution " << to_string(in.resolution) << ", " << to_string(opt.mode) << " march";
  if (opt.mode == SfrMarchMode::kFixedStep) os << ", step " << opt.step_m << " m";
  os << "\n";
  os << "extent along the direction [m]:\n";
  os << "  SFR (eq. 3 march)   " << ray.extent_m << "   saturating joint " << (sat ? std::to_string(sat) : "none")
     << (ray.status != FeasibilityStatus::kOk ? std::string(" (") + to_string(ray.status) + ")" : "") << "\n";
  os << "  SFP (linearised)    " << rep.sfp_extent_m << "   limiting joint " << rep.sfp_joint + 1 << "\n";
  os << "  SFE (eq. 8, sigma)  " << rep.sigma_m << "\n";
  // A 6-D task's axes mix translation (m) and rotation (rad): rows x y z, rx ry rz.
  os << (m == 6 ? "SFE semi-axes [m along x y z, rad along rx ry rz] and axes (columns, major first):\n  "
                : "SFE semi-axes [m] and axes (columns, major first):\n  ")
     << fmt_vec(rep.axes.semi_axes_m) << "\n";
  for (int r = 0; r < m; ++r) {
    os << "   ";
    for (int c = 0; c < m; ++c) os << std::fixed << std::setprecision(6) << std::setw(11) << rep.axes.axes(r, c) << " ";
    os << std::defaultfloat << std::setprecision(6);
    os << "\n";
  }
  const char* unit = planar_region ? " m^2" : " m^3";
  const char* what = planar_region ? "area" : (m == 3 ? "volume" : "volume (translational section)");
  os << "SFR " << what << "  " << rep.region.measure << unit << "   (" << rep.region.rays.size() << " directions)\n";
  os << "SFR min/max extent  " << rep.region.min_extent_m << " / " << rep.region.max_extent_m << " m\n";
  os << "SFP " << what << "  " << rep.sfp.measure << unit << "\n";
  std::cout << os.str();
}

int run_region(const std::vector<std::string>& args) {
  const Flags flags = parse_flags(args, region_flags());
  if (printed_help(flags, usage)) return kExitOk;
  const AnalysisInputs in = resolve_analysis_inputs(flags);
  const RobotModel& model = in.config.model;
  RegionRequest req;
  req.q0 = in.q0;
  req.Kc = in.Kc;
  req.direction = in.direction;
  req.resolution = in.resolution;
  req.directions = parse_direction_count(flags, "--directions", model.task_dim() == 2 ? 360 : 400);
  req.step_m = parse_step(flags);
  if (req.step_m > 0.0) check_march_work(req.step_m, req.directions, "--step");
  const RegionReport rep = compute_region(model, req);
  if (flags.has("--svg")) write_figure(flags.value("--svg"), model, in, req, rep);
  if (flags.has("--json")) {
    std::cout << region_json(model, req, rep, in.config.source, in.pose_name).dump(2) << "\n";
  } else {
    print_text(model, in, rep);
  }
  return kExitOk;
}

const bool kRegistered =
    register_subcommand({"region", "stiffness feasibility (SFR, SFP, SFE) of one pose along a direction", run_region});

}  // namespace
}  // namespace stiffrt::core::cli
