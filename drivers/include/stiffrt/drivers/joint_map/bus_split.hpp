#pragma once
// What to do when the bus budget refuses a joint map: split each overloaded
// bus into the fewest buses of the same bitrate that carry its joints, in
// joint order, with the 25 % headroom the budget asks for. The packing asks
// check_bus_budget itself whether a candidate bus fits, so a suggestion is
// never one the budget would refuse or warn about.
#include <cstddef>
#include <string>
#include <vector>

#include "stiffrt/drivers/joint_map/joint_map_config.hpp"

namespace stiffrt::drivers {

struct BusSplit {
  std::string bus;                                // the overloaded bus
  std::size_t minimum_buses = 0;                  // at 100 % load
  std::vector<std::string> new_bus_names;         // first one keeps the old name
  std::vector<std::vector<std::size_t>> joints;   // per new bus: 0-based joint indices of config.joints
  bool impossible = false;                        // one joint alone does not fit the bus
};

struct BusSplitSuggestion {
  std::vector<BusSplit> splits;                   // one per refused bus; empty when everything fits
  std::string message;                            // for a person, one line per refused bus; empty when fine
};

// Start-up only (allocates). Never throws for a validated config.
BusSplitSuggestion suggest_bus_split(const JointMapConfig& config);

// The config with each split applied: new buses appended after the old one's
// position (same uri with "_2", "_3" … appended, to be edited by the user),
// joints moved to them, drive ids kept. Throws std::invalid_argument when a
// split is impossible.
JointMapConfig apply_bus_split(const JointMapConfig& config, const BusSplitSuggestion& suggestion);

}  // namespace stiffrt::drivers
