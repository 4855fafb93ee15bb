// stiffrt-analyze sweep: the paper's Fig. 2 — push the end effector along a
// direction from several poses and follow the force f = Kc δx and the joint
// torques of the relinearised law eq. (3) until the first joint saturates.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis/analysis_setup.hpp"
#include "stiffrt/core/feasibility/sfr.hpp"
#include "figures/svg_plots.hpp"

namespace stiffrt::core::cli {
namespace {

std::vector<FlagSpec> sweep_flags() {
  auto f = analysis_flags();
  f.push_back({"--poses", "A,B,...", false, "several named configurations of the analysis config"});
  f.push_back({"--step", "M", false, "march step in metres (default 1e-4)"});
  f.push_back({"--svg", "FILE", false, "write the figure (force and joint torques vs displacement)"});
  return f;
}

std::string usage() {
  return "usage: stiffrt-analyze sweep --config FILE (--poses A,B,... | --pose NAME | --q-deg a,b,...)\n"
         "                             --direction dx,dy[,dz] [--kc ...] [--step M] [--json] [--svg FILE]\n\n"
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

int run_sweep(const std::vector<std::string>& args) {
  const std::vector<FlagSpec> spec = sweep_flags();
  const Flags flags = parse_flags(args, spec);
  if (flags.has("--help")) {
    std::cout << usage();
    return kExitOk;
  }
  double step = 1e-4;
  if (flags.has("--step")) {
    const auto v = parse_number_list(flags.value("--step"), "--step");
    if (v.size() != 1 || !(v[0] > 0.0) || v[0] > 0.1)
      throw UsageError("--step: expected one step in metres, 0 < step <= 0.1, got '" + flags.value("--step") + "'");
    step = v[0];
  }
  // One resolved input set per pose: re-parse the shared flags with --pose NAME.
  std::vector<std::string> names;
  if (flags.has("--poses")) {
    if (flags.has("--pose") || flags.has("--q-deg")) throw UsageError("--poses: give it alone, not with --pose/--q-deg");
    names = split_names(flags.value("--poses"));
  } else {
    names.push_back("");
  }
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
  const RobotModel& model = inputs[0].config.model;
  std::vector<SweepCurve> curves;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    SfrOptions opt;
    opt.step_m = step;
    opt.resolution = inputs[i].resolution;
    opt.record_trace = true;
    SweepCurve c;
    c.name = names[i].empty() ? "q0" : names[i];
    c.ray = sfr_march(model, inputs[i].q0, inputs[i].Kc, inputs[i].direction, opt);
    curves.push_back(std::move(c));
  }
  const TaskMatrix& Kc = inputs[0].Kc;
  const TaskVector& d = inputs[0].direction;
  if (flags.has("--svg")) {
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
    write_sweep_svg(flags.value("--svg"), title.str(), model, Kc, d, curves);
  }
  if (flags.has("--json")) {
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
    return kExitOk;
  }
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
  return kExitOk;
}

const bool kRegistered = register_subcommand(
    {"sweep", "force and joint torques vs displacement until saturation, for several poses (Fig. 2)", run_sweep});

}  // namespace
}  // namespace stiffrt::core::cli
