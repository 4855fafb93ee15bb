// stiffrt-analyze trajectory: the stiffness feasibility polytope along a
// joint trajectory recorded by `stiffrt --lockstep --trajectory-csv` (the
// paper's Fig. 11): the SFP projected on the xy, xz and yz planes at the
// first active pose (blue), the last (red) and poses between (grey), with σ
// (eq. 8), the extent of the projected SFP along the disturbance (its
// support: the largest push the linearised model allows with any rotation
// and other motion free) and the extent along the ray (pure translation
// along the disturbance) at both ends. The projections are exact: the
// convex hull of the projected vertices of the m-D SFP.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "analysis/analysis_setup.hpp"
#include "stiffrt/core/feasibility/force_polytope.hpp"
#include "stiffrt/core/model/kinematics.hpp"
#include "stiffrt/core/feasibility/polygon_geometry.hpp"
#include "stiffrt/core/feasibility/polytope_projection.hpp"
#include "stiffrt/core/feasibility/sfe.hpp"
#include "stiffrt/core/feasibility/sfp.hpp"
#include "stiffrt/core/model/workspace.hpp"
#include "figures/svg_trajectory.hpp"
#include "analysis/trajectory_csv_reader.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<FlagSpec> trajectory_flags() {
  std::vector<FlagSpec> f = {
      {"--config", "FILE", true, "analysis config (robot + Kc) or a bare robot model (then --kc)"},
      {"--csv", "FILE", true, "joint trajectory from stiffrt --lockstep --trajectory-csv"},
      {"--kc", "k11,k12,...", false, "Cartesian stiffness: m*m values row-major, or m values (diagonal)"},
      {"--direction", "dx,dy[,dz]", false, "disturbance direction (any length > 0)"},
      {"--samples", "N", false, "poses drawn, first and last included (default 12, 2..200)"},
      {"--until", "S", false, "ignore rows after t = S seconds (e.g. the --seconds of the run: its stop ramp)"},
      {"--svg", "FILE", false, "write the figure (SFP projected on xy | xz | yz)"},
      {"--json", "", false, "print one JSON object instead of text"},
  };
  for (FlagSpec& c : chain_flags()) f.push_back(std::move(c));
  return f;
}

std::string usage() {
  return "usage: stiffrt-analyze trajectory --config FILE --csv FILE [--kc ...] [--direction dx,dy,dz]\n"
         "                                  [--samples N] [--until S] [--svg FILE] [--json] [--base LINK --tip LINK]\n\n"
         "Reads the joint trajectory of a lockstep run (stiffrt --trajectory-csv), keeps the rows in\n"
         "mode active (the nullspace trajectory) and evaluates, at N poses spread evenly over them,\n"
         "the SFP |W J^T Kc dx| <= 1 projected on the xy, xz and yz planes of the translation (exact:\n"
         "the hull of its projected vertices), sigma along the direction (eq. 8), the extent of the\n"
         "projected SFP along it (max d.dx over the SFP) and the extent along the ray s*d. Text is in\n"
         "metres. The figure needs a bounded SFP (at least as many joints as task coordinates, no\n"
         "singular pose).\n\nflags:\n" +
         flags_usage(trajectory_flags());
}

struct PoseFeasibility {
  double t_s = 0.0;
  double sigma_m = 0.0;
  double sfp_extent_m = 0.0;            // along the ray s·d (a section of the SFP)
  int sfp_joint = -1;                   // 0-based, limiting the ray
  double sfp_projected_extent_m = 0.0;  // max d·δx over the SFP; +inf when it is unbounded
};

