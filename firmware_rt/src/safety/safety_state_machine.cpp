#include "stiffrt/firmware_rt/safety/safety_state_machine.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>

namespace stiffrt::firmware_rt {

const char* to_string(Mode mode) noexcept {
  switch (mode) {
    case Mode::kBoot: return "boot";
    case Mode::kConnect: return "connect";
    case Mode::kHold: return "hold";
    case Mode::kActive: return "active";
    case Mode::kFault: return "fault";
    case Mode::kShutdown: return "shutdown";
  }
  return "?";
}

const char* to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::kTransition: return "transition";
    case EventKind::kRejectedRequest: return "rejected_request";
    case EventKind::kFaultWhileLatched: return "fault_while_latched";
    case EventKind::kRejectedCommand: return "rejected_command";
    case EventKind::kAcceptedCommand: return "accepted_command";
    case EventKind::kWarning: return "warning";
  }
  return "?";
}

const char* to_string(Trigger trigger) noexcept {
  switch (trigger) {
    case Trigger::kStart: return "start";
    case Trigger::kFeedbackFresh: return "feedback_fresh";
    case Trigger::kRequestActive: return "request_active";
    case Trigger::kRequestHold: return "request_hold";
    case Trigger::kFault: return "fault";
    case Trigger::kReset: return "reset";
    case Trigger::kShutdown: return "shutdown";
  }
  return "?";
}

void ReasonText::assign(std::string_view s) noexcept {
  length = 0;
  append(s);
}

void ReasonText::append(std::string_view s) noexcept {
  const std::size_t n = std::min(s.size(), kCapacity - 1 - length);
  std::memcpy(text + length, s.data(), n);
  length += n;
  text[length] = '\0';
}

void ReasonText::append_int(long long v) noexcept {
  char buffer[24];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  append(std::string_view(buffer, static_cast<std::size_t>(r.ptr - buffer)));
}

void ReasonText::append_number(double v) noexcept {
  if (std::isnan(v)) return append("nan");
  if (std::isinf(v)) return append(v > 0 ? "inf" : "-inf");
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof(buffer), v);
  append(std::string_view(buffer, static_cast<std::size_t>(r.ptr - buffer)));
}

namespace {

struct Rule {
  Mode from;
  Trigger trigger;
  Mode to;
};

// The complete set of legal transitions. Anything not listed is rejected.
constexpr std::array<Rule, 13> kRules{{
    {Mode::kBoot, Trigger::kStart, Mode::kConnect},
    {Mode::kConnect, Trigger::kFeedbackFresh, Mode::kHold},
    {Mode::kHold, Trigger::kRequestActive, Mode::kActive},
    {Mode::kActive, Trigger::kRequestHold, Mode::kHold},
    {Mode::kConnect, Trigger::kFault, Mode::kFault},
    {Mode::kHold, Trigger::kFault, Mode::kFault},
    {Mode::kActive, Trigger::kFault, Mode::kFault},
    {Mode::kFault, Trigger::kReset, Mode::kConnect},  // reset rule: back through connect
    {Mode::kBoot, Trigger::kShutdown, Mode::kShutdown},
    {Mode::kConnect, Trigger::kShutdown, Mode::kShutdown},
    {Mode::kHold, Trigger::kShutdown, Mode::kShutdown},
    {Mode::kActive, Trigger::kShutdown, Mode::kShutdown},
    {Mode::kFault, Trigger::kShutdown, Mode::kShutdown},
}};

// Why (from, trigger) is not in the table, in words an operator can act on.
std::string_view rejection_for(Mode from, Trigger trigger) noexcept {
  if (from == Mode::kShutdown) return "runtime is shut down; no further transitions";
  switch (trigger) {
    case Trigger::kStart: return "start is only valid in boot";
    case Trigger::kFeedbackFresh: return "feedback_fresh is only valid in connect";
    case Trigger::kRequestActive:
      if (from == Mode::kFault) return "fault is latched; send reset, then wait for hold";
      if (from == Mode::kActive) return "already active";
      return "active can only be entered from hold (wait for fresh feedback from every joint)";
    case Trigger::kRequestHold:
      if (from == Mode::kFault) return "fault is latched; send reset (reset returns to connect, then hold)";
      if (from == Mode::kHold) return "already in hold";
      return "hold can only be requested from active";
    case Trigger::kFault: return "fault is only valid in connect, hold or active";
    case Trigger::kReset: return "nothing to reset: not in fault";
    case Trigger::kShutdown: return "already shut down";
  }
  return "not a legal transition";
}

}  // namespace

std::optional<Mode> SafetyStateMachine::target(Mode from, Trigger trigger) noexcept {
  for (const Rule& rule : kRules) {
    if (rule.from == from && rule.trigger == trigger) return rule.to;
  }
  return std::nullopt;
}

void SafetyStateMachine::emit(EventKind kind, Mode from, Mode to, std::initializer_list<std::string_view> text,
                              std::int64_t tick) noexcept {
  if (events_ == nullptr) return;
  EventSample event;
  event.tick = tick;
  event.kind = kind;
  event.from_mode = from;
  event.mode = to;
  for (std::string_view part : text) event.reason.append(part);
  events_->try_push(event);  // a full ring counts the drop; the RT side never waits
}

TransitionResult SafetyStateMachine::handle(Trigger trigger, std::string_view reason, std::int64_t tick) noexcept {
  const Mode from = mode_;
  if (trigger == Trigger::kFault) ++fault_count_;

  if (trigger == Trigger::kFault && from == Mode::kFault) {
    // Latched: the new fault is recorded, the first reason stays.
    emit(EventKind::kFaultWhileLatched, from, from, {"fault while latched: ", reason}, tick);
    return {false, from, from, "fault already latched"};
  }

  const std::optional<Mode> to = target(from, trigger);
  if (!to) {
    ++rejected_count_;
    const std::string_view why = rejection_for(from, trigger);
    emit(EventKind::kRejectedRequest, from, from,
         {to_string(trigger), " rejected in ", to_string(from), ": ", why, " (", reason, ")"}, tick);
    return {false, from, from, why};
  }

  mode_ = *to;
  if (*to == Mode::kFault) fault_reason_.assign(reason);
  emit(EventKind::kTransition, from, *to, {to_string(from), " -> ", to_string(*to), ": ", reason}, tick);
  return {true, from, *to, {}};
}

std::optional<Trigger> trigger_for_requested_mode(Mode requested) noexcept {
  switch (requested) {
    case Mode::kHold: return Trigger::kRequestHold;
    case Mode::kActive: return Trigger::kRequestActive;
    case Mode::kShutdown: return Trigger::kShutdown;
    default: return std::nullopt;
  }
}

}  // namespace stiffrt::firmware_rt
