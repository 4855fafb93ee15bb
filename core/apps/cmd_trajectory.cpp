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

// --kc, else the config's stiffness; symmetric positive definite.
TaskMatrix chosen_stiffness(const Flags& flags, const AnalysisConfig& cfg, int m) {
  TaskMatrix Kc;
  if (flags.has("--kc")) {
    Kc = parse_stiffness(flags.value("--kc"), m, "--kc");
  } else if (cfg.Kc) {
    Kc = *cfg.Kc;
  } else {
    throw UsageError("--kc: required (the config " + cfg.source + " gives no stiffness_N_per_m)");
  }
  if (check_stiffness(Kc) != FeasibilityStatus::kOk) throw UsageError("--kc: Kc must be symmetric positive definite");
  return Kc;
}

// --direction, else the config's: 3 values (a translation) or m, made unit.
TaskVector chosen_direction(const Flags& flags, const AnalysisConfig& cfg, int m) {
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
  if (!d.allFinite() || !(d.cwiseAbs().maxCoeff() >= std::numeric_limits<double>::min())) {
    throw UsageError("--direction: zero length or not finite");
  }
  return d.stableNormalized();  // [1e308, 1e308] is a direction too (its norm overflows)
}

int sample_count(const Flags& flags) {
  if (!flags.has("--samples")) return 12;
  const std::vector<double> v = parse_number_list(flags.value("--samples"), "--samples");
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < 2 || v[0] > 200) {
    throw UsageError("--samples: expected one whole number from 2 to 200, got '" + flags.value("--samples") + "'");
  }
  return static_cast<int>(v[0]);
}

double until_seconds(const Flags& flags) {
  if (!flags.has("--until")) return std::numeric_limits<double>::infinity();
  const std::vector<double> v = parse_number_list(flags.value("--until"), "--until");
  if (v.size() != 1 || !(v[0] > 0.0)) throw UsageError("--until: expected one time in seconds > 0, got '" + flags.value("--until") + "'");
  return v[0];
}

// The rows in mode active up to until_s; at least two.
std::vector<TrajectorySample> active_rows(const std::string& csv, int dof, double until_s) {
  std::vector<TrajectorySample> active;
  for (auto& s : read_trajectory_csv(csv, dof)) {
    if (s.mode == "active" && s.t_s <= until_s + 1e-9) active.push_back(std::move(s));
  }
  if (active.size() < 2) throw UsageError(csv + ": fewer than 2 rows in mode active; nothing to draw");
  return active;
}

// Up to `samples` row indices spread evenly over `count` rows, first and last included.
std::vector<std::size_t> picked_rows(int samples, std::size_t count) {
  std::vector<std::size_t> picks;
  const int k_max = std::min<int>(samples, static_cast<int>(count));
  for (int k = 0; k < k_max; ++k) {
    picks.push_back(static_cast<std::size_t>(std::llround(static_cast<double>(k) * (count - 1) / (k_max - 1))));
  }
  return picks;
}

// σ (eq. 8), the extent along the ray and the projected SFP's support along
// d at one pose; P: the SFP's vertices there.
PoseFeasibility pose_feasibility(const RobotModel& model, const TrajectorySample& s, const TaskMatrix& Kc,
                                 const TaskVector& d, Workspace& ws, HPolytopeVertices& P) {
  const JointVector limits = model.torque_limits();
  const JointVector w_tau = torque_scaling(limits);
  forward_kinematics(model, s.q, ws);
  task_jacobian(model, ws);
  PoseFeasibility f;
  f.t_s = s.t_s;
  TaskMatrix A;
  sfe_matrix(ws.J, Kc, w_tau, A);
  sfe_sigma(A, d, f.sigma_m);
  sfp_extent(ws.J, Kc, w_tau, d, f.sfp_extent_m, f.sfp_joint);
  P = sfp_vertices(ws.J, Kc, limits);
  if (P.status == HPolytopeStatus::kOk) {
    f.sfp_projected_extent_m = -std::numeric_limits<double>::infinity();
    for (const Eigen::VectorXd& v : P.vertices) f.sfp_projected_extent_m = std::max(f.sfp_projected_extent_m, d.dot(v));
  } else {
    f.sfp_projected_extent_m = std::numeric_limits<double>::infinity();
  }
  return f;
}

// The figure's three panels: the SFP projected on xy, xz and yz.
std::vector<TrajectoryPanel> empty_panels() {
  std::vector<TrajectoryPanel> panels;
  for (const auto& pl : std::vector<std::array<int, 2>>{{0, 1}, {0, 2}, {1, 2}}) {
    TrajectoryPanel p;
    p.axes = pl;
    p.plane = std::string(1, "xyz"[pl[0]]) + std::string(1, "xyz"[pl[1]]);
    panels.push_back(p);
  }
  return panels;
}

