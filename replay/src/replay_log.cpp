#include "stiffrt/replay/replay_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include "stiffrt/drivers/protocols/cia402/cia402_codec.hpp"
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"
#include "stiffrt/firmware_rt/safety/stop_sequence.hpp"  // kDisableRepeats

namespace stiffrt::firmware_rt {

using drivers::CanFrame;
using drivers::Direction;
using drivers::JointBusMap;
using drivers::JointMapConfig;

namespace {

// "socketcan:can0?fd=1" -> "can0"; other URIs have no device name.
std::string seconds_text(std::int64_t t_ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", static_cast<double>(t_ns) * 1e-9);
  return buf;
}

std::string uri_device(const std::string& uri) {
  const std::string prefix = "socketcan:";
  if (uri.rfind(prefix, 0) != 0) return {};
  const std::string rest = uri.substr(prefix.size());
  return rest.substr(0, rest.find('?'));
}

std::optional<std::size_t> joint_on_bus(const JointMapConfig& c, std::size_t bus, std::uint32_t drive_id,
                                        const char* protocol) {
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    const auto& jc = c.joints[j];
    if (jc.bus_index == bus && jc.drive_id == drive_id && jc.protocol == protocol) return j;
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::size_t> bus_of_interface(const JointMapConfig& config, const std::string& interface) {
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    if (config.buses[b].name == interface || uri_device(config.buses[b].uri) == interface) return b;
  }
  return std::nullopt;
}

bool feedback_joint(const CanFrame& frame, const JointBusMap& map, std::size_t& joint) {
  if (frame.error) return false;
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    if (map.config().joints[j].bus_index != frame.bus) continue;
    const auto claim = map.protocol(j).claim(frame);
    if (claim.is_feedback && claim.drive_id && *claim.drive_id == map.protocol(j).drive_id()) {
      joint = j;
      return true;
    }
  }
  return false;
}

TickedLog split_into_ticks(std::span<const drivers::LogRecord> records, const JointBusMap& map,
                           std::int64_t period_ns, const std::string& source) {
  if (period_ns <= 0) throw ReplayError(source + ": the loop period must be positive");
  TickedLog out;
  out.source = source;
  out.period_ns = period_ns;

  struct Classified {
    CanFrame frame;
    bool to_host;
    std::size_t line;
  };
  const auto at_line = [&](std::size_t line) {
    std::string out = source;
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
    }
    return out;
  };
  std::vector<Classified> frames;
  frames.reserve(records.size());
  std::string seen_interfaces;
  std::vector<std::optional<std::pair<std::int64_t, std::size_t>>> last_on_bus(map.config().buses.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const auto bus = bus_of_interface(map.config(), r.interface);
    if (!bus) {
      // Not replayed, so its clock does not matter (another interface of a
      // `candump any` capture may be stamped by another socket).
      ++out.frames_other_interfaces;
      if (seen_interfaces.find(" " + r.interface + " ") == std::string::npos) seen_interfaces += " " + r.interface + " ";
      continue;
    }
    // A log whose clock jumps back is not one run, and replaying it would
    // report its jumps as the loop's faults. A capture by another process
    // comes out of order by a little, even on one interface: the kernel
    // dates a frame when it enters a CPU's backlog and delivers each CPU's
    // backlog on its own (seen: vcan0 frames 5.8 ms out of order in the
    // 2-vCPU emulated guest; across interfaces, microseconds on a PC).
    // Frames up to kMaxLogReorderNs back are put in time order below; more
    // than that is refused.
    const std::size_t b = *bus;
    if (last_on_bus[b] && r.frame.timestamp_ns < last_on_bus[b]->first - kMaxLogReorderNs) {
      throw ReplayError(at_line(r.line) + ": timestamp " + seconds_text(r.frame.timestamp_ns) + " s on " + r.interface +
                        " goes backwards (line " + std::to_string(last_on_bus[b]->second) + " says " +
                        seconds_text(last_on_bus[b]->first) +
                        " s), more than " + std::to_string(kMaxLogReorderNs / 1'000'000) +
                        " ms back; expected a log in time order (one recorded run)");
    }
    if (!last_on_bus[b] || r.frame.timestamp_ns >= last_on_bus[b]->first) {
      last_on_bus[b] = std::make_pair(r.frame.timestamp_ns, r.line);
    }
    Classified c{r.frame, false, r.line};
    c.frame.bus = static_cast<std::uint8_t>(*bus);
    if (c.frame.error) {
      ++out.error_frames;
      c.to_host = true;
    } else if (r.direction != Direction::kUnknown) {
      c.to_host = r.direction == Direction::kRx;
    } else {
      for (std::size_t j = 0; j < map.joint_count() && !c.to_host; ++j) {
        if (map.config().joints[j].bus_index == *bus) c.to_host = map.protocol(j).claim(c.frame).is_feedback;
      }
    }
    frames.push_back(c);
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const Classified& a, const Classified& b) { return a.frame.timestamp_ns < b.frame.timestamp_ns; });
  out.frames = frames.size();
  if (frames.empty()) {
    std::string buses;
    for (const auto& b : map.config().buses) buses += " " + b.name + " (" + b.uri + ")";
    throw ReplayError(source + ": no frame is on a bus of the joint map; the log has interfaces" +
                      (seen_interfaces.empty() ? std::string(" none") : seen_interfaces) + "; the map has" + buses);
  }
  const auto first_tx = std::find_if(frames.begin(), frames.end(), [](const Classified& c) { return !c.to_host; });
  if (first_tx == frames.end()) {
    throw ReplayError(source + ": no host→drive frame: the ticks of the recorded loop cannot be found "
                               "(record with candump -x, or include the host's commands)");
  }
  out.t0_ns = first_tx->frame.timestamp_ns;

  // The ticks are the loop's iterations, as the runtime counts them. On an
  // overrun the runtime does not catch up: PeriodicSchedule serves the
  // latest deadline that has passed, late, and counts the ones before it as
  // missed; its tick counter goes up by one per iteration and dt stays one
  // period, and every timer of the loop (stale feedback, ramps, the fault
  // action) counts iterations. So the replay runs one tick per iteration the
  // loop ran, not one per period of wall time.
  //
  // An iteration is a burst of host→drive frames: a frame starts a new one
  // when its (bus, id) is already in the current one (every iteration sends
  // one frame per joint and bus frame). Not by time: a loop preempted in the
  // middle of its sends (seen in the emulated guest) dates the rest of its
  // burst a period or more after the first frame. The one iteration that sends
  // nothing is a loop latched in fault after its kDisableRepeats disable
  // ticks (TickAction::kNone): after such a run of disable-only bursts the
  // gap to the next burst counts in periods (silent iterations, on time).
  // Anywhere else a gap of m deadlines between two bursts means the loop
  // slept through m − 1 of them: the replay tells its clock so
  // (ReplayTickFrames::skipped_periods), and the replayed loop counts them
  // as missed deadlines the way the recorded one did.
  const auto periods_after_t0 = [&](std::int64_t t) {
    return static_cast<double>(t - out.t0_ns) / static_cast<double>(period_ns);
  };
  struct Burst {
    std::int64_t start_ns;
    std::int64_t tick;
    std::uint64_t skipped_periods;
    std::vector<std::size_t> frames;  // indices into `frames`
    bool disable_only;
  };
  std::vector<Burst> bursts;
  std::vector<std::pair<std::uint8_t, std::uint32_t>> in_current;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].to_host) continue;
    const CanFrame& f = frames[i].frame;
    // The ticks are stored densely: cap the span, so that one line appended
    // a day later is refused with its line instead of allocating millions of
    // ticks. A gap as such is legitimate (a loop latched in fault is silent
    // until its stop).
    if (periods_after_t0(f.timestamp_ns) > static_cast<double>(kMaxReplayTicks)) {
      throw ReplayError(at_line(frames[i].line) + ": this frame falls " +
                        std::to_string(static_cast<long long>(periods_after_t0(f.timestamp_ns))) +
                        " periods after the first host frame, beyond the replay's cap of " +
                        std::to_string(kMaxReplayTicks) + " ticks; expected a shorter recorded run");
    }
    const std::pair<std::uint8_t, std::uint32_t> key{f.bus, f.id};
    const bool repeats = std::find(in_current.begin(), in_current.end(), key) != in_current.end();
    if (bursts.empty() || repeats) {
      bursts.push_back({f.timestamp_ns, 0, 0, {}, true});
      in_current.clear();
    }
    in_current.push_back(key);
    bursts.back().frames.push_back(i);
    const HostFrameView v = describe_host_frame(f, map);
    if (v.kind != "sync") bursts.back().disable_only = bursts.back().disable_only && is_disable_frame(v);
  }
  // The deadline each iteration served, on the schedule's grid t0 + m·P: a
  // loop wakes on time or late, never early, so an iteration's first frame
  // is a little after its deadline (up to 1/4 period later than tick 0's
  // was), and the next iteration served a later deadline than this one (a
  // late wake-up followed by an on-time one is m, m + 1, however close).
  std::vector<std::int64_t> deadline(bursts.size());
  for (std::size_t b = bursts.size(); b-- > 0;) {
    const auto nominal = static_cast<std::int64_t>(std::floor(periods_after_t0(bursts[b].start_ns) + 0.25));
    deadline[b] = b + 1 < bursts.size() ? std::min(nominal, deadline[b + 1] - 1) : nominal;
  }
  int disable_run = 0;  // disable-only bursts in a row, up to the previous one
  for (std::size_t b = 1; b < bursts.size(); ++b) {
    disable_run = bursts[b - 1].disable_only ? disable_run + 1 : 0;
    const std::int64_t periods = deadline[b] - deadline[b - 1];
    if (disable_run >= kDisableRepeats) {
      bursts[b].tick = bursts[b - 1].tick + periods;
    } else {
      bursts[b].tick = bursts[b - 1].tick + 1;
      bursts[b].skipped_periods = static_cast<std::uint64_t>(periods - 1);
    }
  }
  out.ticks.resize(static_cast<std::size_t>(bursts.back().tick) + 1);
  for (const Burst& b : bursts) {
    ReplayTickFrames& t = out.ticks[static_cast<std::size_t>(b.tick)];
    t.start_ns = b.start_ns;
    t.skipped_periods = b.skipped_periods;
    out.deadlines_missed += b.skipped_periods;
    for (const std::size_t i : b.frames) t.from_host.push_back(frames[i].frame);
  }
  // Silent iterations are on time: one period after the one before.
  for (std::size_t k = 1; k < out.ticks.size(); ++k) {
    if (out.ticks[k].from_host.empty()) {
      out.ticks[k].start_ns = out.ticks[k - 1].start_ns + period_ns;
      ++out.silent_ticks;
    }
  }
  // Feedback: the loop drains its sockets when it wakes, so a drive→host
  // frame reaches the first iteration that starts at or after it. Starts
  // are non-decreasing by construction.
  std::vector<std::int64_t> start(out.ticks.size());
  for (std::size_t k = 0; k < start.size(); ++k) start[k] = out.ticks[k].start_ns;
  for (const auto& c : frames) {
    if (!c.to_host) continue;
    const auto it = std::lower_bound(start.begin(), start.end(), c.frame.timestamp_ns);
    if (it == start.end()) continue;  // after the last command: no iteration read it
    out.ticks[static_cast<std::size_t>(it - start.begin())].to_host.push_back(c.frame);
  }
  return out;
}

