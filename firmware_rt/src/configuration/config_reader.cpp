#include "configuration/config_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "stiffrt/common/strict_yaml.hpp"
#include "stiffrt/firmware_rt/configuration/runtime_config.hpp"

namespace stiffrt::firmware_rt::detail {

namespace {
std::string format_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

std::string describe(const Range& r) {
  std::string text = "a number in ";
  text += r.min_inclusive ? "[" : "(";
  text += format_number(r.min) + ", " + format_number(r.max);
  text += r.max_inclusive ? "]" : ")";
  return text;
}

void ConfigReader::fail(const std::string& path, const std::string& problem, const std::string& expected) const {
  throw ConfigError(file_ + ": " + (path.empty() ? "(top level)" : path) + ": " + problem + "; expected " + expected);
}

std::string ConfigReader::join(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string ConfigReader::show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  std::string text = out.c_str();
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

void ConfigReader::require_map(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(path, "got " + show(node), "a mapping of keys");
}

void ConfigReader::only_keys(const YAML::Node& map, const std::string& path,
                             std::initializer_list<std::string_view> allowed) const {
  // Repeated keys never get here: common::load_strict_yaml refuses them for
  // the whole tree, with their lines.
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    bool known = false;
    for (auto a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(join(path, key), "unknown key", "one of: " + list);
    }
  }
}

double ConfigReader::to_number(const YAML::Node& node, const std::string& path, const std::string& expected) const {
  // A quoted "1000" is a string; .nan/.inf and hexadecimal are not what a
  // person means by a physical quantity (common::yaml_number).
  if (common::is_quoted(node)) fail(path, "a quoted string, not a number: got \"" + node.Scalar() + "\"", expected);
  const std::optional<double> value = common::yaml_number(node);
  if (!value) {
    double loose = 0.0;
    if (node.IsScalar() && YAML::convert<double>::decode(node, loose) && !std::isfinite(loose)) {
      fail(path, "not finite: got " + show(node), expected);
    }
    fail(path, "wrong type: got " + show(node), expected);
  }
  return *value;
}

double ConfigReader::number(const YAML::Node& map, const std::string& parent, std::string_view key,
                            std::optional<double> fallback, Range range) const {
  const std::string path = join(parent, key);
  const YAML::Node node = map[std::string(key)];
  if (!node.IsDefined() || node.IsNull()) {
    if (!fallback) fail(path, "missing required key", describe(range));
    return *fallback;
  }
  const double v = to_number(node, path, describe(range));
  const bool low_ok = range.min_inclusive ? v >= range.min : v > range.min;
  const bool high_ok = range.max_inclusive ? v <= range.max : v < range.max;
  if (!low_ok || !high_ok) fail(path, "out of range: got " + show(node), describe(range));
  return v;
}

long long ConfigReader::integer(const YAML::Node& map, const std::string& parent, std::string_view key,
                                std::optional<long long> fallback, long long min, long long max) const {
  const std::string path = join(parent, key);
  const std::string expected = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const YAML::Node node = map[std::string(key)];
  if (!node.IsDefined() || node.IsNull()) {
    if (!fallback) fail(path, "missing required key", expected);
    return *fallback;
  }
  if (common::is_quoted(node)) fail(path, "a quoted string, not a number: got \"" + node.Scalar() + "\"", expected);
  const std::optional<std::int64_t> parsed = common::yaml_integer(node);
  if (!parsed) fail(path, "wrong type: got " + show(node), expected);
  const long long v = *parsed;
  if (v < min || v > max) fail(path, "out of range: got " + show(node), expected);
  return v;
}

bool ConfigReader::boolean(const YAML::Node& map, const std::string& parent, std::string_view key,
                           bool fallback) const {
  const std::string path = join(parent, key);
  const YAML::Node node = map[std::string(key)];
  if (!node.IsDefined() || node.IsNull()) return fallback;
  bool v = false;
  if (!node.IsScalar() || common::is_quoted(node) || !YAML::convert<bool>::decode(node, v)) {
    fail(path, "wrong type: got " + show(node), "true or false");
  }
  return v;
}

std::string ConfigReader::string(const YAML::Node& map, const std::string& parent, std::string_view key,
                                 std::optional<std::string> fallback) const {
  const std::string path = join(parent, key);
  const YAML::Node node = map[std::string(key)];
  if (!node.IsDefined() || node.IsNull()) {
    if (!fallback) fail(path, "missing required key", "a string");
    return *fallback;
  }
  if (!node.IsScalar()) fail(path, "wrong type: got " + show(node), "a string");
  return node.Scalar();
}

std::string ConfigReader::choice(const YAML::Node& map, const std::string& parent, std::string_view key,
                                 std::string fallback, std::initializer_list<std::string_view> options) const {
  std::string list;
  for (auto o : options) list += (list.empty() ? "" : " or ") + std::string(o);
  const std::string path = join(parent, key);
  const YAML::Node node = map[std::string(key)];
  if (!node.IsDefined() || node.IsNull()) return fallback;
  if (!node.IsScalar()) fail(path, "wrong type: got " + show(node), list);
  for (auto o : options) {
    if (node.Scalar() == o) return node.Scalar();
  }
  fail(path, "unknown value " + show(node), list);
}

std::vector<double> ConfigReader::number_list(const YAML::Node& node, const std::string& path, Range range,
                                              bool allow_scalar) const {
  const std::string expected = (allow_scalar ? "a number or a list of numbers, each " : "a list of numbers, each ") +
                               describe(range);
  std::vector<double> values;
  auto check = [&](const YAML::Node& item, const std::string& item_path) {
    const double v = to_number(item, item_path, expected);
    const bool low_ok = range.min_inclusive ? v >= range.min : v > range.min;
    const bool high_ok = range.max_inclusive ? v <= range.max : v < range.max;
    if (!low_ok || !high_ok) fail(item_path, "out of range: got " + show(item), describe(range));
    values.push_back(v);
  };
  if (node.IsScalar() && allow_scalar) {
    check(node, path);
  } else if (node.IsSequence() && node.size() > 0) {
    for (std::size_t i = 0; i < node.size(); ++i) check(node[i], path + "[" + std::to_string(i) + "]");
  } else {
    fail(path, "wrong type: got " + show(node), expected);
  }
  return values;
}

}  // namespace stiffrt::firmware_rt::detail
