#pragma once
// Asking every Damiao motor of a joint map what it is, read-only: register
// reads (0x33 on 0x7FF) of CTRL_MODE, PMAX, VMAX, TMAX, ESC_ID, MST_ID,
// sw_ver, and one state refresh (0xCC) for the status nibble and the two
// temperatures. Never enables a motor, never writes or saves a register.
// Start-up code (the runtime's check before its loop, `stiffrt-can probe`):
// it allocates and waits, in rounds of `pump` (the simulator: one tick;
// hardware: about a millisecond), a bounded number of rounds and retries.
// The facts it reports, and how they compare with the joint map, are
// check_damiao_motors() (damiao_check.hpp).
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "stiffrt/drivers/buses/bus_set.hpp"
#include "stiffrt/drivers/joint_map/joint_map_config.hpp"
#include "stiffrt/drivers/protocols/damiao/damiao_codec.hpp"

namespace stiffrt::drivers::damiao {

// The registers read, in this order.
inline constexpr std::array<std::uint8_t, 7> kSurveyRids = {10, 21, 22, 23, 8, 7, 14};  // CTRL_MODE PMAX VMAX TMAX ESC_ID MST_ID sw_ver

struct RegisterReading {
  bool answered = false;
  double value = 0.0;
};

struct MotorSurvey {
  std::size_t joint = 0;                       // index in the joint map
  bool answered = false;                       // any reply at all
  std::vector<std::uint32_t> reply_ids_seen;   // CAN ids its replies came from
  std::uint32_t fd_replies = 0, classical_replies = 0;
  std::array<RegisterReading, kSurveyRids.size()> registers{};  // by kSurveyRids order
  bool has_state = false;                      // the refresh was answered
  bool state_fd = false;                       // ... with a CAN FD frame
  Reply state;                                 // status nibble, temperatures
  int tries = 0;                               // request rounds sent
  const RegisterReading& reading(std::uint8_t rid) const noexcept;
};

struct SurveyOptions {
  int rounds_per_try = 20;   // pump() calls waiting for the answers of one try
  int tries = 3;             // a motor that misses answers is asked again, this often in all
  bool refresh = true;       // also ask for a state reply
};

// Every damiao joint of `config`, in joint order. Frames go out on `buses`
// (indexed like config.buses). Unattributable frames are ignored.
std::vector<MotorSurvey> survey_damiao_motors(const JointMapConfig& config, BusSet& buses,
                                              const std::function<void()>& pump, const SurveyOptions& options = {});

}  // namespace stiffrt::drivers::damiao
