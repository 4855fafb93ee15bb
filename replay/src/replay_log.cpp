#include "stiffrt/replay/replay_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include "stiffrt/firmware_rt/safety/stop_sequence.hpp"  // kDisableRepeats
#include "stiffrt/drivers/logs/command_senders.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"

namespace stiffrt::firmware_rt {

using drivers::CanFrame;
using drivers::Direction;
using drivers::JointBusMap;
using drivers::JointMapConfig;

namespace {

std::string seconds_text(std::int64_t t_ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", static_cast<double>(t_ns) * 1e-9);
  return buf;
}

// "socketcan:can0?fd=1" -> "can0"; other URIs have no device name.
std::string uri_device(const std::string& uri) {
  const std::string prefix = "socketcan:";
  if (uri.rfind(prefix, 0) != 0) return {};
  const std::string rest = uri.substr(prefix.size());
  return rest.substr(0, rest.find('?'));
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

namespace {

// "LOG:LINE" (just LOG for a record without a line number).
std::string at_line(const std::string& source, std::size_t line) {
  std::string out = source;
  if (line > 0) {
    out += ':';
    out += std::to_string(line);
  }
  return out;
}

// A frame on a bus of the joint map, its direction decided.
struct Classified {
  CanFrame frame;
  bool to_host;
  std::size_t line;
};

// The log read once through: the loop's frames in time order, the second
// sender's commands kept apart, and the interfaces not in the map (named in
// the error when nothing is on the map's buses).
struct ClassifiedLog {
  std::vector<Classified> frames;
  std::vector<SecondSenderFrame> second;
  std::string seen_interfaces;
};

// Commands from a second sender: by the marks of the whole log first (whether
// a log marks its own commands T is only known after reading all of it).
struct SecondSenderMarks {
  std::vector<bool> from_second_sender;
  std::vector<std::size_t> joint;
};

SecondSenderMarks mark_second_sender(std::span<const drivers::LogRecord> records,
                                     const std::vector<std::optional<std::size_t>>& record_bus, const JointBusMap& map,
                                     const drivers::CommandIds& command_ids) {
  SecondSenderMarks marks{std::vector<bool>(records.size(), false), std::vector<std::size_t>(records.size(), 0)};
  for (const auto& c : drivers::second_sender_commands(records, record_bus, map, command_ids)) {
    marks.from_second_sender[c.record] = true;
    marks.joint[c.record] = c.joint;
  }
  return marks;
}

// A log whose clock jumps back is not one run, and replaying it would report
// its jumps as the loop's faults. A capture by another process comes out of
// order by a little, even on one interface: the kernel dates a frame when it
// enters a CPU's backlog and delivers each CPU's backlog on its own (seen:
// vcan0 frames 5.8 ms out of order in the 2-vCPU emulated guest; across
// interfaces, microseconds on a PC). Frames up to kMaxLogReorderNs back are
// put in time order later; more than that is refused here.
// last_on_bus: the latest (timestamp, line) seen on the bus so far.
void check_clock_order(const drivers::LogRecord& r, std::optional<std::pair<std::int64_t, std::size_t>>& last_on_bus,
                       const std::string& source) {
  if (last_on_bus && r.frame.timestamp_ns < last_on_bus->first - kMaxLogReorderNs) {
    throw ReplayError(at_line(source, r.line) + ": timestamp " + seconds_text(r.frame.timestamp_ns) + " s on " +
                      r.interface + " goes backwards (line " + std::to_string(last_on_bus->second) + " says " +
                      seconds_text(last_on_bus->first) + " s), more than " +
                      std::to_string(kMaxLogReorderNs / 1'000'000) +
                      " ms back; expected a log in time order (one recorded run)");
  }
  if (!last_on_bus || r.frame.timestamp_ns >= last_on_bus->first) {
    last_on_bus = std::make_pair(r.frame.timestamp_ns, r.line);
  }
}

// A Damiao register request (on 0x7FF) or a register reply from a Damiao
// joint's reply id: the start-up verification's traffic (or a set-up tool's),
// never a tick of the loop. A capture by another process has it before the
// loop's first tick (the loop's own record starts after it); fed as ticks,
// the first iterations did not line up.
bool is_damiao_register_frame(const CanFrame& frame, std::size_t bus, const JointBusMap& map) {
  if (frame.extended || frame.rtr || frame.error || frame.len != 8) return false;
  drivers::damiao::RegisterFrame reg;
  if (!drivers::damiao::DamiaoCodec::decode_register(frame, reg)) return false;
  for (std::size_t j = 0; j < map.joint_count(); ++j) {
    const drivers::JointConfig& jc = map.config().joints[j];
    if (jc.bus_index != bus || jc.protocol != "damiao") continue;
    if (frame.id == drivers::damiao::kRegisterCanId) return true;
    if (frame.id == jc.reply_id && reg.esc_id == jc.drive_id) return true;
  }
  return false;
}

// Direction by protocol first (header comment): feedback a protocol of the bus
// claims and error frames go to the host, a frame on a command id from it,
// anything else follows its mark.
bool goes_to_host(const CanFrame& frame, Direction mark, std::size_t bus, const JointBusMap& map,
                  const drivers::CommandIds& command_ids) {
  bool feedback = false;
  for (std::size_t j = 0; j < map.joint_count() && !feedback && !frame.error; ++j) {
    if (map.config().joints[j].bus_index == bus) feedback = map.protocol(j).claim(frame).is_feedback;
  }
  if (frame.error || feedback) return true;
  if (command_ids.is_command(bus, frame)) return false;  // a command, whatever its mark: it is checked as one
  return mark == Direction::kRx;
}

// Every record on a bus of the map, classified and put in time order; counts
// the ones on other interfaces and the error frames into `out`.
ClassifiedLog classify_records(std::span<const drivers::LogRecord> records, const JointBusMap& map,
                               const std::string& source, TickedLog& out) {
  ClassifiedLog log;
  log.frames.reserve(records.size());
  std::vector<std::optional<std::size_t>> record_bus(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) record_bus[i] = bus_of_interface(map.config(), records[i].interface);
  const drivers::CommandIds command_ids(map);
  const SecondSenderMarks marks = mark_second_sender(records, record_bus, map, command_ids);
  std::vector<std::optional<std::pair<std::int64_t, std::size_t>>> last_on_bus(map.config().buses.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const auto& bus = record_bus[i];
    if (!bus) {
      // Not replayed, so its clock does not matter (another interface of a
      // `candump any` capture may be stamped by another socket).
      ++out.frames_other_interfaces;
      if (log.seen_interfaces.find(" " + r.interface + " ") == std::string::npos) {
        log.seen_interfaces += " " + r.interface + " ";
      }
      continue;
    }
    check_clock_order(r, last_on_bus[*bus], source);
    Classified c{r.frame, false, r.line};
    c.frame.bus = static_cast<std::uint8_t>(*bus);
    if (marks.from_second_sender[i]) {
      log.second.push_back({c.frame, r.line, marks.joint[i], 0});
      continue;
    }
    if (c.frame.error) ++out.error_frames;
    if (is_damiao_register_frame(c.frame, *bus, map)) {
      ++out.register_frames;
      continue;
    }
    c.to_host = goes_to_host(c.frame, r.direction, *bus, map, command_ids);
    log.frames.push_back(c);
  }
  std::stable_sort(log.frames.begin(), log.frames.end(),
                   [](const Classified& a, const Classified& b) { return a.frame.timestamp_ns < b.frame.timestamp_ns; });
  return log;
}

// t0, the first host→drive frame; refuses a log with no frame on the map's
// buses or none from the host (without it the ticks cannot be found).
std::int64_t first_host_frame_ns(const ClassifiedLog& log, const JointBusMap& map, const std::string& source) {
  if (log.frames.empty()) {
    std::string buses;
    for (const auto& b : map.config().buses) buses += " " + b.name + " (" + b.uri + ")";
    throw ReplayError(source + ": no frame is on a bus of the joint map; the log has interfaces" +
                      (log.seen_interfaces.empty() ? std::string(" none") : log.seen_interfaces) + "; the map has" +
                      buses);
  }
  const auto first_tx =
      std::find_if(log.frames.begin(), log.frames.end(), [](const Classified& c) { return !c.to_host; });
  if (first_tx == log.frames.end()) {
    throw ReplayError(source + ": no host→drive frame: the ticks of the recorded loop cannot be found "
                               "(record with candump -x, or include the host's commands)");
  }
  return first_tx->frame.timestamp_ns;
}

double periods_after(std::int64_t t_ns, std::int64_t t0_ns, std::int64_t period_ns) {
  return static_cast<double>(t_ns - t0_ns) / static_cast<double>(period_ns);
}

// One iteration of the recorded loop: its host→drive frames.
struct Burst {
  std::int64_t start_ns;
  std::int64_t tick;
  std::uint64_t skipped_periods;
  std::vector<std::size_t> frames;  // indices into ClassifiedLog::frames
  bool disable_only;
};

// The ticks are the loop's iterations, as the runtime counts them. On an
// overrun the runtime does not catch up: PeriodicSchedule serves the latest
// deadline that has passed, late, and counts the ones before it as missed;
// its tick counter goes up by one per iteration and dt stays one period, and
// every timer of the loop (stale feedback, ramps, the fault action) counts
// iterations. So the replay runs one tick per iteration the loop ran, not one
// per period of wall time.
//
// An iteration is a burst of host→drive frames: a frame starts a new one when
// its (bus, id) is already in the current one (every iteration sends one
// frame per joint and bus frame). Not by time: a loop preempted in the middle
// of its sends (seen in the emulated guest) dates the rest of its burst a
// period or more after the first frame.
std::vector<Burst> group_into_bursts(const std::vector<Classified>& frames, const JointBusMap& map,
                                     std::int64_t t0_ns, std::int64_t period_ns, const std::string& source) {
  std::vector<Burst> bursts;
  std::vector<std::pair<std::uint8_t, std::uint32_t>> in_current;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].to_host) continue;
    const CanFrame& f = frames[i].frame;
    // The ticks are stored densely: cap the span, so that one line appended
    // a day later is refused with its line instead of allocating millions of
    // ticks. A gap as such is legitimate (a loop latched in fault is silent
    // until its stop).
    const double periods = periods_after(f.timestamp_ns, t0_ns, period_ns);
    if (periods > static_cast<double>(kMaxReplayTicks)) {
      throw ReplayError(at_line(source, frames[i].line) + ": this frame falls " +
                        std::to_string(static_cast<long long>(periods)) +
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
  return bursts;
}

// Tick numbers and skipped periods of the bursts. The one iteration that
// sends nothing is a loop latched in fault after its kDisableRepeats disable
// ticks (TickAction::kNone): after such a run of disable-only bursts the gap
// to the next burst counts in periods (silent iterations, on time). Anywhere
// else a gap of m deadlines between two bursts means the loop slept through
// m − 1 of them: the replay tells its clock so (ReplayTickFrames::
// skipped_periods), and the replayed loop counts them as missed deadlines the
// way the recorded one did.
void number_bursts(std::vector<Burst>& bursts, std::int64_t t0_ns, std::int64_t period_ns) {
  // The deadline each iteration served, on the schedule's grid t0 + m·P: a
  // loop wakes on time or late, never early, so an iteration's first frame
  // is a little after its deadline (up to 1/4 period later than tick 0's
  // was), and the next iteration served a later deadline than this one (a
  // late wake-up followed by an on-time one is m, m + 1, however close).
  std::vector<std::int64_t> deadline(bursts.size());
  for (std::size_t b = bursts.size(); b-- > 0;) {
    const auto nominal =
        static_cast<std::int64_t>(std::floor(periods_after(bursts[b].start_ns, t0_ns, period_ns) + 0.25));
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
}

// The dense ticks from the numbered bursts: host frames, starts, missed
// deadlines; silent iterations are on time, one period after the one before.
void fill_ticks(const std::vector<Burst>& bursts, const std::vector<Classified>& frames, TickedLog& out) {
  out.ticks.resize(static_cast<std::size_t>(bursts.back().tick) + 1);
  for (const Burst& b : bursts) {
    ReplayTickFrames& t = out.ticks[static_cast<std::size_t>(b.tick)];
    t.start_ns = b.start_ns;
    t.skipped_periods = b.skipped_periods;
    out.deadlines_missed += b.skipped_periods;
    for (const std::size_t i : b.frames) t.from_host.push_back(frames[i].frame);
  }
  for (std::size_t k = 1; k < out.ticks.size(); ++k) {
    if (out.ticks[k].from_host.empty()) {
      out.ticks[k].start_ns = out.ticks[k - 1].start_ns + out.period_ns;
      ++out.silent_ticks;
    }
  }
}

// Feedback: the loop drains its sockets when it wakes, so a drive→host frame
// reaches the first iteration that starts at or after it. `start` (the ticks'
// starts) is non-decreasing by construction.
void deliver_feedback(const std::vector<Classified>& frames, const std::vector<std::int64_t>& start, TickedLog& out) {
  for (const auto& c : frames) {
    if (!c.to_host) continue;
    const auto it = std::lower_bound(start.begin(), start.end(), c.frame.timestamp_ns);
    if (it == start.end()) continue;  // after the last command: no iteration read it
    out.ticks[static_cast<std::size_t>(it - start.begin())].to_host.push_back(c.frame);
  }
}

// A second sender's command falls in the iteration that started last before it.
std::vector<SecondSenderFrame> place_second_sender(std::vector<SecondSenderFrame> second,
                                                   const std::vector<std::int64_t>& start) {
  std::stable_sort(second.begin(), second.end(), [](const SecondSenderFrame& a, const SecondSenderFrame& b) {
    return a.frame.timestamp_ns < b.frame.timestamp_ns;
  });
  for (SecondSenderFrame& f : second) {
    const auto it = std::upper_bound(start.begin(), start.end(), f.frame.timestamp_ns);
    f.tick = it == start.begin() ? 0 : static_cast<std::int64_t>(it - start.begin()) - 1;
  }
  return second;
}

}  // namespace

TickedLog split_into_ticks(std::span<const drivers::LogRecord> records, const JointBusMap& map,
                           std::int64_t period_ns, const std::string& source) {
  if (period_ns <= 0) throw ReplayError(source + ": the loop period must be positive");
  TickedLog out;
  out.source = source;
  out.period_ns = period_ns;
  ClassifiedLog log = classify_records(records, map, source, out);
  out.frames = log.frames.size();
  out.t0_ns = first_host_frame_ns(log, map, source);
  std::vector<Burst> bursts = group_into_bursts(log.frames, map, out.t0_ns, period_ns, source);
  number_bursts(bursts, out.t0_ns, period_ns);
  fill_ticks(bursts, log.frames, out);
  std::vector<std::int64_t> start(out.ticks.size());
  for (std::size_t k = 0; k < start.size(); ++k) start[k] = out.ticks[k].start_ns;
  deliver_feedback(log.frames, start, out);
  out.second_sender = place_second_sender(std::move(log.second), start);
  return out;
}

}  // namespace stiffrt::firmware_rt
