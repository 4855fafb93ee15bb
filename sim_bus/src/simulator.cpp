#include "stiffrt/error.hpp"
#include "stiffrt/sim_bus/simulator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "stiffrt/sim_bus/damiao_drive.hpp"

namespace stiffrt::sim_bus {

using drivers::CanFrame;

namespace {

constexpr std::uint16_t kNoJoint = 0xFFFF;
constexpr std::size_t kLateCapacity = 1024;

PlantOptions plant_options(const SimConfig& c) {
  PlantOptions o;
  o.actuator = c.actuator;
  o.end_stops = c.end_stops;
  o.friction = c.friction;
  o.environment = c.environment;
  return o;
}

[[noreturn]] void fail(const SimConfig& c, const std::string& what) {
  throw Error(ErrorKind::kConfig, c.source + ": " + what);
}

// The model, once its joint count is checked against the per-joint lists of
// the config the plant takes (before the plant is built from them).
core::RobotModel checked_model(core::RobotModel model, const SimConfig& c) {
  const std::size_t n = static_cast<std::size_t>(model.dof());
  const std::size_t k = c.actuator.armature_kgm2.size();
  if (k != 0 && k != n) {
    fail(c, "actuator.armature_kgm2: " + std::to_string(k) + " values: expected " + std::to_string(n) +
                " (one per joint of the model)");
  }
  return model;
}

}  // namespace

Simulator::Simulator(core::RobotModel model, drivers::JointMapConfig joint_map, SimConfig config)
    : map_(std::move(joint_map)),
      config_(std::move(config)),
      plant_(checked_model(std::move(model), config_), plant_options(config_)) {
  drivers::validate(map_);
  const auto n = static_cast<std::size_t>(plant_.dof());
  if (map_.joints.size() != n) {
    fail(config_, "joint_map: value '" + map_.source + "' has " + std::to_string(map_.joints.size()) +
                      " joints: expected " + std::to_string(n) + " (the model's joint count)");
  }
  if (!(config_.rate_hz > 0.0) || !std::isfinite(config_.rate_hz)) {
    fail(config_, "rate_hz: value '" + std::to_string(config_.rate_hz) + "': expected a finite number > 0");
  }
  if (config_.substeps < 1) {
    fail(config_, "substeps: value '" + std::to_string(config_.substeps) + "': expected an integer ≥ 1");
  }
  // A fault on a joint the arm does not have would never be injected: the
  // run would look like a passed fault test.
  const std::pair<const char*, const JointFault*> joint_faults[] = {{"silent", &config_.faults.silent},
                                                                    {"stuck", &config_.faults.stuck},
                                                                    {"encoder_jump", &config_.faults.encoder_jump},
                                                                    {"torque_spike", &config_.faults.torque_spike}};
  for (const auto& [name, fault] : joint_faults) {
    if (fault->joint >= static_cast<int>(n)) {
      fail(config_, std::string("faults.") + name + ".joint: value '" + std::to_string(fault->joint + 1) +
                        "': expected a joint of this arm, 1.." + std::to_string(n));
    }
  }
  period_s_ = 1.0 / config_.rate_hz;
  drive_lookup_.assign(map_.buses.size() * 128u, kNoJoint);
  for (std::size_t j = 0; j < n; ++j) {
    const drivers::JointConfig& jc = map_.joints[j];
    if (jc.protocol == "mit") {
      drives_.push_back(std::make_unique<MitDrive>(jc, map_.buses[jc.bus_index].host_id, config_.drive.watchdog_ticks));
    } else if (jc.protocol == "damiao") {
      DamiaoSetup setup;
      setup.joint = static_cast<int>(j);
      for (const DamiaoSetup& s : config_.drive.damiao) {
        if (s.joint == static_cast<int>(j)) setup = s;
      }
      try {
        drives_.push_back(std::make_unique<DamiaoDrive>(jc, setup, config_.drive.watchdog_ticks));
      } catch (const std::invalid_argument& e) {
        fail(config_, e.what());
      }
    } else {
      fail(config_, "joint_map: joint " + std::to_string(j + 1) + " protocol: value '" + jc.protocol +
                        "': expected mit or damiao (the protocols the simulator emulates)");
    }
    joint_bus_.push_back(jc.bus_index);
    drive_lookup_[jc.bus_index * 128u + (drives_.back()->address() & 0x7Fu)] = static_cast<std::uint16_t>(j);
  }
  for (const DamiaoSetup& s : config_.drive.damiao) {
    if (s.joint >= static_cast<int>(n) || map_.joints[static_cast<std::size_t>(s.joint)].protocol != "damiao") {
      fail(config_, "drive.damiao: joint: value '" + std::to_string(s.joint + 1) +
                        "': expected a joint of this arm whose protocol is damiao");
    }
  }
  meas_.resize(n);
  stuck_value_.resize(n);
  stuck_latched_.assign(n, false);
  late_.reserve(kLateCapacity);
  buses_.reserve(map_.buses.size());
  truth_.q.resize(static_cast<Eigen::Index>(n));
  reset();
}

Simulator::~Simulator() = default;

void Simulator::reset() {
  const auto n = plant_.dof();
  JointVector q = JointVector::Zero(n), qd = JointVector::Zero(n);
  const auto load = [&](const std::vector<double>& v, JointVector& out, const char* key) {
    if (v.empty()) return;
    if (static_cast<int>(v.size()) != n) {
      fail(config_, std::string(key) + ": value '" + std::to_string(v.size()) + " values': expected " +
                        std::to_string(n) + " (one per joint)");
    }
    for (int i = 0; i < n; ++i) out[i] = v[static_cast<std::size_t>(i)];
  };
  load(config_.initial_q, q, "initial_q");
  load(config_.initial_qd, qd, "initial_qd");
  plant_.reset(q, qd);
  for (auto& d : drives_) d->reset();
  fault_rng_ = Rng(derive_seed(config_.seed, 1));
  noise_rng_ = Rng(derive_seed(config_.seed, 2));
  drop_remaining_ = 0;
  supported_ = config_.supported_until_enabled;
  late_.clear();
  stuck_latched_.assign(stuck_latched_.size(), false);
  tick_ = 0;
  counters_ = {};
  update_truth();
  sample_sensors();
}

void Simulator::attach(std::span<drivers::CanBus* const> buses) {
  if (buses.size() != map_.buses.size()) {
    throw Error(ErrorKind::kConfig, config_.source + ": expected " + std::to_string(map_.buses.size()) +
                             " bus(es) (the joint map's), got " + std::to_string(buses.size()));
  }
  buses_.assign(buses.begin(), buses.end());
}

void Simulator::attach(drivers::CanBus& bus) {
  drivers::CanBus* one[] = {&bus};
  attach(std::span<drivers::CanBus* const>(one));
}

void Simulator::set_faults(const FaultConfig& faults) noexcept {
  config_.faults = faults;
  drop_remaining_ = 0;
}

void Simulator::motor_torque(const JointVector& q, const JointVector& qd, JointVector& tau_Nm) noexcept {
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    tau_Nm[i] = drives_[j]->joint_torque_Nm(q[i], qd[i]);
  }
}

