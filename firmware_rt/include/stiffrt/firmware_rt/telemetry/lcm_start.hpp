#pragma once
// Starting LCM with a diagnosis: when the LCM instance cannot be created the
// message says exactly why and how to fix it (most often: no multicast route
// for udpm), and the config (lcm.allow_without_telemetry) decides whether the
// runtime goes on without telemetry.
#include "stiffrt/error.hpp"
#include <lcm/lcm-cpp.hpp>

#include <memory>
#include <stdexcept>
#include <string>

namespace stiffrt::firmware_rt {

struct LcmConfig;

class TelemetryStartError : public Error {
 public:
  explicit TelemetryStartError(const std::string& message, ErrorContext context = {})
      : Error(ErrorKind::kLcm, message, std::move(context)) {}
};

struct LcmStart {
  std::unique_ptr<lcm::LCM> lcm;  // null when running without telemetry
  std::string warning;            // why it is null (printed once at start-up)
};

// Throws TelemetryStartError unless config.allow_without_telemetry.
LcmStart start_lcm(const LcmConfig& config);

// The text of /proc/net/route has a route that carries 224.0.0.0/4
// (a multicast route or a default route).
bool routes_cover_multicast(const std::string& proc_net_route);

// Cause and fix for a failed lcm::LCM(url); route_table is /proc/net/route.
std::string explain_lcm_failure(const std::string& url, const std::string& route_table);

}  // namespace stiffrt::firmware_rt
