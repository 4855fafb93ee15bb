#include "stiffrt/drivers/buses/bus_set.hpp"

#include "stiffrt/drivers/buses/bus_error.hpp"
#include "stiffrt/drivers/buses/bus_uri.hpp"

namespace stiffrt::drivers {

BusSet BusSet::open(const JointMapConfig& config) {
  std::vector<std::unique_ptr<CanBus>> buses;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    const BusConfig& bc = config.buses[b];
    try {
      buses.push_back(open_bus(bc.uri));
    } catch (const BusOpenError& e) {
      throw BusOpenError(e.failure(), config.source + ": buses[" + std::to_string(b) + "] (" + bc.name + "): " + e.what(), bc.uri);
    }
  }
  return BusSet(std::move(buses));
}

BusSet::BusSet(std::vector<std::unique_ptr<CanBus>> buses) : buses_(std::move(buses)) {
  for (std::size_t b = 0; b < buses_.size(); ++b) buses_[b]->set_bus_index(static_cast<std::uint8_t>(b));
}

std::size_t BusSet::send(std::span<const CanFrame> frames) noexcept {
  std::size_t ok = 0;
  for (const CanFrame& f : frames) {
    if (f.bus >= buses_.size()) {
      ++misrouted_;
      continue;
    }
    if (buses_[f.bus]->send(f) == SendStatus::kOk) ++ok;
  }
  return ok;
}

std::size_t BusSet::receive(std::span<CanFrame> out) noexcept {
  if (buses_.empty()) return 0;
  const std::size_t share = out.size() / buses_.size();
  std::size_t n = 0;
  for (auto& bus : buses_) n += bus->receive(out.subspan(n, share));
  for (auto& bus : buses_) {
    if (n == out.size()) break;
    n += bus->receive(out.subspan(n));
  }
  return n;
}

}  // namespace stiffrt::drivers
