#pragma once
// The start-up error of opening a bus, with a reason a caller (or a test that
// has to skip) can tell apart.
#include "stiffrt/error.hpp"
#include <stdexcept>
#include <string>

namespace stiffrt::drivers {

enum class BusOpenFailure {
  kBadUri,        // the URI does not parse, or names an unknown scheme/option
  kNoAfCan,       // the kernel has no AF_CAN (EAFNOSUPPORT): no SocketCAN at all
  kNoInterface,   // the network interface does not exist
  kSystem,        // any other failing system call (bind, setsockopt, ...)
};

class BusOpenError : public Error {
 public:
  BusOpenError(BusOpenFailure failure, const std::string& message, std::string uri = {})
      : Error(ErrorKind::kBus, message, ErrorContext{{}, {}, std::move(uri)}), failure_(failure) {}
  BusOpenFailure failure() const noexcept { return failure_; }

 private:
  BusOpenFailure failure_;
};

}  // namespace stiffrt::drivers
