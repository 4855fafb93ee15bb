#include "stiffrt/error.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "stiffrt/drivers/joint_map/bus_split.hpp"

namespace stiffrt::drivers {
namespace {

// The temperature a limit applies to: the drive's, or the rotor's when higher.
double hottest_C(const JointFeedback& f) noexcept {
  return f.has_rotor_temperature ? std::max(f.temperature_C, f.rotor_temperature_C) : f.temperature_C;
}

}  // namespace

JointBusMap::JointBusMap(JointMapConfig config, BudgetPolicy policy) : config_(std::move(config)) {
  validate(config_);
  budget_ = check_bus_budget(config_);
  if (policy == BudgetPolicy::kRefuse && budget_.refused()) {
    throw Error(ErrorKind::kConfig, config_.source + ": bus budget exceeded:\n" + budget_.summary() +
                             suggest_bus_split(config_).message);
  }
  if (config_.joints.size() >= kNoJoint) throw Error(ErrorKind::kConfig, config_.source + ": too many joints");
  reply_credit_cap_ = static_cast<int>(std::clamp<std::uint32_t>(config_.stale_after_ticks + 1, 2, 64));
  by_bus_and_id_.assign(config_.buses.size() * 256u, kNoJoint);
  joints_on_bus_.resize(config_.buses.size());
  bus_counters_.resize(config_.buses.size());
  joints_.reserve(config_.joints.size());
  for (std::size_t j = 0; j < config_.joints.size(); ++j) {
    const JointConfig& jc = config_.joints[j];
    Joint joint;
    joint.protocol = make_motor_protocol(jc, config_.buses[jc.bus_index]);
    joint.bus = jc.bus_index;
    joints_.push_back(std::move(joint));
    by_bus_and_id_[jc.bus_index * 256u + jc.drive_id] = static_cast<std::uint16_t>(j);
    joints_on_bus_[jc.bus_index].push_back(j);
  }
  // One owner per (bus, protocol) sends that protocol's per-bus frames.
  for (std::size_t b = 0; b < joints_on_bus_.size(); ++b) {
    std::vector<std::string_view> seen;
    for (const std::size_t j : joints_on_bus_[b]) {
      const std::string_view name = joints_[j].protocol->name();
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
      seen.push_back(name);
      bus_frame_owners_.push_back(j);
    }
  }
  std::array<CanFrame, 16> scratch;
  frames_per_tick_ = joints_.size();
  for (const std::size_t j : bus_frame_owners_) frames_per_tick_ += joints_[j].protocol->bus_frames(scratch);
}

std::size_t JointBusMap::append_bus_frames(std::span<CanFrame> out, std::size_t n) const noexcept {
  for (const std::size_t j : bus_frame_owners_) {
    const std::size_t k = joints_[j].protocol->bus_frames(out.subspan(n));
    for (std::size_t i = n; i < n + k; ++i) out[i].bus = static_cast<std::uint8_t>(joints_[j].bus);
    n += k;
  }
  return n;
}

bool JointBusMap::all_operational() const noexcept {
  for (const Joint& j : joints_) {
    if (!j.feedback.received || !j.feedback.operational) return false;
  }
  return true;
}

JointFeedback JointBusMap::to_joint(std::size_t j, const DriveFeedback& d) const noexcept {
  const JointConfig& jc = config_.joints[j];
  JointFeedback f = joints_[j].feedback;
  const double sign = static_cast<double>(jc.direction);
  f.position_rad = sign * (d.position_rad - jc.zero_offset_rad) / jc.gear_ratio;
  f.velocity_rad_s = sign * d.velocity_rad_s / jc.gear_ratio;
  f.torque_Nm = sign * d.torque_Nm * jc.gear_ratio;
  f.has_velocity = d.has_velocity;
  f.has_status = d.has_status;
  f.temperature_C = d.temperature_C;
  f.has_rotor_temperature = d.has_rotor_temperature;
  f.rotor_temperature_C = d.rotor_temperature_C;
  f.error_code = d.error_code;
  f.has_bus_voltage = d.has_bus_voltage;
  f.bus_voltage_V = d.bus_voltage_V;
  f.status_word = d.status_word;
  f.operational = d.operational;
  f.fd = d.fd;
  return f;
}

double JointBusMap::drive_torque_Nm(std::size_t j, double joint_torque_Nm) const noexcept {
  const JointConfig& jc = config_.joints[j];
  return static_cast<double>(jc.direction) * joint_torque_Nm / jc.gear_ratio;
}

void JointBusMap::decode(const CanFrame& frame, std::uint64_t tick) noexcept {
  if (frame.bus >= bus_counters_.size()) {
    // No bus to charge it to: count on bus 0 so it is still seen.
    if (!bus_counters_.empty()) ++bus_counters_[0].bad_bus_index;
    return;
  }
  MapBusCounters& bus = bus_counters_[frame.bus];
  if (frame.error) {
    ++bus.error_frames;
    return;
  }
  for (const std::size_t candidate : joints_on_bus_[frame.bus]) {
    const FeedbackClaim claim = joints_[candidate].protocol->claim(frame);
    if (!claim.is_feedback) continue;
    if (!claim.drive_id) {
      ++bus.unattributed_wrong_length;
      return;
    }
    const std::uint16_t j = lookup(frame.bus, *claim.drive_id);
    if (j == kNoJoint) {
      ++bus.unexpected_drive_id;
      return;
    }
    Joint& joint = joints_[j];
    // The drive named must speak the protocol that recognised the frame.
    if (joint.protocol->name() != joints_[candidate].protocol->name()) {
      ++bus.unexpected_drive_id;
      return;
    }
    DriveFeedback drive;
    const FeedbackStatus s = joint.protocol->decode_feedback(frame, drive);
    if (s != FeedbackStatus::kOk) {
      ++joint.counters.wrong_length;
      return;
    }
    const JointFeedback next = to_joint(j, drive);
    check_plausibility(j, next, tick);
    joint.drive = drive;
    joint.feedback = next;
    joint.feedback.received = true;
    joint.feedback.rx_tick = tick;
    joint.plausibility.rx_period = tick + skipped_deadlines_;
    joint.feedback.timestamp_ns = frame.timestamp_ns;
    ++joint.counters.replies;
    if (drive.error_code != 0) ++joint.counters.drive_faults;
    if (frame.fd) ++joint.counters.replies_fd;
    const JointFeedback& fb = joint.feedback;
    if (fb.has_status) joint.counters.max_temperature_C = std::max(joint.counters.max_temperature_C, fb.temperature_C);
    if (fb.has_rotor_temperature) {
      joint.counters.max_rotor_temperature_C = std::max(joint.counters.max_rotor_temperature_C, fb.rotor_temperature_C);
    }
    const double t_max = config_.joints[j].max_temperature_C;
    if (t_max > 0.0 && fb.has_status && hottest_C(fb) > t_max) ++joint.counters.over_temperature;
    return;
  }
  ++bus.unknown_id;
}

void JointBusMap::decode(std::span<const CanFrame> frames, std::uint64_t tick) noexcept {
  for (const CanFrame& f : frames) decode(f, tick);
}

std::size_t JointBusMap::encode_torques(std::span<const double> torque_Nm, std::span<CanFrame> out) noexcept {
  if (torque_Nm.size() != joints_.size() || out.size() < frames_per_tick_) return 0;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    Joint& joint = joints_[j];
    const double tau = std::isfinite(torque_Nm[j]) ? drive_torque_Nm(j, torque_Nm[j]) : torque_Nm[j];
    const CommandStatus s = joint.protocol->encode_torque(tau, out[j]);
    out[j].bus = static_cast<std::uint8_t>(joint.bus);
    ++joint.counters.commands;
    if (s == CommandStatus::kClamped) ++joint.counters.commands_clamped;
    if (s == CommandStatus::kNonFinite) ++joint.counters.commands_nonfinite;
  }
  return append_bus_frames(out, joints_.size());
}

