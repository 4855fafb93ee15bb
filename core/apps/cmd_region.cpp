// stiffrt-analyze region: the stiffness feasibility of one pose — SFR (eq. 3
// march), SFP and SFE (eq. 5, 8) along a disturbance direction, the SFE
// axes, region areas/volumes — as text or JSON, and optionally the figure
// (Fig. 3/4 style).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis_setup.hpp"
#include "region_section.hpp"
#include "stiffrt/core/force_polytope.hpp"
#include "stiffrt/core/kinematics.hpp"
#include "stiffrt/core/sfe.hpp"
#include "stiffrt/core/sfp.hpp"
#include "stiffrt/core/workspace.hpp"
#include "svg_plots.hpp"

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

int parse_positive_int(const Flags& flags, const std::string& name, int fallback) {
  if (!flags.has(name)) return fallback;
  const std::vector<double> v = parse_number_list(flags.value(name), name);
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < 8 || v[0] > 100000) {
    throw UsageError(name + ": expected one whole number from 8 to 100000, got '" + flags.value(name) + "'");
  }
  return static_cast<int>(v[0]);
}

double parse_step(const Flags& flags) {
  if (!flags.has("--step")) return 1e-4;
  const std::vector<double> v = parse_number_list(flags.value("--step"), "--step");
  if (v.size() != 1 || !(v[0] > 0.0) || v[0] > 0.1) {
    throw UsageError("--step: expected one step in metres, 0 < step <= 0.1, got '" + flags.value("--step") + "'");
  }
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
  const int directions = parse_positive_int(flags, "--directions", planar_region ? 360 : 400);
  SfrOptions opt;
  opt.step_m = parse_step(flags);
  opt.resolution = in.resolution;

  Workspace ws(model);
  forward_kinematics(model, in.q0, ws);
  task_jacobian(model, ws);
  const JointVector limits = model.torque_limits();
  const JointVector w = torque_scaling(limits);

  // Along the direction.
  const SfrRay ray = sfr_march(model, in.q0, in.Kc, in.direction, opt);
  double sfp_ext = 0.0;
  int sfp_joint = -1;
  sfp_extent(ws.J, in.Kc, w, in.direction, sfp_ext, sfp_joint);
  SfeWorkspace sws(model.dof(), m);
  SfeAxes axes;
  sfe_axes(ws.J, in.Kc, w, sws, axes);
  double sigma = 0.0;
  sfe_sigma(sws.A, in.direction, sigma);  // eq. (8)

  // Whole regions: planar (2-D), or the translational 3-D part.
  const std::vector<int> trans = {0, 1, 2};
  SfrRegion region = planar_region ? sfr_region_plane(model, in.q0, in.Kc, directions, {0, 1}, opt)
                                   : sfr_region_3d(model, in.q0, in.Kc, directions, trans, opt);
  const Polytope sfp_poly = planar_region || m == 3 ? sfp_polytope(ws.J, in.Kc, limits)
                                                    : sfp_polytope(ws.J, in.Kc, limits, trans);
  const char* measure_key = planar_region ? "area_m2" : "volume_m3";
  const Eigen::Vector3d p = ws.X_W_tool.translation();
  TaskVector x0 = planar_region ? TaskVector(p.head<2>()) : TaskVector(p);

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
    nlohmann::json out;
    out["command"] = "region";
    out["config"] = in.config.source;
    out["model"] = model.name;
    out["task"] = task_name(model.task);
    if (!in.pose_name.empty()) out["pose"] = in.pose_name;
    out["q_rad"] = to_json(in.q0);
    out["x0_m"] = to_json(x0);
    out["Kc_N_per_m"] = to_json(in.Kc);
    out["direction"] = to_json(in.direction);
    out["resolution"] = to_string(in.resolution);
    out["step_m"] = opt.step_m;
    out["extent_m"] = {{"sfr", ray.extent_m}, {"sfp", sfp_ext}, {"sfe", sigma}};
    out["saturating_joint"] = sat;  // 1-based; 0: none within the march range
    out["sfr_status"] = to_string(ray.status);
    out["sfp_limiting_joint"] = sfp_joint + 1;
    out["sfe"] = {{"semi_axes_m", to_json(axes.semi_axes_m)}, {"axes", to_json(axes.axes)}};
    out["sfr"] = {{measure_key, region.measure},
                  {"min_extent_m", region.min_extent_m},
                  {"max_extent_m", region.max_extent_m},
                  {"directions", static_cast<int>(region.rays.size())}};
    if (region.min_ray >= 0) out["sfr"]["min_direction"] = to_json(region.rays[region.min_ray].direction);
    if (region.max_ray >= 0) out["sfr"]["max_direction"] = to_json(region.rays[region.max_ray].direction);
    out["sfp"] = {{measure_key, sfp_poly.measure}, {"vertices", static_cast<int>(sfp_poly.vertices.size())}};
    std::cout << out.dump(2) << "\n";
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