bool is_disable_frame(const HostFrameView& v) {
  if (v.kind == "exit_motor_mode") return true;
  // CiA 402: a controlword that leaves operation enabled (disable voltage, shutdown, quick stop).
  if (v.kind == "rpdo1") {
    for (const auto& f : v.fields) {
      if (f.name == "controlword") return f.value == 0x0000 || f.value == 0x0006 || f.value == 0x0002;
    }
  }
  return false;
}

HostFrameView describe_host_frame(const CanFrame& f, const JointBusMap& map) {
  using namespace drivers;
  HostFrameView v;
  v.kind = "unknown";
  if (f.error || f.rtr || f.fd) return v;
  const JointMapConfig& c = map.config();
  if (!f.extended && f.id >= 1 && f.id <= 0x7F) {
    if (const auto j = joint_on_bus(c, f.bus, f.id, "mit")) {
      v.joint = j;
      if (const auto special = MitCodec::special_kind(f)) {
        v.kind = *special == MitSpecial::kEnterMotorMode ? "enter_motor_mode"
                 : *special == MitSpecial::kExitMotorMode ? "exit_motor_mode"
                                                           : "set_zero";
        return v;
      }
      MitCommand cmd;
      const JointConfig& jc = c.joints[*j];
      if (MitCodec::decode_command(f, jc.ranges, cmd) != DecodeStatus::kOk) return v;
      // The map's own drive -> joint conversion (direction, offset, gear).
      DriveFeedback as_drive;
      as_drive.position_rad = cmd.position_rad;
      as_drive.velocity_rad_s = cmd.velocity_rad_s;
      as_drive.torque_Nm = cmd.torque_Nm;
      const drivers::JointFeedback joint = map.to_joint(*j, as_drive);
      const double g2 = jc.gear_ratio * jc.gear_ratio;
      v.kind = "torque";
      v.fields = {{"torque_Nm", joint.torque_Nm},
                  {"position_rad", joint.position_rad},
                  {"velocity_rad_s", joint.velocity_rad_s},
                  {"kp_Nm_per_rad", cmd.kp_Nm_per_rad * g2},
                  {"kd_Nm_s_per_rad", cmd.kd_Nm_s_per_rad * g2}};
      v.torque_Nm = joint.torque_Nm;
      v.torque_resolution_Nm = (jc.ranges.torque_max_Nm - jc.ranges.torque_min_Nm) / 4095.0 * jc.gear_ratio;
      return v;
    }
  }
  if (!f.extended && f.id == kCanopenSyncId) {
    v.kind = "sync";
    return v;
  }
  if (!f.extended && f.id == kCanopenNmtId && f.len == 2) {
    v.kind = "nmt";
    if (const auto j = joint_on_bus(c, f.bus, f.data[1], "cia402")) v.joint = j;
    v.fields = {{"nmt_command", static_cast<double>(f.data[0])}};
    return v;
  }
  if (!f.extended && f.id > kCanopenRpdo1Base && f.id <= kCanopenRpdo1Base + 0x7F && f.len == 4) {
    if (const auto j = joint_on_bus(c, f.bus, f.id - kCanopenRpdo1Base, "cia402")) {
      const JointConfig& jc = c.joints[*j];
      const auto controlword = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      const auto permille = static_cast<std::int16_t>(f.data[2] | (f.data[3] << 8));
      DriveFeedback as_drive;
      as_drive.torque_Nm = permille * jc.cia402.rated_torque_Nm / 1000.0;
      v.joint = j;
      v.kind = "rpdo1";
      v.torque_Nm = map.to_joint(*j, as_drive).torque_Nm;
      v.torque_resolution_Nm = jc.cia402.rated_torque_Nm / 1000.0 * jc.gear_ratio;
      v.fields = {{"torque_Nm", *v.torque_Nm}, {"controlword", static_cast<double>(controlword)}};
    }
  }
  return v;
}

}  // namespace stiffrt::firmware_rt