struct TrajectoryRun {
  std::string config;
  std::string csv;
  std::size_t active_rows = 0;
  TaskVector d;
  std::vector<PoseFeasibility> feas;
};

void print_json(const RobotModel& model, const TrajectoryRun& run) {
  const PoseFeasibility& a = run.feas.front();
  const PoseFeasibility& b = run.feas.back();
  nlohmann::json out;
  out["command"] = "trajectory";
  out["config"] = run.config;
  out["csv"] = run.csv;
  out["model"] = model.name;
  out["direction"] = to_json(run.d);
  out["active_rows"] = run.active_rows;
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& f : run.feas) {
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
}

void print_text(const RobotModel& model, const TrajectoryRun& run) {
  const PoseFeasibility& a = run.feas.front();
  const PoseFeasibility& b = run.feas.back();
  std::ostringstream os;
  os << std::setprecision(6);
  os << "trajectory: " << model.name << ", " << run.active_rows << " active rows of " << run.csv << ", "
     << run.feas.size() << " poses\n";
  for (const auto& f : run.feas) {
    os << "  t " << std::setw(8) << f.t_s << " s  sigma " << f.sigma_m << " m  projected SFP extent "
       << f.sfp_projected_extent_m << " m  ray " << f.sfp_extent_m << " m (joint " << f.sfp_joint + 1 << ")\n";
  }
  os << "  sigma along d                  " << a.sigma_m << " -> " << b.sigma_m << " m  (eq. 8)\n";
  os << "  projected SFP extent along d   " << a.sfp_projected_extent_m << " -> " << b.sfp_projected_extent_m
     << " m  (max d.dx over the SFP)\n";
  os << "  SFP extent along d (ray s*d)   " << a.sfp_extent_m << " -> " << b.sfp_extent_m << " m\n";
  std::cout << os.str();
}

int run_trajectory(const std::vector<std::string>& args) {
  const Flags flags = parse_flags(args, trajectory_flags());
  if (printed_help(flags, usage)) return kExitOk;
  const AnalysisConfig cfg = load_analysis_config(flags.value("--config"), chain_choice(flags));
  const RobotModel& model = cfg.model;
  if (model.task == TaskSpace::kPlanarXY) throw UsageError("trajectory: " + model.name + " is planar; it draws 3-D sections");
  const int m = model.task_dim();
  const TaskMatrix Kc = chosen_stiffness(flags, cfg, m);
  TrajectoryRun run;
  run.config = cfg.source;
  run.d = chosen_direction(flags, cfg, m);
  const int samples = sample_count(flags);
  const double until_s = until_seconds(flags);
  run.csv = flags.value("--csv");
  const std::vector<TrajectorySample> active = active_rows(run.csv, model.dof(), until_s);
  run.active_rows = active.size();

  const bool svg = flags.has("--svg");
  Workspace ws(model);
  std::vector<TrajectoryPanel> panels = empty_panels();
  std::vector<double> times;
  for (std::size_t idx : picked_rows(samples, active.size())) {
    const TrajectorySample& s = active[idx];
    HPolytopeVertices P;
    run.feas.push_back(pose_feasibility(model, s, Kc, run.d, ws, P));
    times.push_back(s.t_s);
    if (!svg) continue;
    if (P.status != HPolytopeStatus::kOk) {
      std::ostringstream msg;
      msg << "--svg: the SFP of " << model.name << " at t = " << s.t_s << " s is unbounded (" << model.dof()
          << " joints for " << m << " task coordinates, or a singular pose): its projections are not polygons";
      throw UsageError(msg.str());
    }
    for (auto& p : panels) p.sfp_m.push_back(project_vertices(P.vertices, p.axes));
  }
  if (svg) {
    const PoseFeasibility& a = run.feas.front();
    const PoseFeasibility& b = run.feas.back();
    std::ostringstream title;
    title << model.name << ": SFP projections along the nullspace trajectory, sigma " << std::setprecision(4)
          << a.sigma_m * 1000 << " -> " << b.sigma_m * 1000 << " mm, projected SFP extent "
          << a.sfp_projected_extent_m * 1000 << " -> " << b.sfp_projected_extent_m * 1000 << " mm";
    write_trajectory_svg(flags.value("--svg"), title.str(), panels, run.d, times);
  }
  if (flags.has("--json")) {
    print_json(model, run);
  } else {
    print_text(model, run);
  }
  return kExitOk;
}

const bool kRegistered = register_subcommand(
    {"trajectory", "SFP along a recorded joint trajectory (Fig. 11: xy/xz/yz, first blue, last red)", run_trajectory});

}  // namespace
}  // namespace stiffrt::core::cli