void Simulator::sample_sensors() noexcept {
  const FaultConfig& f = config_.faults;
  const std::uint32_t cpr = config_.sensors.encoder_counts_per_rev;
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    // Both noise draws every tick for every joint, so the stream does not
    // depend on which noises are configured.
    const double nv = noise_rng_.normal();
    const double nt = noise_rng_.normal();
    JointMeasurement m;
    m.position_rad = plant_.q()[i];
    if (cpr > 0) {
      const double count_rad = 2.0 * std::numbers::pi / cpr;
      m.position_rad = std::round(m.position_rad / count_rad) * count_rad;
    }
    m.velocity_rad_s = plant_.qd()[i] + config_.sensors.velocity_noise_rad_s * nv;
    m.torque_Nm = plant_.tau_applied()[i] + config_.sensors.torque_noise_Nm * nt;
    const int joint = static_cast<int>(j);
    if (f.encoder_jump.joint == joint && f.encoder_jump.window.active(tick_)) m.position_rad += f.encoder_jump.value;
    if (f.torque_spike.joint == joint && f.torque_spike.window.active(tick_)) m.torque_Nm += f.torque_spike.value;
    if (f.stuck.joint == joint && f.stuck.window.active(tick_)) {
      if (!stuck_latched_[j]) {
        stuck_value_[j] = m;
        stuck_latched_[j] = true;
      }
      m = stuck_value_[j];
    } else {
      stuck_latched_[j] = false;
    }
    meas_[j] = m;
  }
}

bool Simulator::draw_drop() noexcept {
  const double u = fault_rng_.uniform();
  if (drop_remaining_ > 0) {
    --drop_remaining_;
    return true;
  }
  if (u < config_.faults.drop_rate) {
    drop_remaining_ = config_.faults.drop_burst > 0 ? config_.faults.drop_burst - 1 : 0;
    return true;
  }
  return false;
}

