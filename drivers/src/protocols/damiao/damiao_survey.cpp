// Read-only register survey of the Damiao motors of a joint map (damiao_survey.hpp).
#include "stiffrt/drivers/protocols/damiao/damiao_survey.hpp"

#include <algorithm>

namespace stiffrt::drivers::damiao {
namespace {

constexpr std::size_t kRxBatch = 64;

std::size_t rid_index(std::uint8_t rid) noexcept {
  for (std::size_t k = 0; k < kSurveyRids.size(); ++k) {
    if (kSurveyRids[k] == rid) return k;
  }
  return kSurveyRids.size();
}

bool complete(const MotorSurvey& s, bool refresh) noexcept {
  for (const RegisterReading& r : s.registers) {
    if (!r.answered) return false;
  }
  return s.has_state || !refresh;
}

void note_reply(MotorSurvey& s, const CanFrame& f) {
  s.answered = true;
  if (std::find(s.reply_ids_seen.begin(), s.reply_ids_seen.end(), f.id) == s.reply_ids_seen.end()) {
    s.reply_ids_seen.push_back(f.id);
  }
  ++(f.fd ? s.fd_replies : s.classical_replies);
}

// One frame received while joint `s.joint` is asked: a register reply naming
// its ESC id (from whatever id), or a state reply (the refresh's answer).
void take(const JointMapConfig& config, MotorSurvey& s, const CanFrame& f) {
  const JointConfig& jc = config.joints[s.joint];
  if (f.extended || f.rtr || f.error || f.len != 8 || f.bus != jc.bus_index || f.id == kRegisterCanId) return;
  RegisterFrame reg;
  if (DamiaoCodec::decode_register(f, reg) && reg.esc_id == jc.drive_id &&
      (reg.op == RegisterOp::kRead || reg.op == RegisterOp::kWrite)) {
    const std::size_t k = rid_index(reg.rid);
    if (k < s.registers.size()) {
      s.registers[k] = {true, reg.value()};
      note_reply(s, f);
    }
    return;
  }
  // A state reply: byte 0's low nibble is the ESC id's.
  if ((f.data[0] & 0xF) != (jc.drive_id & 0xF)) return;
  const auto type = find_motor_type(jc.motor);
  if (DamiaoCodec::decode_reply(f, type ? ranges_of(*type) : jc.ranges, s.state) == DecodeStatus::kOk) {
    s.has_state = true;
    s.state_fd = f.fd;
    note_reply(s, f);
  }
}

void send_requests(const JointMapConfig& config, BusSet& buses, const MotorSurvey& s, bool refresh) {
  const JointConfig& jc = config.joints[s.joint];
  const BusConfig& bus = config.buses[jc.bus_index];
  std::vector<CanFrame> out;
  for (std::size_t k = 0; k < kSurveyRids.size(); ++k) {
    if (s.registers[k].answered) continue;
    CanFrame f;
    DamiaoCodec::encode_register_read(jc.drive_id, kSurveyRids[k], f);
    out.push_back(f);
  }
  if (refresh && !s.has_state) {
    CanFrame f;
    DamiaoCodec::encode_refresh(jc.drive_id, f);
    // In the bus's own format: what comes back says how the motor answers FD.
    f.fd = bus.data_bitrate_bps > 0;
    f.fd_flags = bus.data_bitrate_bps > bus.bitrate_bps ? kFdFlagBrs : 0;
    out.push_back(f);
  }
  for (CanFrame& f : out) f.bus = static_cast<std::uint8_t>(jc.bus_index);
  buses.send(out);
}

}  // namespace

const RegisterReading& MotorSurvey::reading(std::uint8_t rid) const noexcept {
  static const RegisterReading kNone{};
  const std::size_t k = rid_index(rid);
  return k < registers.size() ? registers[k] : kNone;
}

std::vector<MotorSurvey> survey_damiao_motors(const JointMapConfig& config, BusSet& buses,
                                              const std::function<void()>& pump, const SurveyOptions& options) {
  std::vector<MotorSurvey> result;
  std::vector<CanFrame> rx(kRxBatch);
  // Drain what is already queued (old traffic) before asking.
  while (buses.receive(rx) > 0) {
  }
  for (std::size_t j = 0; j < config.joints.size(); ++j) {
    if (config.joints[j].protocol != "damiao") continue;
    MotorSurvey s;
    s.joint = j;
    // One motor at a time: every answer in its window is its own.
    while (s.tries < options.tries && !complete(s, options.refresh)) {
      send_requests(config, buses, s, options.refresh);
      ++s.tries;
      for (int round = 0; round < options.rounds_per_try && !complete(s, options.refresh); ++round) {
        pump();
        for (std::size_t n = buses.receive(rx); n > 0; n = buses.receive(rx)) {
          for (std::size_t i = 0; i < n; ++i) take(config, s, rx[i]);
        }
      }
    }
    result.push_back(std::move(s));
  }
  return result;
}

}  // namespace stiffrt::drivers::damiao
