#include "stiffrt/error.hpp"
#include "stiffrt/firmware_rt/reporting/run_summary.hpp"

#include "stiffrt/common/output_file.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace stiffrt::firmware_rt {
namespace {

// JSON has no infinity: an unbounded margin is written as null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json percentiles(const PercentilesUs& p) {
  return {{"p50", number(p.p50)}, {"p99", number(p.p99)}, {"max", number(p.max)}};
}

std::string mm(double m) {
  if (!std::isfinite(m)) return "inf";
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << m * 1e3 << " mm";
  return os.str();
}

std::uint64_t total(const std::vector<std::uint64_t>& v) {
  std::uint64_t t = 0;
  for (const std::uint64_t x : v) t += x;
  return t;
}

std::string per_joint(const std::vector<std::uint64_t>& v) {
  std::ostringstream os;
  for (std::size_t j = 0; j < v.size(); ++j) os << (j ? ", " : "") << v[j];
  return os.str();
}

}  // namespace

std::string summary_json(const RunSummary& s) {
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& f : s.faults) faults.push_back({{"tick", f.tick}, {"reason", f.reason}});
  nlohmann::json saturations = nlohmann::json::array();
  for (const auto& j : s.saturations) {
    saturations.push_back({{"joint", j.joint},
                           {"ticks", j.ticks},
                           {"first_tick", j.first_tick},
                           {"predicted_sfr_margin_m", number(j.predicted_margin_m)},
                           {"predicted_joint", j.predicted_joint}});
  }
  nlohmann::json temperatures = nlohmann::json::array();
  for (const auto& t : s.drive_temperatures) {
    nlohmann::json j = {{"joint", t.joint}, {"last_C", t.last_C}, {"max_C", t.max_C}};
    if (t.has_rotor) {
      j["mos_last_C"] = t.last_C;
      j["mos_max_C"] = t.max_C;
      j["rotor_last_C"] = t.rotor_last_C;
      j["rotor_max_C"] = t.rotor_max_C;
    }
    temperatures.push_back(j);
  }
  const nlohmann::json out = {
      {"config", s.config},
      {"lockstep", s.lockstep},
      {"simulated", s.simulated},
      {"rate_hz", s.rate_hz},
      {"ticks", s.ticks},
      {"active_ticks", s.active_ticks},
      {"deadline_misses", s.deadline_misses},
      {"stop_cause", s.stop_cause},
      {"faults", faults},
      {"faults_not_listed", s.faults_not_listed},
      {"final_mode", to_string(s.final_mode)},
      {"end_mode", to_string(s.end_mode)},
      {"final_reason", s.final_reason},
      {"timing", {{"wake_latency_us", percentiles(s.wake_latency_us)}, {"step_us", percentiles(s.step_us)}}},
      {"telemetry", {{"published", s.telemetry_published}, {"dropped", s.telemetry_dropped}}},
      {"feasibility",
       {{"sigma_initial_m", number(s.sigma_initial_m)},
        {"sigma_final_m", number(s.sigma_final_m)},
        {"sfr_margin_initial_m", number(s.sfr_margin_initial_m)},
        {"sfr_margin_final_m", number(s.sfr_margin_final_m)},
        {"disturbance_direction", s.disturbance_direction}}},
      {"ee_error_max_m", number(s.ee_error_max_m)},
      {"incremental_law",
       {{"reanchors", s.reanchors},
        {"difference_max_Nm", number(s.incremental_difference_max_Nm)},
        {"reanchor_bound_Nm", number(s.reanchor_bound_Nm)}}},
      {"q_initial_rad", s.q_initial_rad},
      {"q_final_rad", s.q_final_rad},
      {"saturations", saturations},
      {"continuous_joints", s.continuous_joints},
      {"start_refusal", s.start_refusal},
      {"can_record",
       {{"written", s.can_frames_recorded},
        {"dropped", s.can_frames_dropped},
        {"write_errors", s.can_record_write_errors},
        {"dropped_at_stop", s.can_record_stop_dropped},
        {"incomplete", s.can_record_incomplete()}}},
      {"drive_temperatures", temperatures},
      {"counters",
       {{"telemetry_publish_failures", s.telemetry_publish_failures},
        {"telemetry_unpublished", s.telemetry_unpublished},
        {"commands_accepted", s.commands_accepted},
        {"commands_rejected", s.commands_rejected},
        {"commands_refused", s.commands_refused},
        {"command_datagrams_malformed", s.command_datagrams_malformed},
        {"stiffness_refused", s.stiffness_refused},
        {"bus_rx_foreign", s.bus_rx_foreign},
        {"bus_rx_malformed", s.bus_rx_malformed},
        {"drive_error_replies", s.drive_error_replies},
        {"drive_over_temperature_replies", s.drive_over_temperature_replies},
        {"feedback_position_jumps", total(s.feedback_position_jumps)},
        {"feedback_excess_replies", total(s.feedback_excess_replies)},
        {"feedback_position_jumps_per_joint", s.feedback_position_jumps},
        {"feedback_excess_replies_per_joint", s.feedback_excess_replies}}},
  };
  return out.dump(2) + "\n";
}