std::uint64_t JointBusMap::age_ticks(std::size_t j, std::uint64_t tick) const noexcept {
  const JointFeedback& f = joints_[j].feedback;
  if (!f.received) return kNeverReceived;
  return tick >= f.rx_tick ? tick - f.rx_tick : 0;
}

bool JointBusMap::fresh(std::size_t j, std::uint64_t tick) const noexcept {
  return age_ticks(j, tick) <= config_.stale_after_ticks;
}

bool JointBusMap::all_fresh(std::uint64_t tick) const noexcept {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!fresh(j, tick)) return false;
  }
  return true;
}

void JointBusMap::update_freshness(std::uint64_t tick) noexcept {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!fresh(j, tick)) ++joints_[j].counters.stale_ticks;
    // One reply per tick, and the replies of ticks that had none kept for
    // as long as the feedback is not stale: a drive (or the process standing
    // in for one) that fell behind by up to stale_after_ticks delivers its
    // backlog at once without an excess reply (an emulated machine stalls
    // the robot process for several ticks). A second reply to every command
    // is still one too many each tick: the credit is back at 1 after a
    // prompt reply.
    int& credit = joints_[j].plausibility.reply_credit;
    credit = credit < reply_credit_cap_ ? credit + 1 : reply_credit_cap_;
  }
}

