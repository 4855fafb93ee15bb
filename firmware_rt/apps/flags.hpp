#pragma once
// Strict command-line flags: `--name VALUE` or `--name=VALUE` for valued
// flags, `--name` for switches. An unknown flag, a missing value, a repeated
// flag or a stray argument is a UsageError (exit 2).
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace stiffrt::firmware_rt::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;
// The run completed, but its --record-can log lacks frames (write errors or
// ring drops): the loop went on, the record is not the whole run.
inline constexpr int kExitRecordIncomplete = 3;

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FlagSpec {
  std::string name;   // "--config"
  std::string value;  // "FILE"; empty for a switch
  std::string help;
};

class Flags {
 public:
  bool has(const std::string& name) const { return values_.contains(name); }
  const std::string& value(const std::string& name) const { return values_.at(name); }
  std::optional<std::string> get(const std::string& name) const {
    const auto it = values_.find(name);
    return it == values_.end() ? std::nullopt : std::optional<std::string>(it->second);
  }
  std::map<std::string, std::string> values_;
};

Flags parse_flags(const std::vector<std::string>& args, const std::vector<FlagSpec>& spec);
std::string flags_usage(const std::vector<FlagSpec>& spec);
// One finite number > 0 (and <= max); UsageError naming the flag otherwise.
double parse_positive_number(const std::string& flag, const std::string& text, double max);

}  // namespace stiffrt::firmware_rt::app