int run_trajectory(const std::vector<std::string>& args) {
  const std::vector<FlagSpec> spec = trajectory_flags();
  const Flags flags = parse_flags(args, spec);
  if (flags.has("--help")) {
    std::cout << usage();
    return kExitOk;
  }
  const AnalysisConfig cfg = load_analysis_config(flags.value("--config"), chain_choice(flags));
  const RobotModel& model = cfg.model;
  if (model.task == TaskSpace::kPlanarXY) throw UsageError("trajectory: " + model.name + " is planar; it draws 3-D sections");
  const int m = model.task_dim();
  TaskMatrix Kc;
  if (flags.has("--kc")) {
    Kc = parse_stiffness(flags.value("--kc"), m, "--kc");
  } else if (cfg.Kc) {
    Kc = *cfg.Kc;
  } else {
    throw UsageError("--kc: required (the config " + cfg.source + " gives no stiffness_N_per_m)");
  }
  if (check_stiffness(Kc) != FeasibilityStatus::kOk) throw UsageError("--kc: Kc must be symmetric positive definite");
  std::vector<double> dir;
  if (flags.has("--direction")) {
    dir = parse_number_list(flags.value("--direction"), "--direction");
  } else if (cfg.direction) {
    dir = *cfg.direction;
  } else {
    throw UsageError("--direction: required (the config gives none)");
  }
  if (dir.size() != 3 && static_cast<int>(dir.size()) != m) {
    throw UsageError("--direction: " + std::to_string(dir.size()) + " values; expected 3 (a translation) or " +
                     std::to_string(m));
  }
  TaskVector d = TaskVector::Zero(m);
  for (std::size_t i = 0; i < dir.size(); ++i) d[static_cast<int>(i)] = dir[i];
  if (!(d.norm() > 0.0)) throw UsageError("--direction: zero length");
  d.normalize();
  int samples = 12;
  if (flags.has("--samples")) {
    const std::vector<double> v = parse_number_list(flags.value("--samples"), "--samples");
    if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < 2 || v[0] > 200) {
      throw UsageError("--samples: expected one whole number from 2 to 200, got '" + flags.value("--samples") + "'");
    }
    samples = static_cast<int>(v[0]);
  }

  double until_s = std::numeric_limits<double>::infinity();
  if (flags.has("--until")) {
    const std::vector<double> v = parse_number_list(flags.value("--until"), "--until");
    if (v.size() != 1 || !(v[0] > 0.0)) throw UsageError("--until: expected one time in seconds > 0, got '" + flags.value("--until") + "'");
    until_s = v[0];
  }
  const std::string csv = flags.value("--csv");
  std::vector<TrajectorySample> active;
  for (auto& s : read_trajectory_csv(csv, model.dof())) {
    if (s.mode == "active" && s.t_s <= until_s + 1e-9) active.push_back(std::move(s));
  }
  if (active.size() < 2) throw UsageError(csv + ": fewer than 2 rows in mode active; nothing to draw");
  std::vector<std::size_t> picks;
  const int k_max = std::min<int>(samples, static_cast<int>(active.size()));
  for (int k = 0; k < k_max; ++k) {
    picks.push_back(static_cast<std::size_t>(std::llround(static_cast<double>(k) * (active.size() - 1) / (k_max - 1))));
  }

  const JointVector limits = model.torque_limits();
  const JointVector w_tau = torque_scaling(limits);
  Workspace ws(model);
  std::vector<TrajectoryPanel> panels;
  for (const auto& pl : std::vector<std::array<int, 2>>{{0, 1}, {0, 2}, {1, 2}}) {
    TrajectoryPanel p;
    p.axes = pl;
    p.plane = std::string(1, "xyz"[pl[0]]) + std::string(1, "xyz"[pl[1]]);
    panels.push_back(p);
  }
  std::vector<PoseFeasibility> feas;
  std::vector<double> times;
  for (std::size_t idx : picks) {
    const TrajectorySample& s = active[idx];
    forward_kinematics(model, s.q, ws);
    task_jacobian(model, ws);
    PoseFeasibility f;
    f.t_s = s.t_s;
    TaskMatrix A;
    sfe_matrix(ws.J, Kc, w_tau, A);
    sfe_sigma(A, d, f.sigma_m);
    sfp_extent(ws.J, Kc, w_tau, d, f.sfp_extent_m, f.sfp_joint);
    const HPolytopeVertices P = sfp_vertices(ws.J, Kc, limits);
    const bool bounded = P.status == HPolytopeStatus::kOk;
    if (bounded) {
      f.sfp_projected_extent_m = -std::numeric_limits<double>::infinity();
      for (const Eigen::VectorXd& v : P.vertices) f.sfp_projected_extent_m = std::max(f.sfp_projected_extent_m, d.dot(v));
    } else {
      f.sfp_projected_extent_m = std::numeric_limits<double>::infinity();
    }
    feas.push_back(f);
    times.push_back(s.t_s);
    if (flags.has("--svg")) {
      if (!bounded) {
        std::ostringstream msg;
        msg << "--svg: the SFP of " << model.name << " at t = " << s.t_s << " s is unbounded (" << model.dof()
            << " joints for " << m << " task coordinates, or a singular pose): its projections are not polygons";
        throw UsageError(msg.str());
      }
      for (auto& p : panels) p.sfp_m.push_back(project_vertices(P.vertices, p.axes));
    }
  }
  const PoseFeasibility& a = feas.front();
  const PoseFeasibility& b = feas.back();
  if (flags.has("--svg")) {
    std::ostringstream title;
    title << model.name << ": SFP projections along the nullspace trajectory, sigma " << std::setprecision(4)
          << a.sigma_m * 1000 << " -> " << b.sigma_m * 1000 << " mm, projected SFP extent "
          << a.sfp_projected_extent_m * 1000 << " -> " << b.sfp_projected_extent_m * 1000 << " mm";
    write_trajectory_svg(flags.value("--svg"), title.str(), panels, d, times);
  }
  if (flags.has("--json")) {
    nlohmann::json out;
    out["command"] = "trajectory";
    out["config"] = cfg.source;
    out["csv"] = csv;
    out["model"] = model.name;
    out["direction"] = to_json(d);
    out["active_rows"] = active.size();
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& f : feas) {
      poses.push_back({{"t_s", f.t_s},
                       {"sigma_m", f.sigma_m},
                       {"sfp_extent_m", f.sfp_extent_m},
                       {"sfp_limiting_joint", f.sfp_joint + 1},
                       {"sfp_projected_extent_m", f.sfp_projected_extent_m}});
    }
    out["poses"] = poses;
    out["sigma_initial_m"] = a.sigma_m;
    out["sigma_final_m"] = b.sigma_m;
    out["sfp_extent_initial_m"] = a.sfp_extent_m;
    out["sfp_extent_final_m"] = b.sfp_extent_m;
    // null when the SFP is unbounded (JSON has no infinity)
    out["sfp_projected_extent_initial_m"] = a.sfp_projected_extent_m;
    out["sfp_projected_extent_final_m"] = b.sfp_projected_extent_m;
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::ostringstream os;
  os << std::setprecision(6);
  os << "trajectory: " << model.name << ", " << active.size() << " active rows of " << csv << ", " << feas.size()
     << " poses\n";
  for (const auto& f : feas) {
    os << "  t " << std::setw(8) << f.t_s << " s  sigma " << f.sigma_m << " m  projected SFP extent "
       << f.sfp_projected_extent_m << " m  ray " << f.sfp_extent_m << " m (joint " << f.sfp_joint + 1 << ")\n";
  }
  os << "  sigma along d                  " << a.sigma_m << " -> " << b.sigma_m << " m  (eq. 8)\n";
  os << "  projected SFP extent along d   " << a.sfp_projected_extent_m << " -> " << b.sfp_projected_extent_m
     << " m  (max d.dx over the SFP)\n";
  os << "  SFP extent along d (ray s*d)   " << a.sfp_extent_m << " -> " << b.sfp_extent_m << " m\n";
  std::cout << os.str();
  return kExitOk;
}

const bool kRegistered = register_subcommand(
    {"trajectory", "SFP along a recorded joint trajectory (Fig. 11: xy/xz/yz, first blue, last red)", run_trajectory});

}  // namespace
}  // namespace stiffrt::core::cli
