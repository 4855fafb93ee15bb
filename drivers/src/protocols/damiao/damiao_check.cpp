// The survey of the Damiao motors against the joint map (damiao_check.hpp).
#include "stiffrt/drivers/protocols/damiao/damiao_check.hpp"

#include <cmath>
#include <cstdio>

#include "stiffrt/drivers/joint_map/bus_budget.hpp"
#include "stiffrt/error.hpp"

namespace stiffrt::drivers::damiao {
namespace {

bool same(double a, double b) noexcept { return std::abs(a - b) <= 1e-4 * std::max(1.0, std::abs(b)); }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02X", v);
  return buf;
}

// The limits one motor reports against the ranges the config packs with.
std::string limits_mismatch(const JointConfig& jc, const MotorSurvey& s) {
  struct Limit {
    std::uint8_t rid;
    const char* unit;
    double config;
  };
  const Limit limits[] = {{21, "rad", jc.ranges.position_max_rad},
                          {22, "rad/s", jc.ranges.velocity_max_rad_s},
                          {23, "N·m", jc.ranges.torque_max_Nm}};
  std::string out;
  for (const Limit& l : limits) {
    const RegisterReading& r = s.reading(l.rid);
    if (!r.answered || same(r.value, l.config)) continue;
    out += (out.empty() ? "" : "; ") + std::string(rid_name(l.rid)) + " " + num(r.value) + " " + l.unit +
           " on the motor, " + num(l.config) + " " + l.unit + " in the config";
  }
  return out;
}

std::string motor_guess(const MotorSurvey& s) {
  return guess_motor_type(s.reading(21).value, s.reading(22).value, s.reading(23).value);
}

void check_one(const JointMapConfig& config, const MotorSurvey& s, const SurveyOptions& options,
               std::vector<Problem>& out) {
  const JointConfig& jc = config.joints[s.joint];
  const BusConfig& bus = config.buses[jc.bus_index];
  const std::string who = joint_label(config, s.joint);
  const auto add = [&](ProblemKind kind, bool error, std::string what, std::string fix) {
    out.push_back({s.joint, kind, error, who + ": " + std::move(what), std::move(fix)});
  };
  if (!s.answered) {
    add(ProblemKind::kSilent, true,
        "no answer from ESC id " + hex(jc.drive_id) + " to " + std::to_string(kSurveyRids.size()) +
            " register reads in " + std::to_string(s.tries) + " tries (" +
            std::to_string(s.tries * options.rounds_per_try) + " waits)",
        "check the motor's power and CAN wiring (termination), that it runs at the bus's bit rate " +
            std::to_string(bus.bitrate_bps) + (bus.data_bitrate_bps ? "/" + std::to_string(bus.data_bitrate_bps) : "") +
            " bit/s (a motor set to another rate is silent: find it with the vendor's discover tool), and that drive_id " +
            hex(jc.drive_id) + " is its ESC id");
    return;
  }
  for (std::size_t k = 0; k < kSurveyRids.size(); ++k) {
    if (!s.registers[k].answered) {
      add(ProblemKind::kIncomplete, true, std::string(rid_name(kSurveyRids[k])) + " never answered",
          "check the bus for errors (ip -details -statistics link show) and run the probe again");
      return;
    }
  }
  if (const std::string limits = limits_mismatch(jc, s); !limits.empty()) {
    const std::string guess = motor_guess(s);
    add(ProblemKind::kLimits, true, limits + (guess.empty() || guess == jc.motor ? "" : " (motor: " + guess + "?)"),
        guess.empty() || guess == jc.motor
            ? "this firmware's limits differ from the " + jc.motor + " table: set ranges: to the motor's values"
            : "set motor: " + guess + " for " + who.substr(0, who.find(" (")) + " if that is the motor fitted; every "
              "value is scaled by the wrong ranges until then");
  }
  const auto esc = static_cast<std::uint32_t>(s.reading(8).value);
  const auto mst = static_cast<std::uint32_t>(s.reading(7).value);
  if (esc != jc.drive_id) {
    add(ProblemKind::kEscId, true, "ESC_ID " + hex(esc) + " on the motor, drive_id " + hex(jc.drive_id) + " in the config",
        "set drive_id: " + hex(esc) + " or rewrite the motor's ESC_ID with the vendor's tool");
  }
  if (mst != jc.reply_id) {
    add(ProblemKind::kMasterId, true,
        "MST_ID " + hex(mst) + " on the motor (replies from " + hex(s.reply_ids_seen.empty() ? 0 : s.reply_ids_seen[0]) +
            "), reply_id " + hex(jc.reply_id) + " in the config",
        "set reply_id: " + hex(mst) + " or rewrite the motor's MST_ID with the vendor's tool");
  }
  const auto mode = static_cast<std::uint32_t>(s.reading(10).value);
  if (mode != kCtrlModeMit) {
    add(ProblemKind::kControlMode, true,
        "CTRL_MODE " + std::to_string(mode) + " (" + std::string(ctrl_mode_name(mode)) + ") on the motor, 1 (MIT) needed",
        "write CTRL_MODE 1 and save it with the vendor's tool (the probe never writes)");
  }
  if (s.has_state && is_fault_status(s.state.status)) {
    add(ProblemKind::kDriveFault, true,
        "status " + hex(s.state.status) + " (" + std::string(status_name(s.state.status)) + ") at " +
            num(s.state.mos_temperature_C) + " °C MOS, " + num(s.state.rotor_temperature_C) + " °C rotor",
        "remove the cause, then clear the error (the vendor's clear-error command or a power cycle)");
  }
  if (bus.data_bitrate_bps > 0 && s.has_state && !s.state_fd) {
    // FD command + classical reply: what the bus budget then really is.
    const double per_joint = frame_bit_times({8, false, true, bus.data_bitrate_bps > bus.bitrate_bps}, bus.bitrate_bps,
                                             bus.data_bitrate_bps) +
                             frame_bit_times({8, false, false, false}, bus.bitrate_bps, 0);
    const auto fit = static_cast<int>(std::floor(static_cast<double>(bus.bitrate_bps) / config.tick_rate_hz / per_joint));
    add(ProblemKind::kClassicalReplies, false,
        "answers CAN FD frames with classical ones (the loop takes them, but each tick then needs " + num(per_joint) +
            " bit-times a joint: " + std::to_string(fit) + " such joints fit the bus)",
        "turn on CAN FD in the motor (the vendor's tool) or drop data_bitrate_bps to run the bus classical");
  }
}

// Two joints whose motors each look like the other's type: their ids (on the
// motors or in the config) are swapped. Only a pair whose members have no
// other such partner is named: with three candidates the type alone cannot
// tell which two swapped (each keeps its own limits problem).
void find_swaps(const JointMapConfig& config, const std::vector<MotorSurvey>& survey, std::vector<Problem>& out) {
  const auto swapped = [&](std::size_t a, std::size_t b) {
    const JointConfig& ja = config.joints[survey[a].joint];
    const JointConfig& jb = config.joints[survey[b].joint];
    return a != b && survey[a].answered && survey[b].answered && ja.motor != jb.motor && ja.bus == jb.bus &&
           motor_guess(survey[a]) == jb.motor && motor_guess(survey[b]) == ja.motor;
  };
  std::vector<int> partners(survey.size(), 0);
  for (std::size_t a = 0; a < survey.size(); ++a) {
    for (std::size_t b = 0; b < survey.size(); ++b) partners[a] += swapped(a, b) ? 1 : 0;
  }
  for (std::size_t a = 0; a < survey.size(); ++a) {
    for (std::size_t b = a + 1; b < survey.size(); ++b) {
      if (!swapped(a, b) || partners[a] != 1 || partners[b] != 1) continue;
      const JointConfig& ja = config.joints[survey[a].joint];
      const JointConfig& jb = config.joints[survey[b].joint];
      out.push_back({survey[a].joint, ProblemKind::kIdsSwapped, true,
                     joint_label(config, survey[a].joint) + " and " + joint_label(config, survey[b].joint) +
                         ": each answers as the other's motor type (ESC " + hex(ja.drive_id) + " is a " + jb.motor +
                         ", ESC " + hex(jb.drive_id) + " a " + ja.motor + "): their ids are swapped",
                     "swap drive_id and reply_id of joints " + std::to_string(survey[a].joint + 1) + " and " +
                         std::to_string(survey[b].joint + 1) + " in the config, or the ids on the two motors"});
    }
  }
}

}  // namespace

