// stiffrt-analyze sweep: the paper's Fig. 2 — push the end effector along a
// direction from several poses and follow the force f = Kc δx and the joint
// torques of the relinearised law eq. (3) until the first joint saturates.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis/analysis_report.hpp"
#include "analysis/analysis_setup.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "figures/svg_plots.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<FlagSpec> sweep_flags() {
  auto f = analysis_flags();
  f.push_back({"--poses", "A,B,...", false, "several named configurations of the analysis config"});
  f.push_back({"--step", "M", false, "fixed march step in metres (2e-6..0.1, default 1e-4)"});
  f.push_back({"--svg", "FILE", false, "write the figure (force and joint torques vs displacement)"});
  return f;
}

std::string usage() {
  return "usage: stiffrt-analyze sweep --config FILE (--poses A,B,... | --pose NAME | --q-deg a,b,...)\n"
         "                             --direction dx,dy[,dz] [--kc ...] [--resolution pinv|dyn] [--step M]\n"
         "                             [--json] [--svg FILE]\n\n"
         "For each pose, displaces the end effector along the direction with the stiffness law\n"
         "f = Kc dx, follows the joint torques by eq. (3) and reports where the first joint\n"
         "saturates (the paper's Fig. 2: y_A and y_B).\n\nflags:\n" +
         flags_usage(sweep_flags());
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) throw UsageError("--poses: empty name in '" + text + "'");
    out.push_back(item.substr(b, e - b + 1));
  }
  if (out.empty()) throw UsageError("--poses: expected NAME,NAME,...");
  return out;
}

double march_step(const Flags& flags) {
  if (!flags.has("--step")) return 1e-4;
  const auto v = parse_number_list(flags.value("--step"), "--step");
  check_step(v.size() == 1 ? v[0] : 0.0, "--step", flags.value("--step"));
  return v[0];
}

// The names of --poses, or one empty name (the pose of --pose / --q-deg).
std::vector<std::string> pose_names(const Flags& flags) {
  if (!flags.has("--poses")) return {""};
  if (flags.has("--pose") || flags.has("--q-deg")) throw UsageError("--poses: give it alone, not with --pose/--q-deg");
  return split_names(flags.value("--poses"));
}

// One resolved input set per pose: re-parse the shared flags with --pose NAME.
std::vector<AnalysisInputs> inputs_per_pose(const Flags& flags, const std::vector<std::string>& names) {
  const std::vector<FlagSpec> shared = analysis_flags();
  std::vector<AnalysisInputs> inputs;
  for (const auto& name : names) {
    std::vector<std::string> a;
    for (const auto& f : shared) {
      if (!f.value_name.empty() && flags.has(f.name)) a.push_back(f.name + "=" + flags.value(f.name));
    }
    if (!name.empty()) a.push_back("--pose=" + name);
    inputs.push_back(resolve_analysis_inputs(parse_flags(a, shared)));
  }
  return inputs;
}

// The fixed-step march from each pose, its trace kept (the plot is the
// march's trace: one point a step).
std::vector<SweepCurve> sweep_curves(const RobotModel& model, const std::vector<AnalysisInputs>& inputs,
                                     const std::vector<std::string>& names, double step) {
  std::vector<SweepCurve> curves;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    SfrOptions opt;
    opt.mode = SfrMarchMode::kFixedStep;
    opt.step_m = step;
    opt.resolution = inputs[i].resolution;
    opt.record_trace = true;
    SweepCurve c;
    c.name = names[i].empty() ? "q0" : names[i];
    c.ray = sfr_march(model, inputs[i].q0, inputs[i].Kc, inputs[i].direction, opt);
    curves.push_back(std::move(c));
  }
  return curves;
}