void Simulator::send_reply(std::size_t bus, CanFrame& reply) noexcept {
  const FaultConfig& f = config_.faults;
  // Every decision drawn for every reply: one fault's rate does not shift the others.
  const bool drop = draw_drop();
  const bool late = fault_rng_.uniform() < f.late_rate;
  const bool corrupt = fault_rng_.uniform() < f.corrupt_rate;
  const double where = fault_rng_.uniform();
  const double what = fault_rng_.uniform();
  // Drawn only when configured, so that the other faults' sequences (and the
  // runs recorded with them) stay as they were.
  const bool duplicate = f.duplicate_rate > 0.0 && fault_rng_.uniform() < f.duplicate_rate;
  if (drop) {
    ++counters_.dropped_out;
    return;
  }
  if (corrupt && reply.len > 0) {
    const auto index = std::min<std::size_t>(static_cast<std::size_t>(where * reply.len), reply.len - 1u);
    reply.data[index] ^= static_cast<std::uint8_t>(1 + static_cast<int>(what * 255.0));
    ++counters_.corrupted;
  }
  reply.bus = static_cast<std::uint8_t>(bus);
  if (late && f.late_ticks > 0) {
    if (late_.size() < late_.capacity()) {
      late_.push_back({reply, bus, tick_ + f.late_ticks});
      ++counters_.late;
    } else {
      ++counters_.late_queue_full;
    }
    return;
  }
  for (int copy = 0; copy < (duplicate ? 2 : 1); ++copy) {
    if (buses_[bus]->send(reply) == drivers::SendStatus::kOk) {
      ++counters_.frames_out;
    } else {
      ++counters_.send_failures;
    }
  }
  if (duplicate) ++counters_.duplicated;
}

void Simulator::send_due_late() noexcept {
  std::size_t keep = 0;
  for (std::size_t i = 0; i < late_.size(); ++i) {
    if (late_[i].due_tick <= tick_) {
      if (buses_[late_[i].bus]->send(late_[i].frame) == drivers::SendStatus::kOk) {
        ++counters_.frames_out;
      } else {
        ++counters_.send_failures;
      }
    } else {
      late_[keep++] = late_[i];
    }
  }
  late_.resize(keep);  // shrinking never reallocates
}

std::uint16_t Simulator::drive_for(std::size_t bus, const CanFrame& frame) const noexcept {
  if (frame.extended) return kNoJoint;
  std::uint32_t address = frame.id;
  // Damiao register frames on 0x7FF name the ESC id in bytes 0-1.
  if (frame.id == drivers::damiao::kRegisterCanId && frame.len >= 2) address = frame.data[0] | (frame.data[1] << 8u);
  return address < 128u ? drive_lookup_[bus * 128u + address] : kNoJoint;
}

void Simulator::on_tick() noexcept {
  sample_sensors();  // 1
  const bool down = config_.faults.bus_down.active(tick_);
  if (!buses_.empty()) {
    if (down) {
      counters_.bus_down_lost += late_.size();
      late_.clear();
    } else {
      send_due_late();  // 2
    }
    for (std::size_t b = 0; b < buses_.size(); ++b) {  // 3
      for (;;) {
        const std::size_t got = buses_[b]->receive(rx_);
        if (got == 0) break;
        counters_.frames_in += got;
        if (down) {
          counters_.bus_down_lost += got;
          continue;
        }
        for (std::size_t k = 0; k < got; ++k) {
          const CanFrame& frame = rx_[k];
          const std::uint16_t j = drive_for(b, frame);
          if (j == kNoJoint || !drives_[j]->addressed(frame)) {
            ++counters_.unaddressed;
            continue;
          }
          if (config_.faults.silent.joint == j && config_.faults.silent.window.active(tick_)) {
            ++counters_.silenced;
            continue;
          }
          if (draw_drop()) {
            ++counters_.dropped_in;
            continue;
          }
          CanFrame reply;
          if (drives_[j]->handle(frame, meas_[j], reply)) send_reply(b, reply);
        }
        if (got < rx_.size()) break;
      }
    }
  }
  for (auto& d : drives_) d->end_tick();  // 4
  advance_physics();  // 5, 6
}

void Simulator::on_unattended_tick() noexcept {
  // The sensors are sampled every period, read or not: the noise streams and
  // the fault windows (a stuck value latches at its window's first tick)
  // stay on the tick grid whether or not the process stalled.
  sample_sensors();
  advance_physics();
  ++counters_.unattended_ticks;
}

void Simulator::advance_physics() noexcept {
  if (supported_) {
    for (const auto& d : drives_) supported_ = supported_ && !d->motor_mode();
  }
  if (supported_) {
    plant_.rest();  // on its support until the first drive is enabled
  } else {
    plant_.step(*this, period_s_, config_.substeps);
  }
  ++tick_;
  ++counters_.ticks;
  update_truth();
}

void Simulator::update_truth() noexcept {
  truth_.tick = tick_;
  truth_.time_s = plant_.time_s();
  truth_.q = plant_.q();
  truth_.qd = plant_.qd();
  truth_.tau_commanded = plant_.tau_commanded();
  truth_.tau_applied = plant_.tau_applied();
  truth_.tau_external = plant_.tau_external();
  truth_.f_ext_W = plant_.f_ext_W();
  truth_.X_W_tool = plant_.X_W_tool();
}

}  // namespace stiffrt::sim_bus
