// `stiffrt command`: sends one operator command to a running `stiffrt` on the
// LCM command channel (<prefix>COMMAND), the way the runtime accepts it:
//   - with a key file (--key-file, or lcm.command_key_file of --config): a
//     signed_command (HMAC-SHA256, counter = this host's CLOCK_REALTIME in ns)
//     over the multicast route, to a runtime on this host or another;
//   - without: an unsigned command over loopback, which only a runtime on
//     this host accepts (lcm.command_unsigned_from_loopback).
// It writes the LCM small-message datagram itself so that it can choose the
// interface. Exit codes: 0 sent, 1 not sent (socket error, or no runtime seen
// within --wait-for-runtime), 2 bad input.
#include <time.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <stiffrt_lcm/command.hpp>
#include <stiffrt_lcm/event.hpp>
#include <string>
#include <vector>

#include "flags.hpp"
#include "stiffrt/common/strict_number.hpp"
#include "stiffrt/firmware_rt/telemetry/channels.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"
#include "stiffrt/firmware_rt/telemetry/command_auth.hpp"
#include "stiffrt/firmware_rt/telemetry/command_socket.hpp"
#include "stiffrt/firmware_rt/telemetry/lcm_datagram.hpp"
#include "subcommands.hpp"

namespace stiffrt::firmware_rt::app {
namespace {

constexpr int kExitNotSent = 1;

const std::vector<FlagSpec>& command_flags() {
  static const std::vector<FlagSpec> spec = {
      {"--config", "FILE", "the runtime's config: lcm.url, lcm.channel_prefix, lcm.command_key_file"},
      {"--lcm-url", "URL", "udpm://GROUP:PORT?ttl=N (instead of, or overriding, the config's lcm.url)"},
      {"--channel-prefix", "P", "channel prefix without --config (default STIFFRT_)"},
      {"--key-file", "FILE", "sign with a key of FILE (mode 0600, owned by you; overrides the config's)"},
      {"--key-id", "ID", "the key of the key file to sign with (default: its first)"},
      {"--unsigned", "", "send unsigned over loopback even when a key file is known"},
      {"--counter", "N", "signed: this counter instead of the clock's ns (testing a replay)"},
      {"--set-stiffness", "K", "Kc as m*m numbers, row by row, comma-separated [N/m | N·m/rad]"},
      {"--set-direction", "D", "disturbance direction as m numbers, comma-separated"},
      {"--request-mode", "MODE", "hold, active or shutdown"},
      {"--reset", "", "leave fault (to hold)"},
      {"--seq", "N", "the command's seq (default: the clock's ns)"},
      {"--wait-for-runtime", "S", "first wait up to S seconds for the runtime's <prefix>TIMING on the group"},
      {"--help", "", "this text"},
  };
  return spec;
}

std::string usage() {
  return "usage: stiffrt command (--config FILE | --lcm-url URL [--channel-prefix P])\n"
         "                       [--key-file FILE [--key-id ID] | --unsigned] [--wait-for-runtime S]\n"
         "                       (--set-stiffness K | --set-direction D | --request-mode MODE | --reset)\n\n"
         "Sends one command to a running stiffrt. Signed (a key file given or configured): over the\n"
         "multicast route, accepted from any host whose key the runtime holds. Unsigned: over\n"
         "loopback, accepted only by a runtime on this host (docs/deployment.md, \"Who may command\n"
         "the robot\").\n\nflags:\n" +
         flags_usage(command_flags()) + "\nexit codes: 0 sent, 1 not sent, 2 bad input\n";
}

std::int64_t realtime_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

std::vector<double> parse_list(const std::string& flag, const std::string& text) {
  std::vector<double> values;
  std::istringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    const auto v = common::parse_decimal(item);
    if (!v || !std::isfinite(*v)) throw UsageError(flag + ": '" + item + "' is not a finite decimal number");
    values.push_back(*v);
  }
  if (values.empty()) throw UsageError(flag + ": expected comma-separated numbers");
  return values;
}

std::int64_t parse_count(const std::string& flag, const std::string& text) {
  const std::int64_t v = common::parse_decimal_integer(text).value_or(-1);
  if (v < 1) throw UsageError(flag + ": '" + text + "' is not an integer >= 1");
  return v;
}

stiffrt_lcm::command build_command(const Flags& flags) {
  const int kinds = flags.has("--set-stiffness") + flags.has("--set-direction") + flags.has("--request-mode") +
                    flags.has("--reset");
  if (kinds != 1) throw UsageError("give exactly one of --set-stiffness, --set-direction, --request-mode, --reset");
  stiffrt_lcm::command c;
  c.seq = flags.has("--seq") ? parse_count("--seq", flags.value("--seq")) : realtime_ns();
  c.m = 0;
  c.mode = 0;
  if (flags.has("--set-stiffness")) {
    const auto k = parse_list("--set-stiffness", flags.value("--set-stiffness"));
    const auto m = static_cast<int>(std::lround(std::sqrt(static_cast<double>(k.size()))));
    if (m < 1 || m > 6 || static_cast<std::size_t>(m * m) != k.size()) {
      throw UsageError("--set-stiffness: " + std::to_string(k.size()) + " numbers; expected m*m for m in 1..6");
    }
    c.kind = stiffrt_lcm::command::KIND_SET_STIFFNESS;
    c.m = m;
    c.stiffness.assign(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(m)));
    for (int i = 0; i < m * m; ++i) c.stiffness[static_cast<std::size_t>(i / m)][static_cast<std::size_t>(i % m)] = k[static_cast<std::size_t>(i)];
    c.direction.assign(static_cast<std::size_t>(m), 0.0);
  } else if (flags.has("--set-direction")) {
    c.direction = parse_list("--set-direction", flags.value("--set-direction"));
    if (c.direction.size() > 6) throw UsageError("--set-direction: more than 6 numbers");
    c.kind = stiffrt_lcm::command::KIND_SET_DISTURBANCE_DIRECTION;
    c.m = static_cast<int>(c.direction.size());
    c.stiffness.assign(c.direction.size(), std::vector<double>(c.direction.size(), 0.0));
  } else if (flags.has("--request-mode")) {
    const std::string mode = flags.value("--request-mode");
    c.kind = stiffrt_lcm::command::KIND_REQUEST_MODE;
    if (mode == "hold") c.mode = stiffrt_lcm::event::MODE_HOLD;
    else if (mode == "active") c.mode = stiffrt_lcm::event::MODE_ACTIVE;
    else if (mode == "shutdown") c.mode = stiffrt_lcm::event::MODE_SHUTDOWN;
    else throw UsageError("--request-mode: '" + mode + "'; expected hold, active or shutdown");
  } else {
    c.kind = stiffrt_lcm::command::KIND_RESET;
  }
  return c;
}

