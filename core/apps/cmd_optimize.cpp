// stiffrt-analyze optimize: the quasi-static nullspace optimisation of Sec. IV
// (eq. 9–11) from one pose — the redundant joints turn the arm so that the
// SFE extent σ (eq. 8) along the disturbance direction grows while the end
// effector stays put; reports σ and the SFR extent before and after.
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "figures/region_section.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/control/nullspace_optimizer.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "figures/svg_plots.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<FlagSpec> optimize_flags() {
  auto f = analysis_flags();
  f.push_back({"--iterations", "N", false, "largest number of optimiser iterations (default 200)"});
  f.push_back({"--svg", "FILE", false, "write the figure (both arms | both regions)"});
  f.push_back({"--planes", "xy[,xz,yz]", false, "spatial tasks: the planes the figure draws (default xy,xz,yz)"});
  return f;
}

// The planes --planes names (each once, in the order given); without the
// flag every plane of the task.
std::vector<std::array<int, 2>> chosen_planes(const Flags& flags, TaskSpace task) {
  const std::vector<std::array<int, 2>> all = section_planes(task);
  if (!flags.has("--planes")) return all;
  const std::string text = flags.value("--planes");
  std::vector<std::array<int, 2>> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    bool found = false;
    for (const auto& pl : all) {
      if (axis_name(task, pl[0]) + axis_name(task, pl[1]) == name) {
        for (const auto& o : out) {
          if (o == pl) throw UsageError("--planes: '" + name + "' given twice in '" + text + "'");
        }
        out.push_back(pl);
        found = true;
      }
    }
    if (!found) {
      std::string names;
      for (const auto& pl : all) names += (names.empty() ? "" : ", ") + axis_name(task, pl[0]) + axis_name(task, pl[1]);
      throw UsageError("--planes: '" + name + "' in '" + text + "' is not a plane of this task; expected a comma list of " +
                       names);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string usage() {
  return "usage: stiffrt-analyze optimize --config FILE (--q-deg a,b,... | --pose NAME) --direction dx,dy[,dz]\n"
         "                                [--kc ...] [--resolution pinv|dyn] [--iterations N] [--json]\n"
         "                                [--svg FILE [--planes xy,xz,yz]]\n\n"
         "Climbs V = sigma^2 (eq. 9, sigma of eq. (8) along the direction) on the self-motion manifold\n"
         "of a redundant arm with the dynamically consistent nullspace (eq. 10-11), holding the end\n"
         "effector. Prints the initial and final q, sigma and the SFR extent along the direction\n"
         "(eq. 3 march with --resolution) before and after, and the end-effector drift. The figure\n"
         "draws the SFR and SFE (displacements in each plane) before and after; for a spatial task\n"
         "--planes picks the planes (e.g. --planes xy: the paper's Fig. 9).\n\nflags:\n" +
         flags_usage(optimize_flags());
}

template <typename Derived>
std::string fmt_deg(const RobotModel& model, const Eigen::MatrixBase<Derived>& q) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << "[";
  for (int i = 0; i < q.size(); ++i) {
    os << (i ? ", " : "") << (model.joints[i].type == JointType::kRevolute ? q[i] * 180.0 / M_PI : q[i]);
  }
  return os.str() + "]";
}

int run_optimize(const std::vector<std::string>& args) {
  const Flags flags = parse_flags(args, optimize_flags());
  if (printed_help(flags, usage)) return kExitOk;
  const AnalysisInputs in = resolve_analysis_inputs(flags);
  const RobotModel& model = in.config.model;
  check_redundant(model);
  OptimizeRequest req;
  req.q0 = in.q0;
  req.Kc = in.Kc;
  req.direction = in.direction;
  req.resolution = in.resolution;
  if (flags.has("--iterations")) {
    const std::vector<double> v = parse_number_list(flags.value("--iterations"), "--iterations");
    check_iterations(v.size() == 1 ? v[0] : 0.0, "--iterations", flags.value("--iterations"));
    req.max_iterations = static_cast<int>(v[0]);
  }
  const std::vector<std::array<int, 2>> planes = chosen_planes(flags, model.task);
  if (flags.has("--planes") && !flags.has("--svg")) throw UsageError("--planes: only with --svg (it picks the figure's planes)");
  const OptimizeReport rep = compute_optimize(model, req);
  const NullspaceOptimizerOptions& opt = rep.options;
  const NullspaceOptimizerResult& res = rep.result;
  const SfrOptions& sopt = rep.sfr_options;
  const SfrRay& before = rep.before;
  const SfrRay& after = rep.after;

  if (flags.has("--svg")) {
    std::vector<PlaneSection> si, sf;
    for (const auto& pl : planes) {
      si.push_back(compute_plane_section(model, res.q_initial, in.Kc, pl[0], pl[1], 360, sopt));
      sf.push_back(compute_plane_section(model, res.q_final, in.Kc, pl[0], pl[1], 360, sopt));
    }
    std::ostringstream title;
    title << model.name << (in.pose_name.empty() ? "" : " configuration " + in.pose_name)
          << ": sigma " << std::setprecision(4) << res.sigma_initial_m * 1000 << " -> " << res.sigma_final_m * 1000
          << " mm, SFR extent " << before.extent_m * 1000 << " -> " << after.extent_m * 1000 << " mm";
    write_optimize_svg(flags.value("--svg"), title.str(), model, res.q_initial, res.q_final, in.direction, si, sf);
  }

  if (flags.has("--json")) {
    std::cout << optimize_json(model, req, rep, in.config.source, in.pose_name).dump(2) << "\n";
    return kExitOk;
  }
  std::ostringstream os;
  os << std::setprecision(6);
  os << "optimize: " << model.name << " (" << model.dof() << " joints, task " << task_name(model.task) << ")"
     << (in.pose_name.empty() ? "" : ", configuration " + in.pose_name) << "\n";
  os << "  q initial [deg]      " << fmt_deg(model, res.q_initial) << "\n";
  os << "  q final   [deg]      " << fmt_deg(model, res.q_final) << "\n";
  os << "  sigma along d [m]    " << res.sigma_initial_m << " -> " << res.sigma_final_m << "  (eq. 8)\n";
  os << "  SFR extent along d   " << before.extent_m << " -> " << after.extent_m << " m  (saturating joint "
     << before.saturating_joint + 1 << " -> " << after.saturating_joint + 1 << ", " << to_string(in.resolution)
     << ")\n";
  os << "  end-effector drift   " << res.ee_drift_m << " m\n";
  os << "  iterations           " << res.iterations << (res.converged ? " (converged)" : " (iteration limit)")
     << ", nullspace " << to_string(opt.metric) << "\n";
  std::cout << os.str();
  return kExitOk;
}

const bool kRegistered = register_subcommand(
    {"optimize", "nullspace optimisation of a redundant arm toward a disturbance (eq. 9-11)", run_optimize});

}  // namespace
}  // namespace stiffrt::core::cli
