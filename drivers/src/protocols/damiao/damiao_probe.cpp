// The commissioning report (damiao_probe.hpp).
#include "stiffrt/drivers/protocols/damiao/damiao_probe.hpp"

#include <cstdio>

namespace stiffrt::drivers::damiao {
namespace {

std::string cell(const char* format, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%02X", v);
  return buf;
}

// "28/28" (motor/config) or "-/28" when unanswered.
std::string limit(const MotorSurvey& s, std::uint8_t rid, double config) {
  const RegisterReading& r = s.reading(rid);
  std::string out = r.answered ? cell("%g", r.value) : std::string("-");
  out += '/';
  out += cell("%g", config);
  return out;
}

std::string ids_seen(const MotorSurvey& s) {
  if (s.reply_ids_seen.empty()) return "-";
  std::string out;
  for (const std::uint32_t id : s.reply_ids_seen) {
    if (!out.empty()) out += ',';
    out += hex(id);
  }
  return out;
}

// How the state reply (to the refresh, sent in the bus's format) came back.
std::string frames(const MotorSurvey& s) {
  if (!s.has_state) return "-";
  return s.state_fd ? "FD" : "classical";
}

}  // namespace

std::string probe_table(const JointMapConfig& config, const std::vector<MotorSurvey>& survey) {
  char line[400];
  std::snprintf(line, sizeof line, "%-5s %-12s %-10s %-5s %-11s %-9s %-9s %-9s %-11s %-11s %-11s %-6s %-6s %-6s %s\n",
                "joint", "name", "motor", "ESC", "reply", "answered", "frames", "mode", "PMAX rad", "VMAX rad/s",
                "TMAX N·m", "sw", "MOS°C", "rotor", "status");
  std::string out = line;
  for (const MotorSurvey& s : survey) {
    const JointConfig& jc = config.joints[s.joint];
    const RegisterReading& mode = s.reading(10);
    const RegisterReading& sw = s.reading(14);
    std::string reply = hex(jc.reply_id);
    if (s.answered) {
      reply += ':';
      reply += ids_seen(s);
    }
    std::snprintf(line, sizeof line,
                  "%-5zu %-12.12s %-10s %-5s %-11s %-9s %-9s %-9s %-11s %-11s %-11s %-6s %-6s %-6s %s\n", s.joint + 1,
                  jc.name.c_str(), jc.motor.c_str(), hex(jc.drive_id).c_str(), reply.c_str(),
                  s.answered ? "yes" : "NO", frames(s).c_str(),
                  mode.answered ? std::string(ctrl_mode_name(static_cast<std::uint32_t>(mode.value))).c_str() : "-",
                  limit(s, 21, jc.ranges.position_max_rad).c_str(), limit(s, 22, jc.ranges.velocity_max_rad_s).c_str(),
                  limit(s, 23, jc.ranges.torque_max_Nm).c_str(), sw.answered ? cell("%g", sw.value).c_str() : "-",
                  s.has_state ? cell("%.0f", s.state.mos_temperature_C).c_str() : "-",
                  s.has_state ? cell("%.0f", s.state.rotor_temperature_C).c_str() : "-",
                  s.has_state ? std::string(status_name(s.state.status)).c_str() : "-");
    out += line;
  }
  return out;
}

ProbeReport probe_damiao_motors(const JointMapConfig& config, BusSet& buses, const std::function<void()>& pump,
                                const SurveyOptions& options) {
  ProbeReport r;
  r.survey = survey_damiao_motors(config, buses, pump, options);
  r.problems = check_damiao_motors(config, r.survey, options);
  r.table = probe_table(config, r.survey);
  for (const Problem& p : r.problems) {
    r.findings += std::string(p.error ? "problem: " : "warning: ") + p.what + "\n  fix: " + p.fix + "\n";
  }
  if (r.problems.empty()) r.findings = "no problems found\n";
  r.exit_code = r.problems.empty() ? 0 : 1;
  return r;
}

}  // namespace stiffrt::drivers::damiao