void write_summary_json(const RunSummary& s, const std::string& path) {
  common::write_output_file(path, summary_json(s), "--summary-json");
}

namespace {

// The text summary's parts, in the order they are printed. They share the
// caller's stream and its fixed, one-decimal format.

// The run as a whole: how long, how it ended, timing, the stiffness law's figures.
void write_run_lines(std::ostream& os, const RunSummary& s) {
  os << "== stiffrt summary (" << s.config << (s.lockstep ? ", lockstep" : ", real time")
     << (s.simulated ? ", simulated robot" : "") << ")\n";
  os << "ticks " << s.ticks << " at " << s.rate_hz << " Hz (" << s.active_ticks << " active), deadline misses "
     << s.deadline_misses << "\n";
  os << "mode at the stop " << to_string(s.final_mode) << "; ended in " << to_string(s.end_mode) << ": "
     << s.final_reason << "\n";
  if (!s.stop_cause.empty()) os << "stop asked by " << s.stop_cause << "\n";
  if (s.status_lines_dropped > 0) {
    os << "status: " << s.status_lines_dropped << " status lines dropped (stdout had no room: a stalled reader)\n";
  }
  os << "wake-up latency us: p50 " << s.wake_latency_us.p50 << ", p99 " << s.wake_latency_us.p99 << ", max "
     << s.wake_latency_us.max << "\n";
  os << "compute us:         p50 " << s.step_us.p50 << ", p99 " << s.step_us.p99 << ", max " << s.step_us.max << "\n";
  os << "sigma along the disturbance: " << mm(s.sigma_initial_m) << " -> " << mm(s.sigma_final_m)
     << "; predicted SFR margin: " << mm(s.sfr_margin_initial_m) << " -> " << mm(s.sfr_margin_final_m) << "\n";
  os << "largest end-effector displacement from x0: " << mm(s.ee_error_max_m) << "\n";
  os << "eq. (3) re-anchored to the direct law on " << s.reanchors << " active ticks (largest difference "
     << std::setprecision(4) << s.incremental_difference_max_Nm << " N·m, bound " << s.reanchor_bound_Nm
     << " N·m)\n" << std::setprecision(1);
  os << "telemetry: " << s.telemetry_published << " published, " << s.telemetry_dropped << " dropped\n";
}

// The CAN record, telemetry and command channel, and what was refused; each
// line only when it has something to say.
void write_io_lines(std::ostream& os, const RunSummary& s) {
  if (s.can_recording || s.can_frames_recorded > 0 || s.can_frames_dropped > 0) {
    os << "CAN record: " << s.can_frames_recorded << " frames written, " << s.can_frames_dropped << " dropped, "
       << s.can_record_write_errors << " write errors"
       << (s.can_record_stop_dropped > 0
               ? " (" + std::to_string(s.can_record_stop_dropped) + " of the dropped still queued when the writer gave up at the stop)"
               : std::string())
       << (s.can_record_incomplete() ? " - RECORD INCOMPLETE (frames missing from the file)" : "") << "\n";
  }
  if (s.telemetry_publish_failures > 0) os << "telemetry: " << s.telemetry_publish_failures << " publish failures\n";
  if (s.commands_accepted > 0 || s.commands_rejected > 0 || s.commands_refused > 0 || s.command_datagrams_malformed > 0) {
    os << "commands: " << s.commands_accepted << " accepted, " << s.commands_rejected << " rejected, "
       << s.commands_refused << " refused (sender not allowed), " << s.command_datagrams_malformed
       << " malformed datagrams\n";
  }
  if (s.stiffness_refused > 0) {
    os << "stiffness refused by the loop's stability bound at the pose: " << s.stiffness_refused
       << " (set_stiffness or entering active; see the events)\n";
  }
  if (!s.start_refusal.empty()) os << "start refused: " << s.start_refusal << "\n";
}

// The buses and drives: foreign or malformed traffic, drive errors and
// temperatures, implausible feedback, saturated joints.
void write_drive_lines(std::ostream& os, const RunSummary& s) {
  if (s.bus_rx_foreign > 0 || s.bus_rx_malformed > 0) {
    os << "buses: " << s.bus_rx_foreign << " datagrams from senders other than the configured peer (dropped), "
       << s.bus_rx_malformed << " malformed\n";
  }
  if (s.drive_error_replies > 0 || s.drive_over_temperature_replies > 0) {
    os << "drives: " << s.drive_error_replies << " replies with an error code, " << s.drive_over_temperature_replies
       << " above max_temperature_C\n";
  }
  if (!s.drive_temperatures.empty()) {
    os << "drive temperatures C (last / max):";
    for (const auto& t : s.drive_temperatures) {
      os << " j" << t.joint << " " << (t.has_rotor ? "MOS " : "") << t.last_C << "/" << t.max_C;
      if (t.has_rotor) os << " rotor " << t.rotor_last_C << "/" << t.rotor_max_C;
      os << ";";
    }
    os << "\n";
  }
  if (total(s.feedback_position_jumps) > 0 || total(s.feedback_excess_replies) > 0) {
    os << "feedback: " << total(s.feedback_position_jumps) << " position jumps beyond the reported velocity (per joint "
       << per_joint(s.feedback_position_jumps) << "), " << total(s.feedback_excess_replies)
       << " excess replies (per joint " << per_joint(s.feedback_excess_replies) << ")\n";
  }
  for (const auto& j : s.saturations) {
    if (j.ticks == 0) continue;
    os << "joint " << j.joint << " saturated " << j.ticks << " ticks (first at tick " << j.first_tick
       << ", predicted SFR margin " << mm(j.predicted_margin_m) << ", joint " << j.predicted_joint << " first)\n";
  }
}

// The arm's joint angles at activation and at the stop. One line each, comma
// separated, so scripts (scripts/demo) can hand them to stiffrt-analyze --q-deg.
void write_joint_lines(std::ostream& os, const RunSummary& s) {
  const auto degrees = [](const std::vector<double>& q) {
    std::ostringstream d;
    d << std::setprecision(6);
    for (std::size_t i = 0; i < q.size(); ++i) d << (i ? "," : "") << q[i] * 180.0 / 3.14159265358979323846;
    return d.str();
  };
  if (!s.q_initial_rad.empty()) os << "q at activation (deg): " << degrees(s.q_initial_rad) << "\n";
  if (!s.q_final_rad.empty()) os << "q at the stop (deg): " << degrees(s.q_final_rad) << "\n";
  if (!s.continuous_joints.empty()) {
    os << "continuous joints (no position limit, not position-checked):";
    for (std::size_t i = 0; i < s.continuous_joints.size(); ++i) os << (i ? ", " : " ") << s.continuous_joints[i];
    os << "\n";
  }
}

}  // namespace

std::string format_summary_text(const RunSummary& s) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1);
  write_run_lines(os, s);
  write_io_lines(os, s);
  write_drive_lines(os, s);
  write_joint_lines(os, s);
  os << "faults: " << s.faults.size() + s.faults_not_listed << "\n";
  for (const auto& f : s.faults) os << "  tick " << f.tick << ": " << f.reason << "\n";
  return os.str();
}

}  // namespace stiffrt::firmware_rt
