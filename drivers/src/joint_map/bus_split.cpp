#include "stiffrt/drivers/joint_map/bus_split.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "stiffrt/drivers/joint_map/bus_budget.hpp"

namespace stiffrt::drivers {

namespace {

// A one-bus config holding the given joints, to ask the budget about.
JointMapConfig trial_bus(const JointMapConfig& config, std::size_t bus, const std::vector<std::size_t>& joints) {
  JointMapConfig trial;
  trial.source = config.source;
  trial.tick_rate_hz = config.tick_rate_hz;
  trial.stale_after_ticks = config.stale_after_ticks;
  trial.buses.push_back(config.buses[bus]);
  for (const std::size_t j : joints) {
    JointConfig jc = config.joints[j];
    jc.bus_index = 0;
    trial.joints.push_back(std::move(jc));
  }
  return trial;
}

double load_of(const JointMapConfig& config, std::size_t bus, const std::vector<std::size_t>& joints) {
  return check_bus_budget(trial_bus(config, bus, joints)).buses.at(0).load;
}

std::string unused_name(const JointMapConfig& config, const std::vector<std::string>& taken, const std::string& base) {
  for (int k = 2;; ++k) {
    const std::string name = base + "_" + std::to_string(k);
    const bool used = std::any_of(config.buses.begin(), config.buses.end(), [&](const BusConfig& b) { return b.name == name; }) ||
                      std::find(taken.begin(), taken.end(), name) != taken.end();
    if (!used) return name;
  }
}

std::string joint_list(const JointMapConfig& config, const std::vector<std::size_t>& joints) {
  std::string s;
  for (const std::size_t j : joints) {
    if (!s.empty()) s += ", ";
    s += std::to_string(j + 1) + " " + config.joints[j].name;  // 1-based for people
  }
  return s;
}

}  // namespace

BusSplitSuggestion suggest_bus_split(const JointMapConfig& config) {
  BusSplitSuggestion out;
  const BudgetReport report = check_bus_budget(config);
  std::vector<std::string> taken;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    if (report.buses.at(b).verdict != BudgetVerdict::kRefuse) continue;
    BusSplit split;
    split.bus = config.buses[b].name;
    std::vector<std::size_t> on_bus;
    for (std::size_t j = 0; j < config.joints.size(); ++j) {
      if (config.joints[j].bus_index == b) on_bus.push_back(j);
    }
    // Greedy in joint order, each bus up to the warning load; a joint that
    // alone exceeds it gets a bus of its own as long as it fits at 100 %.
    std::vector<std::size_t> current;
    for (const std::size_t j : on_bus) {
      std::vector<std::size_t> with = current;
      with.push_back(j);
      if (current.empty() || load_of(config, b, with) <= kBudgetWarnLoad) {
        current = std::move(with);
        continue;
      }
      split.joints.push_back(std::move(current));
      current = {j};
    }
    if (!current.empty()) split.joints.push_back(std::move(current));
    for (const auto& group : split.joints) {
      if (load_of(config, b, group) > 1.0) split.impossible = true;
    }
    const std::size_t fit = report.buses[b].joints_fit;
    split.minimum_buses = fit == 0 ? 0 : (on_bus.size() + fit - 1) / fit;

    char head[256];
    std::snprintf(head, sizeof head, "bus %s: %zu joints at %u bit/s and %.0f Hz need %.1f %% of the bus",
                  split.bus.c_str(), on_bus.size(), config.buses[b].bitrate_bps, config.tick_rate_hz,
                  100.0 * report.buses[b].load);
    std::string line = head;
    if (split.impossible) {
      line += "; one joint alone does not fit: raise bitrate_bps (or use CAN FD) or lower tick_rate_hz";
    } else {
      split.new_bus_names.push_back(split.bus);
      for (std::size_t k = 1; k < split.joints.size(); ++k) {
        split.new_bus_names.push_back(unused_name(config, taken, split.bus));
        taken.push_back(split.new_bus_names.back());
      }
      line += "; split it into " + std::to_string(split.joints.size()) + " buses with 25 % headroom (at least " +
              std::to_string(split.minimum_buses) + " at 100 %):";
      for (std::size_t k = 0; k < split.joints.size(); ++k) {
        line += (k == 0 ? " " : "; ") + split.new_bus_names[k] + " = joints " + joint_list(config, split.joints[k]);
      }
    }
    out.message += line + "\n";
    out.splits.push_back(std::move(split));
  }
  return out;
}

JointMapConfig apply_bus_split(const JointMapConfig& config, const BusSplitSuggestion& suggestion) {
  JointMapConfig out = config;
  for (const BusSplit& split : suggestion.splits) {
    if (split.impossible) throw std::invalid_argument("bus " + split.bus + ": cannot be split (one joint alone does not fit)");
    const auto old = std::find_if(out.buses.begin(), out.buses.end(), [&](const BusConfig& b) { return b.name == split.bus; });
    if (old == out.buses.end()) throw std::invalid_argument("bus " + split.bus + ": not in the config");
    const BusConfig base = *old;
    auto insert_at = old + 1;
    for (std::size_t k = 1; k < split.joints.size(); ++k) {
      BusConfig nb = base;
      nb.name = split.new_bus_names[k];
      nb.uri = base.uri + "_" + std::to_string(k + 1);
      insert_at = out.buses.insert(insert_at, nb) + 1;
      for (const std::size_t j : split.joints[k]) out.joints.at(j).bus = nb.name;
    }
  }
  validate(out);  // recomputes bus_index for every joint
  return out;
}

}  // namespace stiffrt::drivers