// Waits for one datagram of the runtime's TIMING channel on the group.
bool runtime_seen(const UdpmAddress& address, const std::string& timing_channel, double wait_s) {
  CommandSocket listener(address);
  timespec start{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  for (;;) {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double elapsed_s = static_cast<double>(now.tv_sec - start.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - start.tv_nsec);
    if (elapsed_s >= wait_s) return false;
    CommandDatagram d;
    if (!listener.receive(static_cast<int>(std::ceil((wait_s - elapsed_s) * 1000.0)), d)) continue;
    const LcmDatagram parsed = parse_lcm_datagram(d.bytes);
    if (parsed.verdict == DatagramVerdict::kMessage && parsed.channel == timing_channel) return true;
  }
}

int send_command(const std::vector<std::string>& args) {
  Flags flags;
  std::string url = LcmConfig{}.url, prefix = LcmConfig{}.channel_prefix, key_file;
  stiffrt_lcm::command command;
  try {
    flags = parse_flags(args, command_flags());
    if (flags.has("--help")) {
      std::cout << usage();
      return kExitOk;
    }
    if (!flags.has("--config") && !flags.has("--lcm-url")) throw UsageError("give --config FILE or --lcm-url URL");
    if (flags.has("--config") && flags.has("--channel-prefix")) {
      throw UsageError("--channel-prefix is for use without --config (the config has lcm.channel_prefix)");
    }
    if (flags.has("--unsigned") && (flags.has("--key-file") || flags.has("--key-id") || flags.has("--counter"))) {
      throw UsageError("--unsigned excludes --key-file, --key-id and --counter");
    }
    command = build_command(flags);
  } catch (const UsageError& e) {
    std::cerr << "stiffrt command: error: " << e.what() << " (try stiffrt command --help)\n";
    return kExitUsage;
  }
  try {
    if (flags.has("--config")) {
      const RuntimeConfig config = load_runtime_config(flags.value("--config"));
      url = config.lcm.url;
      prefix = config.lcm.channel_prefix;
      key_file = config.lcm.command_key_file;
    }
    if (flags.has("--lcm-url")) url = flags.value("--lcm-url");
    if (flags.has("--channel-prefix")) prefix = flags.value("--channel-prefix");
    if (flags.has("--key-file")) key_file = flags.value("--key-file");
    if (flags.has("--unsigned")) key_file.clear();
    std::string why;
    const auto address = parse_udpm_url(url, why);
    if (!address) throw UsageError(why);
    const ChannelNames channels = ChannelNames::with_prefix(prefix);
    std::vector<std::uint8_t> payload(static_cast<std::size_t>(command.getEncodedSize()));
    command.encode(payload.data(), 0, static_cast<int>(payload.size()));
    std::string how = "unsigned, via loopback";
    if (!key_file.empty()) {
      const auto keys = load_command_keys(key_file);
      const CommandKey* key = &keys.front();
      if (flags.has("--key-id")) {
        key = nullptr;
        for (const auto& k : keys) {
          if (k.id == flags.value("--key-id")) key = &k;
        }
        if (key == nullptr) throw UsageError("--key-id '" + flags.value("--key-id") + "' is not in " + key_file);
      }
      const std::int64_t counter = flags.has("--counter") ? parse_count("--counter", flags.value("--counter")) : realtime_ns();
      payload = encode_signed_command(*key, channels.command, counter, payload);
      how = "signed with key '" + key->id + "', counter " + std::to_string(counter);
    }
    if (flags.has("--wait-for-runtime")) {
      const double wait_s = parse_positive_number("--wait-for-runtime", flags.value("--wait-for-runtime"), 3600.0);
      if (!runtime_seen(*address, channels.timing, wait_s)) {
        std::cerr << "stiffrt command: no " << channels.timing << " on " << url << " within " << wait_s
                  << " s: is the runtime running with this lcm.url and prefix? (not sent)\n";
        return kExitNotSent;
      }
    }
    const auto datagram = encode_lcm_small_message(static_cast<std::uint32_t>(command.seq), channels.command, payload);
    if (const std::string error = send_to_group(*address, datagram, key_file.empty()); !error.empty()) {
      std::cerr << "stiffrt command: error: sending to " << url << ": " << error << " (not sent)\n";
      return kExitNotSent;
    }
    std::cout << "stiffrt command: sent seq " << command.seq << " on " << channels.command << " (" << how << ")\n";
    return kExitOk;
  } catch (const UsageError& e) {
    std::cerr << "stiffrt command: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "stiffrt command: error: " << e.what() << "\n";
    return kExitUsage;
  }
}

const bool kRegistered =
    register_subcommand({"command", "send one operator command to a running stiffrt (signed or local)", send_command});

}  // namespace
}  // namespace stiffrt::firmware_rt::app