std::string joint_label(const JointMapConfig& config, std::size_t joint) {
  const JointConfig& jc = config.joints[joint];
  return "joint " + std::to_string(joint + 1) + " " + jc.name + " (" + jc.motor + ")";
}

std::string guess_motor_type(double pmax_rad, double vmax_rad_s, double tmax_Nm) {
  for (const MotorType& t : motor_types()) {
    if (same(pmax_rad, t.pmax_rad) && same(vmax_rad_s, t.vmax_rad_s) && same(tmax_Nm, t.tmax_Nm)) {
      return std::string(t.name);
    }
  }
  for (const MotorType& t : motor_types()) {
    if (same(tmax_Nm, t.tmax_Nm) && same(vmax_rad_s, t.vmax_rad_s)) return std::string(t.name);
  }
  return "";
}

std::vector<Problem> check_damiao_motors(const JointMapConfig& config, const std::vector<MotorSurvey>& survey,
                                         const SurveyOptions& options) {
  std::vector<Problem> out;
  for (const MotorSurvey& s : survey) check_one(config, s, options, out);
  find_swaps(config, survey, out);
  return out;
}

std::vector<Problem> verify_damiao_motors(const JointMapConfig& config, BusSet& buses,
                                          const std::function<void()>& pump, const SurveyOptions& options) {
  bool any = false;
  for (const JointConfig& j : config.joints) any = any || j.protocol == "damiao";
  if (!any) return {};
  const std::vector<Problem> problems = check_damiao_motors(config, survey_damiao_motors(config, buses, pump, options), options);
  std::string errors;
  std::vector<Problem> warnings;
  for (const Problem& p : problems) {
    if (p.error) {
      errors += "\n  " + p.what + " -> " + p.fix;
    } else {
      warnings.push_back(p);
    }
  }
  if (!errors.empty()) {
    throw Error(ErrorKind::kConfig, config.source + ": the Damiao motors differ from the joint map; refusing to start "
                                                    "(stiffrt-can probe --config " + config.source + " shows all):" + errors);
  }
  return warnings;
}

}  // namespace stiffrt::drivers::damiao
