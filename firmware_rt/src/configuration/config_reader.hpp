#pragma once
// Strict typed access to a YAML tree for the runtime config. Every failure
// throws ConfigError "<file>: <key.path>: <problem>; expected <what>" so the
// user can find and fix the line without reading code.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace stiffrt::firmware_rt::detail {

struct Range {
  double min;
  double max;
  bool min_inclusive = true;
  bool max_inclusive = true;
};

class ConfigReader {
 public:
  explicit ConfigReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem, const std::string& expected) const;

  static std::string join(const std::string& parent, std::string_view key);
  static std::string show(const YAML::Node& node);  // value as the user wrote it (short)

  // The section must be a mapping (or absent when optional) and hold only `allowed` keys.
  void require_map(const YAML::Node& node, const std::string& path) const;
  void only_keys(const YAML::Node& map, const std::string& path, std::initializer_list<std::string_view> allowed) const;

  // Missing key: default if given, else "missing required key".
  double number(const YAML::Node& map, const std::string& parent, std::string_view key, std::optional<double> fallback,
                Range range) const;
  long long integer(const YAML::Node& map, const std::string& parent, std::string_view key,
                    std::optional<long long> fallback, long long min, long long max) const;
  bool boolean(const YAML::Node& map, const std::string& parent, std::string_view key, bool fallback) const;
  std::string string(const YAML::Node& map, const std::string& parent, std::string_view key,
                     std::optional<std::string> fallback) const;
  std::string choice(const YAML::Node& map, const std::string& parent, std::string_view key, std::string fallback,
                     std::initializer_list<std::string_view> options) const;
  // A single number or a list of numbers, each within range.
  std::vector<double> number_list(const YAML::Node& node, const std::string& path, Range range, bool allow_scalar) const;

  const std::string& file() const { return file_; }

 private:
  double to_number(const YAML::Node& node, const std::string& path, const std::string& expected) const;
  std::string file_;
};

std::string describe(const Range& r);

}  // namespace stiffrt::firmware_rt::detail