void JointBusMap::check_plausibility(std::size_t j, const JointFeedback& next, std::uint64_t tick) noexcept {
  Joint& joint = joints_[j];
  bool flagged = false;
  if (joint.plausibility.reply_credit > 0) {
    --joint.plausibility.reply_credit;
  } else {
    ++joint.counters.excess_replies;
    flagged = true;
  }
  const JointFeedback& last = joint.feedback;
  if (last.received && last.has_velocity && next.has_velocity && tick >= last.rx_tick) {
    const JointConfig& c = config_.joints[j];
    const FeedbackResolution res = joint.protocol->feedback_resolution();
    const double gear = std::abs(c.gear_ratio);
    const std::uint64_t periods = tick + skipped_deadlines_ - joint.plausibility.rx_period;
    const double dt_s = static_cast<double>(periods + 1) / config_.tick_rate_hz;
    const double allowed = std::max(std::abs(last.velocity_rad_s), std::abs(next.velocity_rad_s)) * dt_s +
                           (2.0 * res.position_rad + res.velocity_rad_s * dt_s) / gear +
                           position_jump_tolerance_rad_;
    // Written so that a NaN position (never from a decoder, but cheap to
    // rule out) counts as a jump.
    if (!(std::abs(next.position_rad - last.position_rad) <= allowed)) {
      ++joint.counters.position_jumps;
      flagged = true;
    }
  }
  if (flagged) joint.plausibility.flagged_tick = tick;
}

std::size_t JointBusMap::enable_frames(std::span<CanFrame> out, std::uint64_t tick) const noexcept {
  std::size_t n = 0;
  for (const Joint& joint : joints_) {
    const DriveFeedback* last = joint.feedback.received ? &joint.drive : nullptr;
    const std::size_t k = joint.protocol->enable_frames(out.subspan(n), last, tick);
    for (std::size_t i = n; i < n + k; ++i) out[i].bus = static_cast<std::uint8_t>(joint.bus);
    n += k;
  }
  return append_bus_frames(out, n);
}

std::size_t JointBusMap::disable_frames(std::span<CanFrame> out) const noexcept {
  std::size_t n = 0;
  for (const Joint& joint : joints_) {
    const std::size_t k = joint.protocol->disable_frames(out.subspan(n));
    for (std::size_t i = n; i < n + k; ++i) out[i].bus = static_cast<std::uint8_t>(joint.bus);
    n += k;
  }
  return append_bus_frames(out, n);
}

bool JointBusMap::drive_status_fault(std::size_t joint) const noexcept {
  const JointFeedback& f = joints_[joint].feedback;
  const JointConfig& c = config_.joints[joint];
  if (!f.received || !f.has_status) return false;
  if (c.fault_on_drive_error && (f.error_code != 0 || !f.operational)) return true;
  return c.max_temperature_C > 0.0 && hottest_C(f) > c.max_temperature_C;
}

}  // namespace stiffrt::drivers
