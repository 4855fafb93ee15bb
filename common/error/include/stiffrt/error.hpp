#pragma once
// stiffrt::Error — the one base of every start-up error (config, robot
// model, bus, LCM, RT setup, replay log, files written): a kind, the
// message people read (it names file, key, value and what was expected),
// and the same context as fields for programs (file, key, URI; empty when
// not known). The CLIs turn any Error into one line on stderr and exit 2.
// Never thrown on the 1 kHz path: the loop reports with status enums and
// counters.
//
// Header-only and dependency-free (target stiffrt::error), so that core and
// drivers can both use it without depending on each other.
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace stiffrt {

enum class ErrorKind {
  kConfig,    // a config file or section: missing key, bad value, inconsistent values
  kModel,     // a robot model (URDF/YAML) that cannot be loaded or does not validate
  kBus,       // a CAN bus that cannot be opened
  kLcm,       // LCM telemetry that cannot start
  kRtSetup,   // an enforced real-time setup step that failed
  kLog,       // a recorded CAN log that cannot be read or replayed
  kIo,        // a file the program writes (summary, CAN record)
};

constexpr std::string_view to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::kConfig: return "config";
    case ErrorKind::kModel: return "model";
    case ErrorKind::kBus: return "bus";
    case ErrorKind::kLcm: return "lcm";
    case ErrorKind::kRtSetup: return "rt_setup";
    case ErrorKind::kLog: return "log";
    case ErrorKind::kIo: return "io";
  }
  return "?";
}

// Where the error is, as far as the thrower knows.
struct ErrorContext {
  std::string file;  // the file (or "name (section)") the input came from
  std::string key;   // the key path inside it, e.g. controller.stiffness
  std::string uri;   // a bus or LCM URI
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message, ErrorContext context = {})
      : std::runtime_error(message), kind_(kind), context_(std::move(context)) {}

  ErrorKind kind() const noexcept { return kind_; }
  const ErrorContext& context() const noexcept { return context_; }
  const std::string& file() const noexcept { return context_.file; }
  const std::string& key() const noexcept { return context_.key; }
  const std::string& uri() const noexcept { return context_.uri; }

 private:
  ErrorKind kind_;
  ErrorContext context_;
};

}  // namespace stiffrt
