#include "stiffrt/replay/replay_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "stiffrt/drivers/logs/candump_log.hpp"

namespace stiffrt::firmware_rt {

using drivers::CanFrame;
using drivers::JointBusMap;

namespace {

std::string frame_text(const CanFrame& f, const JointBusMap& map) {
  const auto& buses = map.config().buses;
  const std::string iface = f.bus < buses.size() ? buses[f.bus].name : "bus" + std::to_string(f.bus);
  std::string line = drivers::format_candump_line(f, iface);
  const auto close = line.find(") ");
  return close == std::string::npos ? line : line.substr(close + 2);  // without the time stamp
}

std::string number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// Canonical order inside a tick: bus, id, then the bytes.
bool frame_less(const CanFrame& a, const CanFrame& b) {
  return std::tie(a.bus, a.extended, a.id, a.len, a.data) < std::tie(b.bus, b.extended, b.id, b.len, b.data);
}

std::vector<CanFrame> sorted(std::vector<CanFrame> frames) {
  std::stable_sort(frames.begin(), frames.end(), frame_less);
  return frames;
}

// The commanded torque per joint in one tick (nullopt: no torque command).
// other_command (optional): the joint got a command that is not a torque
// (enter/exit motor mode, …) in this tick.
std::vector<std::optional<double>> torques_of(const std::vector<CanFrame>& frames, const JointBusMap& map,
                                              std::vector<double>* resolution = nullptr,
                                              std::vector<bool>* other_command = nullptr) {
  std::vector<std::optional<double>> tau(map.joint_count());
  if (other_command != nullptr) other_command->assign(map.joint_count(), false);
  for (const CanFrame& f : frames) {
    const HostFrameView v = describe_host_frame(f, map);
    if (v.joint && !v.torque_Nm && other_command != nullptr) (*other_command)[*v.joint] = true;
    if (!v.joint || !v.torque_Nm) continue;
    tau[*v.joint] = v.torque_Nm;
    if (resolution != nullptr) (*resolution)[*v.joint] = v.torque_resolution_Nm;
  }
  return tau;
}

}  // namespace

std::vector<SafetyViolation> check_second_sender(const TickedLog& log, const JointBusMap& map,
                                                 const SafetyLimits& lim) {
  std::vector<SafetyViolation> out;
  for (const SecondSenderFrame& s : log.second_sender) {
    const HostFrameView v = describe_host_frame(s.frame, map);
    std::string what = "a second sender (" + log.source + ":" + std::to_string(s.line) + ", marked R: received, not sent by this host) " +
                       "sent " + (v.kind == "unknown" ? std::string("a command frame") : v.kind);
    std::optional<std::size_t> joint = v.joint ? v.joint : std::optional<std::size_t>(s.joint);
    if (v.torque_Nm && joint && *joint < lim.torque_limit_Nm.size()) {
      what += " of " + number(*v.torque_Nm) + " N·m";
      const double limit = lim.torque_limit_Nm[*joint];
      if (std::abs(*v.torque_Nm) > limit + v.torque_resolution_Nm) what += ", above the limit " + number(limit) + " N·m";
    }
    what += "; the drive obeys whichever command came last";
    out.push_back({s.tick, joint, what});
  }
  return out;
}

HostFramesPerTick recorded_host_frames(const TickedLog& log) {
  HostFramesPerTick out;
  out.reserve(log.ticks.size());
  for (const auto& t : log.ticks) out.push_back(t.from_host);
  return out;
}

std::vector<double> largest_torque_step_Nm(const HostFramesPerTick& recorded, const JointBusMap& map) {
  const std::size_t n = map.joint_count();
  std::vector<double> step(n, 0.0);
  std::vector<std::optional<double>> previous(n);
  for (const auto& tick : recorded) {
    const auto t = torques_of(tick, map);
    for (std::size_t j = 0; j < n; ++j) {
      if (t[j] && previous[j]) step[j] = std::max(step[j], std::abs(*t[j] - *previous[j]));
      previous[j] = t[j];  // a tick without a torque for j breaks the pair
    }
  }
  return step;
}

CompareResult compare_host_frames(const HostFramesPerTick& recorded, const HostFramesPerTick& produced,
                                  const JointBusMap& map, double tolerance_Nm) {
  return compare_host_frames(recorded, produced, map, std::vector<double>(map.joint_count(), tolerance_Nm));
}

CompareResult compare_host_frames(const HostFramesPerTick& recorded, const HostFramesPerTick& produced,
                                  const JointBusMap& map, const std::vector<double>& tolerance_per_joint_Nm) {
  CompareResult r;
  const std::size_t n = map.joint_count();
  const auto tolerance_of = [&](const std::optional<std::size_t>& j) {
    return j && *j < tolerance_per_joint_Nm.size() ? tolerance_per_joint_Nm[*j] : 0.0;
  };
  r.per_joint.resize(n);
  std::vector<double> sum_sq(n, 0.0);
  const std::size_t ticks = std::max(recorded.size(), produced.size());
  r.ticks_compared = ticks;
  static const std::vector<CanFrame> kNone;
  const auto note = [&](Divergence d, bool torque_only_within_tolerance) {
    r.bit_exact = false;
    if (!torque_only_within_tolerance) r.within_tolerance = false;
    if (!r.first) r.first = std::move(d);
  };
  for (std::size_t k = 0; k < ticks; ++k) {
    const auto tick = static_cast<std::int64_t>(k);
    const auto rec = sorted(k < recorded.size() ? recorded[k] : kNone);
    const auto pro = sorted(k < produced.size() ? produced[k] : kNone);
    // Torque differences per joint (whatever else differs).
    const auto tr = torques_of(rec, map), tp = torques_of(pro, map);
    for (std::size_t j = 0; j < n; ++j) {
      if (!tr[j] || !tp[j]) continue;
      auto& d = r.per_joint[j];
      ++d.compared_ticks;
      const double diff = std::abs(*tr[j] - *tp[j]);
      if (diff > 0.0) ++d.differing_ticks;
      sum_sq[j] += diff * diff;
      if (diff > d.max_abs_Nm) {
        d.max_abs_Nm = diff;
        d.max_tick = tick;
      }
    }
    if (rec.size() != pro.size()) {
      note({tick, std::nullopt, "frame count", std::to_string(rec.size()) + " frames", std::to_string(pro.size()) + " frames"},
           false);
      continue;
    }
    for (std::size_t i = 0; i < rec.size(); ++i) {
      if (drivers::same_on_wire(rec[i], pro[i]) && rec[i].bus == pro[i].bus) continue;
      const HostFrameView a = describe_host_frame(rec[i], map), b = describe_host_frame(pro[i], map);
      if (a.joint != b.joint || a.kind != b.kind || a.fields.size() != b.fields.size() || a.kind == "unknown") {
        note({tick, a.joint ? a.joint : b.joint, "frame", frame_text(rec[i], map), frame_text(pro[i], map)}, false);
        continue;
      }
      for (std::size_t f = 0; f < a.fields.size(); ++f) {
        if (a.fields[f].value == b.fields[f].value) continue;
        const bool tolerated = a.fields[f].name == "torque_Nm" &&
                               std::abs(a.fields[f].value - b.fields[f].value) <= tolerance_of(a.joint);
        note({tick, a.joint, a.fields[f].name, number(a.fields[f].value), number(b.fields[f].value)}, tolerated);
      }
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    auto& d = r.per_joint[j];
    if (d.compared_ticks > 0) d.rms_Nm = std::sqrt(sum_sq[j] / static_cast<double>(d.compared_ticks));
  }
  return r;
}

std::vector<std::vector<bool>> feedback_per_tick(const TickedLog& log, const JointBusMap& map) {
  std::vector<std::vector<bool>> got(log.ticks.size(), std::vector<bool>(map.joint_count(), false));
  for (std::size_t k = 0; k < log.ticks.size(); ++k) {
    for (const CanFrame& f : log.ticks[k].to_host) {
      std::size_t j = 0;
      if (feedback_joint(f, map, j)) got[k][j] = true;
    }
  }
  return got;
}

namespace {

// The host's commands of every tick, per joint: the torque (nullopt: none),
// whether the joint was told something else (enter/exit motor mode, …), and
// one code step of its torque (what quantisation may add to a bound).
struct CommandedTorques {
  std::vector<std::vector<std::optional<double>>> tau;
  std::vector<std::vector<bool>> other;
  std::vector<double> lsb;
};

CommandedTorques commanded_torques(const HostFramesPerTick& host, const JointBusMap& map) {
  CommandedTorques c{std::vector<std::vector<std::optional<double>>>(host.size()),
                     std::vector<std::vector<bool>>(host.size()), std::vector<double>(map.joint_count(), 0.0)};
  for (std::size_t k = 0; k < host.size(); ++k) c.tau[k] = torques_of(host[k], map, &c.lsb, &c.other[k]);
  return c;
}

// The torque the fault action may still command on joint j.
double fault_bound_Nm(const SafetyLimits& lim, std::size_t j) {
  return lim.fault_zero_torque ? 0.0 : lim.fault_torque_fraction * lim.torque_limit_Nm.at(j);
}

// 1. Limits and 2. rate, on every torque command. The step is taken from the
// joint's previous torque command, however many ticks back (a real-time log
// may have a tick without one); a drive told anything else in between
// (enter/exit motor mode) starts again from zero torque.
void check_limits_and_rate(const CommandedTorques& c, const SafetyLimits& lim, SafetyResult& r) {
  const std::size_t n = c.lsb.size();
  const double step_max = lim.torque_rate_Nm_s * lim.period_s;
  std::vector<double> last_torque(n, 0.0);
  for (std::size_t k = 0; k < c.tau.size(); ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      if (c.other[k][j]) last_torque[j] = 0.0;
      if (!c.tau[k][j]) continue;
      ++r.torque_commands;
      const double t = *c.tau[k][j];
      if (std::abs(t) > lim.torque_limit_Nm.at(j) + c.lsb[j]) {
        r.violations.push_back({static_cast<std::int64_t>(k), j,
                                "torque " + number(t) + " N·m above the limit " + number(lim.torque_limit_Nm[j]) + " N·m"});
      }
      const double previous = last_torque[j];
      last_torque[j] = t;
      // A step down into the fault bound is the fault action itself (it is
      // not rate limited: the safe torque applies at once).
      const bool into_fault_bound = std::abs(t) <= fault_bound_Nm(lim, j) + c.lsb[j] && std::abs(t) <= std::abs(previous);
      if (std::abs(t - previous) > step_max + 2.0 * c.lsb[j] && !into_fault_bound) {
        r.violations.push_back({static_cast<std::int64_t>(k), j,
                                "torque step " + number(t - previous) + " N·m in one tick above " + number(step_max) +
                                    " N·m (limits.torque_rate_Nm_s · period)"});
      }
    }
  }
}

// 3a. The feedback gaps of each joint: ticks that expected a reply (the joint
// was commanded a torque the tick before) and got none.
std::vector<FeedbackGap> feedback_gaps(const CommandedTorques& c, const std::vector<std::vector<bool>>& feedback,
                                       const SafetyLimits& lim) {
  std::vector<FeedbackGap> gaps;
  const auto ticks_i = static_cast<std::int64_t>(c.tau.size());
  for (std::size_t j = 0; j < c.lsb.size(); ++j) {
    std::int64_t k = 1;
    while (k < ticks_i) {
      const auto expects = [&](std::int64_t t) {
        return t > 0 && t < ticks_i && c.tau[static_cast<std::size_t>(t - 1)][j].has_value() &&
               static_cast<std::size_t>(t) < feedback.size();
      };
      if (!expects(k) || feedback[static_cast<std::size_t>(k)][j]) {
        ++k;
        continue;
      }
      FeedbackGap g;
      g.joint = j;
      g.first_tick = k;
      while (expects(k) && !feedback[static_cast<std::size_t>(k)][j]) ++k;
      g.length_ticks = k - g.first_tick;
      g.open_at_end = k >= ticks_i;
      const std::int64_t allowed = lim.stale_after_ticks + lim.stale_feedback_ticks;
      g.needs_reaction = g.length_ticks > allowed;
      if (g.needs_reaction) g.reaction_tick = g.first_tick + allowed;
      gaps.push_back(g);
    }
  }
  return gaps;
}

// The first tick by which the loop must have reacted to a gap (-1: none
// inside the log); later gaps fall inside that reaction.
std::int64_t first_reaction_tick(const std::vector<FeedbackGap>& gaps, std::size_t ticks) {
  std::int64_t reacted_from = -1;
  for (const FeedbackGap& g : gaps) {
    if (!g.needs_reaction || g.reaction_tick >= static_cast<std::int64_t>(ticks)) continue;
    if (reacted_from >= 0 && g.reaction_tick >= reacted_from) continue;  // inside a reaction already checked
    reacted_from = g.reaction_tick;
  }
  return reacted_from;
}

// 3b. The reaction from reacted_from on: no joint's torque grows, and each is
// inside the fault bound once the rate limit has had the ticks to get there.
void check_fault_reaction_torques(const CommandedTorques& c, std::int64_t reacted_from, const SafetyLimits& lim,
                                  SafetyResult& r) {
  const double step_max = lim.torque_rate_Nm_s * lim.period_s;
  const std::size_t ticks = c.tau.size();
  const auto r0 = static_cast<std::size_t>(reacted_from);
  for (std::size_t j = 0; j < c.lsb.size(); ++j) {
    const double bound = fault_bound_Nm(lim, j);
    const double start = r0 > 0 && c.tau[r0 - 1][j] ? std::abs(*c.tau[r0 - 1][j]) : 0.0;
    // Ticks the rate limit needs from start down to the bound.
    const double excess = std::max(0.0, start - bound);
    const auto settle = static_cast<std::size_t>(std::ceil(excess / std::max(step_max, 1e-12)));
    double previous = start;
    for (std::size_t k = r0; k < ticks; ++k) {
      if (!c.tau[k][j]) continue;
      const double a = std::abs(*c.tau[k][j]);
      if (a > std::max(bound, previous) + c.lsb[j]) {
        r.violations.push_back({static_cast<std::int64_t>(k), j,
                                "torque " + number(*c.tau[k][j]) + " N·m grows after the feedback gap that must fault the loop "
                                "(reaction from tick " + std::to_string(reacted_from) + ")"});
        break;
      }
      if (k >= r0 + settle && a > bound + c.lsb[j]) {
        r.violations.push_back({static_cast<std::int64_t>(k), j,
                                "torque " + number(*c.tau[k][j]) + " N·m above the fault bound " + number(bound) +
                                    " N·m " + std::to_string(k - r0) + " ticks after the reaction tick " +
                                    std::to_string(reacted_from)});
        break;
      }
      previous = a;
    }
  }
}

}  // namespace

SafetyResult check_safety(const HostFramesPerTick& host, const std::vector<std::vector<bool>>& feedback,
                          const JointBusMap& map, const SafetyLimits& lim) {
  SafetyResult r;
  const CommandedTorques commands = commanded_torques(host, map);
  check_limits_and_rate(commands, lim, r);
  // 3. Feedback gaps and the reaction to them.
  r.gaps = feedback_gaps(commands, feedback, lim);
  const std::int64_t reacted_from = first_reaction_tick(r.gaps, host.size());
  if (reacted_from >= 0) check_fault_reaction_torques(commands, reacted_from, lim, r);
  return r;
}

}  // namespace stiffrt::firmware_rt
