#include "stiffrt/firmware_rt/safety/command_validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stiffrt_lcm/command.hpp>
#include <stiffrt_lcm/event.hpp>

namespace stiffrt::firmware_rt {

const char* to_string(CommandKind kind) noexcept {
  switch (kind) {
    case CommandKind::kSetStiffness: return "set_stiffness";
    case CommandKind::kSetDisturbanceDirection: return "set_disturbance_direction";
    case CommandKind::kRequestMode: return "request_mode";
    case CommandKind::kReset: return "reset";
  }
  return "?";
}

StiffnessMatrix ValidatedCommand::stiffness_matrix() const {
  StiffnessMatrix k(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) k(i, j) = stiffness[static_cast<std::size_t>(i * m + j)];
  }
  return k;
}

TaskVector ValidatedCommand::direction_vector() const {
  TaskVector d(m);
  for (int i = 0; i < m; ++i) d(i) = direction[static_cast<std::size_t>(i)];
  return d;
}

namespace {

CommandCheck reject(const stiffrt_lcm::command& msg, const std::string& kind, const std::string& why) {
  CommandCheck check;
  check.rejection = "command seq " + std::to_string(msg.seq) + " (" + kind + ") rejected: " + why;
  return check;
}

std::string dim_text(int m) { return std::to_string(m); }

}  // namespace

CommandCheck validate_command(const stiffrt_lcm::command& msg, const CommandLimits& limits) {
  const int m = limits.task_dim;
  CommandCheck ok;
  ok.accepted = true;
  ok.command.seq = msg.seq;
  switch (msg.kind) {
    case stiffrt_lcm::command::KIND_SET_STIFFNESS: {
      const std::string kind = "set_stiffness";
      if (msg.m != m) {
        return reject(msg, kind, "stiffness is " + dim_text(msg.m) + "x" + dim_text(msg.m) + ", expected " +
                                     dim_text(m) + "x" + dim_text(m) + " (the configured task dimension)");
      }
      StiffnessMatrix k(m, m);
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) k(i, j) = msg.stiffness[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      }
      if (auto problem = stiffness_problem(k, limits.stiffness)) return reject(msg, kind, "Kc " + *problem);
      ok.command.kind = CommandKind::kSetStiffness;
      ok.command.m = m;
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) ok.command.stiffness[static_cast<std::size_t>(i * m + j)] = k(i, j);
      }
      return ok;
    }
    case stiffrt_lcm::command::KIND_SET_DISTURBANCE_DIRECTION: {
      const std::string kind = "set_disturbance_direction";
      if (msg.m != m) {
        return reject(msg, kind, "direction has " + dim_text(msg.m) + " entries, expected " + dim_text(m) +
                                     " (the configured task dimension)");
      }
      // A direction has no length: normalise on the scaled vector d / max|dᵢ|,
      // whose norm lies in [1, √m], so that neither [1e308, 1e308] (Σdᵢ²
      // overflows to inf and d/‖d‖ to 0) nor [1e-200, 0] (underflows to 0)
      // loses it.
      double scale = 0.0;
      for (int i = 0; i < m; ++i) {
        const double v = msg.direction[static_cast<std::size_t>(i)];
        if (!std::isfinite(v)) return reject(msg, kind, "direction entry " + std::to_string(i + 1) + " is not finite");
        scale = std::max(scale, std::abs(v));
      }
      if (!(scale >= std::numeric_limits<double>::min())) {
        return reject(msg, kind, "direction is zero (or subnormal, largest |entry| " + std::to_string(scale) +
                                     "); expected a non-zero vector");
      }
      double norm2 = 0.0;
      for (int i = 0; i < m; ++i) {
        const double v = msg.direction[static_cast<std::size_t>(i)] / scale;
        norm2 += v * v;
      }
      const double norm = std::sqrt(norm2);
      ok.command.kind = CommandKind::kSetDisturbanceDirection;
      ok.command.m = m;
      double check2 = 0.0;
      for (int i = 0; i < m; ++i) {
        const double u = msg.direction[static_cast<std::size_t>(i)] / scale / norm;
        ok.command.direction[static_cast<std::size_t>(i)] = u;
        check2 += u * u;
      }
      // Belt and braces: what reaches the loop is a finite unit vector.
      if (!std::isfinite(check2) || std::abs(check2 - 1.0) > 1e-9) {
        return reject(msg, kind, "direction is not finite after normalising; expected a finite non-zero vector");
      }
      return ok;
    }
    case stiffrt_lcm::command::KIND_REQUEST_MODE: {
      const std::string kind = "request_mode";
      if (msg.mode == stiffrt_lcm::event::MODE_HOLD || msg.mode == stiffrt_lcm::event::MODE_ACTIVE ||
          msg.mode == stiffrt_lcm::event::MODE_SHUTDOWN) {
        ok.command.kind = CommandKind::kRequestMode;
        ok.command.mode = static_cast<Mode>(msg.mode);
        return ok;
      }
      const bool known = msg.mode >= 0 && msg.mode < static_cast<int>(kModeCount);
      return reject(msg, kind,
                    "mode " + std::to_string(msg.mode) +
                        (known ? std::string(" (") + to_string(static_cast<Mode>(msg.mode)) + ")" : std::string()) +
                        " cannot be requested; expected hold (2), active (3) or shutdown (5)");
    }
    case stiffrt_lcm::command::KIND_RESET:
      ok.command.kind = CommandKind::kReset;
      return ok;
    default:
      return reject(msg, "kind " + std::to_string(msg.kind),
                    "unknown command kind; expected 1 set_stiffness, 2 set_disturbance_direction, 3 request_mode or "
                    "4 reset");
  }
}

}  // namespace stiffrt::firmware_rt
