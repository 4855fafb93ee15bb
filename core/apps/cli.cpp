#include "cli.hpp"

#include "stiffrt/common/output_file.hpp"
#include "stiffrt/common/strict_number.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace stiffrt::core::cli {

const std::string& Flags::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("missing required flag " + name);
  return it->second;
}

Flags parse_flags(const std::vector<std::string>& args, const std::vector<FlagSpec>& spec) {
  Flags flags;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string name = args[i];
    std::string value;
    bool inline_value = false;
    if (name.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + name + "'; flags start with --");
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (name == "--help") {
      flags.values_[name] = "";
      continue;
    }
    const auto s = std::find_if(spec.begin(), spec.end(), [&](const FlagSpec& f) { return f.name == name; });
    if (s == spec.end()) {
      std::string known;
      for (const auto& f : spec) known += (known.empty() ? "" : ", ") + f.name;
      throw UsageError("unknown flag " + name + " (known: " + known + ", --help)");
    }
    if (flags.has(name)) throw UsageError("flag " + name + " given twice");
    if (s->value_name.empty()) {
      if (inline_value) throw UsageError("flag " + name + " takes no value");
    } else if (!inline_value) {
      if (i + 1 >= args.size()) throw UsageError("flag " + name + " needs a value " + s->value_name);
      value = args[++i];
    }
    flags.values_[name] = value;
  }
  if (flags.has("--help")) return flags;
  for (const auto& f : spec) {
    if (f.required && !flags.has(f.name)) throw UsageError("missing required flag " + f.name + " " + f.value_name);
  }
  return flags;
}

std::string flags_usage(const std::vector<FlagSpec>& spec) {
  std::ostringstream os;
  for (const auto& f : spec) {
    std::string left = "  " + f.name + (f.value_name.empty() ? "" : " " + f.value_name);
    if (left.size() < 24) left.resize(24, ' ');
    os << left << " " << f.help << (f.required ? " (required)" : "") << "\n";
  }
  os << "  --help                 print this help\n";
  return os.str();
}

std::vector<double> parse_number_list(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    // The shared strict decimal parser: strtod would take "0x10" and "inf".
    const std::optional<double> v = common::parse_decimal(item);
    if (!v) {
      throw UsageError(flag + ": item " + std::to_string(out.size() + 1) + " '" + item +
                       "' is not a finite decimal number (expected a comma-separated list like 10,110)");
    }
    out.push_back(*v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

JointVector parse_q_deg(const std::string& text, const RobotModel& model, const std::string& flag) {
  const int dof = model.dof();
  const std::vector<double> deg = parse_number_list(text, flag);
  if (static_cast<int>(deg.size()) != dof) {
    throw UsageError(flag + ": got " + std::to_string(deg.size()) + " angles, the model has " + std::to_string(dof) +
                     " joints");
  }
  JointVector q(dof);
  for (int i = 0; i < dof; ++i) q[i] = model.joints[i].type == JointType::kPrismatic ? deg[i] : deg[i] * M_PI / 180.0;
  return q;
}

bool printed_help(const Flags& flags, std::string (*usage)()) {
  if (!flags.has("--help")) return false;
  std::cout << usage();
  return true;
}

std::string task_name(TaskSpace task) {
  switch (task) {
    case TaskSpace::kPlanarXY:
      return "planar_xy";
    case TaskSpace::kPosition3D:
      return "position_3d";
    case TaskSpace::kPose6D:
      return "pose_6d";
  }
  return "unknown";
}

int run_guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const common::OutputError& e) {
    std::cerr << "stiffrt-analyze " << command << ": error: " << e.what() << "\n";
    return common::kExitOutputLost;
  } catch (const std::exception& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << "stiffrt-analyze " << command << ": error: " << what << "\n";
    return kExitBadInput;
  }
}

namespace {

std::vector<Subcommand>& registry() {
  static std::vector<Subcommand> commands;
  return commands;
}

}  // namespace

bool register_subcommand(Subcommand command) {
  registry().push_back(std::move(command));
  return true;
}

std::vector<Subcommand> subcommands() {
  std::vector<Subcommand> out = registry();
  std::sort(out.begin(), out.end(), [](const Subcommand& a, const Subcommand& b) { return a.name < b.name; });
  return out;
}

}  // namespace stiffrt::core::cli
