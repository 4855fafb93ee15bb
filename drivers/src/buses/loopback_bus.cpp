#include "stiffrt/error.hpp"
#include "stiffrt/drivers/buses/loopback_bus.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

namespace stiffrt::drivers {

std::shared_ptr<LoopbackNetwork> LoopbackNetwork::create(std::string name, LoopbackOptions options) {
  return std::shared_ptr<LoopbackNetwork>(new LoopbackNetwork(std::move(name), options));
}

LoopbackNetwork::LoopbackNetwork(std::string name, LoopbackOptions options)
    : name_(std::move(name)), options_(options) {
  if (options_.rx_capacity == 0 || options_.max_nodes == 0) {
    throw std::invalid_argument("loopback:" + name_ + ": rx_capacity and max_nodes must be > 0");
  }
  nodes_.reserve(options_.max_nodes);
  delayed_.reserve(options_.delay_capacity);
}

std::unique_ptr<LoopbackBus> LoopbackNetwork::open_node() {
  auto it = std::find(nodes_.begin(), nodes_.end(), nullptr);
  if (it == nodes_.end() && nodes_.size() >= options_.max_nodes) {
    throw Error(ErrorKind::kBus, "loopback:" + name_ + ": already " + std::to_string(options_.max_nodes) +
                             " nodes attached (max_nodes)");
  }
  std::unique_ptr<LoopbackBus> node(new LoopbackBus(shared_from_this(), options_.rx_capacity));
  if (it != nodes_.end()) {
    *it = node.get();
  } else {
    nodes_.push_back(node.get());
  }
  return node;
}

std::size_t LoopbackNetwork::node_count() const noexcept {
  return static_cast<std::size_t>(std::count_if(nodes_.begin(), nodes_.end(), [](auto* n) { return n != nullptr; }));
}

void LoopbackNetwork::detach(const LoopbackBus* node) noexcept {
  for (auto& n : nodes_) {
    if (n == node) n = nullptr;
  }
  // Delayed frames from a node that left still arrive (they are on the wire);
  // only the sender pointer is forgotten.
  for (auto& d : delayed_) {
    if (d.from == node) d.from = nullptr;
  }
}

void LoopbackNetwork::set_faults(const LoopbackFaults& faults) noexcept {
  faults_ = faults;
  rng_state_ = faults.seed;
}

// splitmix64: small, fast, and the same sequence on every platform.
double LoopbackNetwork::uniform() noexcept {
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

void LoopbackNetwork::transmit(const LoopbackBus* from, const CanFrame& frame) noexcept {
  // Draw all four decisions for every frame so that one fault's probability
  // does not shift the random sequence of the others.
  const bool drop = uniform() < faults_.drop_probability;
  const bool corrupt = uniform() < faults_.corrupt_probability;
  const bool duplicate = uniform() < faults_.duplicate_probability;
  const bool delay = uniform() < faults_.delay_probability;
  const double where = uniform();
  const double what = uniform();
  if (drop) {
    ++fault_stats_.dropped;
    return;
  }
  CanFrame f = frame;
  if (corrupt && f.len > 0 && !f.rtr) {
    const auto index = std::min<std::size_t>(static_cast<std::size_t>(where * f.len), f.len - 1u);
    f.data[index] ^= static_cast<std::uint8_t>(1 + static_cast<unsigned>(what * 255.0) % 255u);
    ++fault_stats_.corrupted;
  }
  const int copies = duplicate ? 2 : 1;
  if (duplicate) ++fault_stats_.duplicated;
  for (int c = 0; c < copies; ++c) {
    if (delay && faults_.delay_ticks > 0) {
      if (delayed_.size() >= options_.delay_capacity) {
        ++fault_stats_.delay_queue_full;
        continue;
      }
      delayed_.push_back({f, from, tick_ + faults_.delay_ticks});
      ++fault_stats_.delayed;
    } else {
      deliver(from, f);
    }
  }
}

void LoopbackNetwork::deliver(const LoopbackBus* from, const CanFrame& frame) noexcept {
  CanFrame f = frame;
  f.timestamp_ns = static_cast<std::int64_t>(tick_) * options_.tick_period_ns;
  for (LoopbackBus* n : nodes_) {
    if (n != nullptr && n != from) n->push(f);
  }
}

void LoopbackNetwork::inject(const CanFrame& frame) noexcept { deliver(nullptr, frame); }

void LoopbackNetwork::advance_tick() noexcept {
  ++tick_;
  // Deliver in the order they were sent; keep the rest (stable, in place).
  std::size_t keep = 0;
  for (std::size_t i = 0; i < delayed_.size(); ++i) {
    if (delayed_[i].due_tick <= tick_) {
      deliver(delayed_[i].from, delayed_[i].frame);
    } else {
      delayed_[keep++] = delayed_[i];
    }
  }
  delayed_.resize(keep);  // shrinking never reallocates
}

std::shared_ptr<LoopbackNetwork> loopback_network(std::string_view name, LoopbackOptions options) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<LoopbackNetwork>, std::less<>> registry;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = registry.find(name);
  if (it != registry.end()) {
    if (auto existing = it->second.lock()) return existing;
  }
  auto network = LoopbackNetwork::create(std::string(name), options);
  registry[std::string(name)] = network;
  return network;
}

LoopbackBus::LoopbackBus(std::shared_ptr<LoopbackNetwork> network, std::size_t capacity)
    : network_(std::move(network)), name_("loopback:" + network_->name()), ring_(capacity) {}

LoopbackBus::~LoopbackBus() { network_->detach(this); }

SendStatus LoopbackBus::send(const CanFrame& frame) noexcept {
  if (!is_valid(frame) || frame.error) {
    ++stats_.tx_invalid;
    return SendStatus::kInvalid;
  }
  ++stats_.frames_out;
  network_->transmit(this, frame);
  return SendStatus::kOk;
}

void LoopbackBus::push(const CanFrame& frame) noexcept {
  if (count_ == ring_.size()) {
    ++stats_.rx_overflow;  // newest frame lost, like a full socket buffer
    return;
  }
  ring_[(head_ + count_) % ring_.size()] = frame;
  ++count_;
}

std::size_t LoopbackBus::receive(std::span<CanFrame> out) noexcept {
  std::size_t n = 0;
  while (n < out.size() && count_ > 0) {
    out[n] = ring_[head_];
    out[n].bus = bus_index();
    head_ = (head_ + 1) % ring_.size();
    --count_;
    if (out[n].error) {
      apply_error_frame(out[n], stats_);
    } else {
      ++stats_.frames_in;
    }
    ++n;
  }
  return n;
}

}  // namespace stiffrt::drivers