void write_figure(const std::string& path, const RobotModel& model, const TaskMatrix& Kc, const TaskVector& d,
                  const std::vector<SweepCurve>& curves) {
  std::ostringstream title;
  title << model.name << ": push along [";
  for (int r = 0; r < d.size(); ++r) title << (r ? ", " : "") << d[r];
  title << "], Kc = [";  // rows in kN/m, as the paper writes it
  for (int r = 0; r < Kc.rows(); ++r) {
    title << (r ? ", [" : "[");
    for (int c = 0; c < Kc.cols(); ++c) title << (c ? ", " : "") << Kc(r, c) / 1000.0;
    title << "]";
  }
  title << "] kN/m; saturation at ";
  for (std::size_t i = 0; i < curves.size(); ++i)
    title << (i ? ", " : "") << curves[i].name << " " << std::setprecision(4) << curves[i].ray.extent_m * 1000 << " mm";
  write_sweep_svg(path, title.str(), model, Kc, d, curves);
}

void print_json(const RobotModel& model, const std::vector<AnalysisInputs>& inputs,
                const std::vector<SweepCurve>& curves, double step) {
  const TaskMatrix& Kc = inputs[0].Kc;
  const TaskVector& d = inputs[0].direction;
  nlohmann::json out;
  out["command"] = "sweep";
  out["config"] = inputs[0].config.source;
  out["model"] = model.name;
  out["direction"] = to_json(d);
  out["step_m"] = step;
  out["curves"] = nlohmann::json::array();
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const SfrRay& r = curves[i].ray;
    nlohmann::json c;
    c["name"] = curves[i].name;
    c["q_rad"] = to_json(inputs[i].q0);
    c["extent_m"] = r.extent_m;
    c["saturating_joint"] = r.saturating_joint + 1;
    c["force_at_saturation_N"] = to_json(TaskVector(Kc * (r.extent_m * d)));
    c["tau_end_Nm"] = to_json(r.tau_end_Nm);
    c["q_end_rad"] = to_json(r.q_end);
    nlohmann::json tr = nlohmann::json::array();
    for (const auto& p : r.trace) tr.push_back({{"s_m", p.s_m}, {"q_rad", to_json(p.q)}, {"tau_Nm", to_json(p.tau_Nm)}});
    c["trace"] = tr;
    out["curves"].push_back(c);
  }
  std::cout << out.dump(2) << "\n";
}

void print_text(const RobotModel& model, const TaskMatrix& Kc, const TaskVector& d,
                const std::vector<SweepCurve>& curves) {
  std::ostringstream os;
  os << std::setprecision(6) << "sweep: " << model.name << " pushed along [";
  for (int r = 0; r < d.size(); ++r) os << (r ? ", " : "") << d[r];
  os << "]\n";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const SfrRay& r = curves[i].ray;
    const TaskVector f = Kc * (r.extent_m * d);
    os << "  " << std::setw(4) << curves[i].name << ": saturates at s = " << r.extent_m << " m, joint "
       << r.saturating_joint + 1 << ", |f| = " << f.norm() << " N, tau = [" << r.tau_end_Nm.transpose() << "] N m\n";
  }
  for (std::size_t i = 1; i < curves.size(); ++i) {
    os << "  " << curves[i].name << (curves[i].ray.extent_m > curves[0].ray.extent_m ? " saturates later than " : " does not saturate later than ")
       << curves[0].name << "\n";
  }
  std::cout << os.str();
}

int run_sweep(const std::vector<std::string>& args) {
  const Flags flags = parse_flags(args, sweep_flags());
  if (printed_help(flags, usage)) return kExitOk;
  const double step = march_step(flags);
  const std::vector<std::string> names = pose_names(flags);
  const std::vector<AnalysisInputs> inputs = inputs_per_pose(flags, names);
  const RobotModel& model = inputs[0].config.model;
  const std::vector<SweepCurve> curves = sweep_curves(model, inputs, names, step);
  const TaskMatrix& Kc = inputs[0].Kc;
  const TaskVector& d = inputs[0].direction;
  if (flags.has("--svg")) write_figure(flags.value("--svg"), model, Kc, d, curves);
  if (flags.has("--json")) {
    print_json(model, inputs, curves, step);
  } else {
    print_text(model, Kc, d, curves);
  }
  return kExitOk;
}

const bool kRegistered = register_subcommand(
    {"sweep", "force and joint torques vs displacement until saturation, for several poses (Fig. 2)", run_sweep});

}  // namespace
}  // namespace stiffrt::core::cli
