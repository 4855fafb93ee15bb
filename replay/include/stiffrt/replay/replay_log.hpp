#pragma once
// A recorded CAN session cut into control ticks, for `stiffrt replay`.
//
// Directions: by protocol first, whoever sent the frame. A reply a protocol
// of its bus claims as feedback is drive→host; a frame on a drive's command
// id is host→drive (the drive obeys it, whatever its T/R mark). Other frames
// follow their mark (candump -x, --record-can: T sent, R received), and
// unmarked ones go host→drive. Error frames go to the host. A command
// marked R in a log that marks its own commands T came from a second sender
// (drivers/logs/command_senders.hpp): it is kept out of the loop's
// iterations (TickedLog::second_sender) and checked on its own.
//
// Ticks: one per iteration the loop ran, as the runtime counts them (it
// never catches up after an overrun: one tick per iteration, dt one period).
// Tick 0 starts at the first host→drive frame (t0). An iteration is a burst
// of host→drive frames; a frame starts the next one when its (bus, id) is
// already in the current burst (not by time: a loop preempted mid-send dates
// the rest of its burst late). Between two bursts m periods apart the loop slept
// through m − 1 deadlines (skipped_periods, replayed as missed deadlines),
// except after kDisableRepeats disable-only bursts, where a faulted loop is
// silent (sends nothing) and the gap counts m − 1 silent iterations. A tick
// starts at its first host→drive frame (a silent one a period after the one
// before); a drive→host frame is delivered at the first tick that starts at
// or after it — what a loop that drains the bus when it wakes saw. For a
// log written by --record-can every frame carries its iteration's wake-up
// time, so this is exact; for a capture by another process a reply that
// arrived between the loop's read and its first command is delivered one
// tick early (docs/replay.md).
//
// Interfaces: a line's interface is a bus of the joint map when it equals
// the bus name or the device of its URI (socketcan:can0 → can0).
#include "stiffrt/error.hpp"
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "stiffrt/drivers/logs/candump_log.hpp"
#include "stiffrt/drivers/joint_map/joint_bus_map.hpp"

namespace stiffrt::firmware_rt {

class ReplayError : public Error {
 public:
  explicit ReplayError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kLog, message, std::move(context)) {}
};

struct ReplayTickFrames {
  std::vector<drivers::CanFrame> to_host;    // delivered before this tick (frame.bus set)
  std::vector<drivers::CanFrame> from_host;  // what the host sent in this tick
  std::int64_t start_ns = 0;                 // its first host→drive frame (silent: previous + period)
  std::uint64_t skipped_periods = 0;         // deadlines the loop slept through before it
};

// A command to a drive from a second sender (marked R among T commands).
struct SecondSenderFrame {
  drivers::CanFrame frame;   // frame.bus set
  std::size_t line = 0;      // in the log
  std::size_t joint = 0;     // 0-based
  std::int64_t tick = 0;     // the iteration it fell in (the last one that started before it)
};

struct TickedLog {
  std::string source;
  std::int64_t t0_ns = 0;
  std::int64_t period_ns = 0;
  std::vector<ReplayTickFrames> ticks;
  std::size_t frames = 0;                    // frames on the joint map's buses
  std::size_t frames_other_interfaces = 0;   // on interfaces not in the joint map (ignored)
  std::size_t register_frames = 0;           // Damiao register requests and replies (start-up; not fed)
  std::size_t error_frames = 0;
  std::uint64_t deadlines_missed = 0;        // sum of skipped_periods
  std::size_t silent_ticks = 0;              // iterations of a faulted loop that sent nothing
  std::vector<SecondSenderFrame> second_sender;  // commands from another sender, in time order
};

// The longest span a replay accepts, in periods after the first host→drive
// frame (2e6: 33 min at 1 kHz, about 110 MB of ticks). The ticks are stored
// densely, so without it one line appended a day later would allocate 86
// million ticks.
inline constexpr std::int64_t kMaxReplayTicks = 2'000'000;

// How far back in time a frame may be stamped on the same interface and
// still be one run (put in time order): a kernel delivers frames out of
// order across CPUs by milliseconds (5.8 ms seen in an emulated 2-vCPU
// guest); 100 ms gives 17 times that, and more back is another run.
inline constexpr std::int64_t kMaxLogReorderNs = 100'000'000;

// Throws ReplayError naming the log when no frame is on a bus of the map or
// no host→drive frame gives the ticks; naming LOG:LINE when a timestamp goes
// back by more than kMaxLogReorderNs or a frame falls beyond kMaxReplayTicks.
TickedLog split_into_ticks(std::span<const drivers::LogRecord> records, const drivers::JointBusMap& map,
                           std::int64_t period_ns, const std::string& source);

// The bus index of a log interface, if the joint map has it.
std::optional<std::size_t> bus_of_interface(const drivers::JointMapConfig& config, const std::string& interface);

// A host→drive frame read back as a person would: which joint, what kind,
// and its fields joint-side in SI units (the map's direction, gear, offset).
struct HostFrameField {
  std::string name;   // "torque_Nm", "position_rad", "velocity_rad_s", "kp_Nm_per_rad", "kd_Nm_s_per_rad", "controlword"
  double value = 0.0;
};

struct HostFrameView {
  std::optional<std::size_t> joint;   // 0-based
  std::string kind;                   // "torque", "enter_motor_mode", "exit_motor_mode", "set_zero",
                                      // "rpdo1", "sync", "nmt", "unknown"
  std::vector<HostFrameField> fields;
  std::optional<double> torque_Nm;    // joint-side commanded torque, when the frame carries one
  double torque_resolution_Nm = 0.0;  // one code step of that torque, joint side
};

HostFrameView describe_host_frame(const drivers::CanFrame& frame, const drivers::JointBusMap& map);

// An exit-motor-mode frame, or a CiA 402 controlword that leaves operation enabled.
bool is_disable_frame(const HostFrameView& view);

// True when a drive→host frame is feedback of a joint of the map; sets joint.
bool feedback_joint(const drivers::CanFrame& frame, const drivers::JointBusMap& map, std::size_t& joint);

}  // namespace stiffrt::firmware_rt
