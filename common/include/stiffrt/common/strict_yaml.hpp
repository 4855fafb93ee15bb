#pragma once
#include "stiffrt/error.hpp"
// The one YAML loader every stiffrt reader uses (runtime config and its
// inline sections, joint maps, simulator configs, model YAML, analysis
// configs). yaml-cpp on its own keeps both entries of a repeated key and
// every lookup sees the first, so `faults:` written twice silently loses the
// second; it also reads only the first of several documents. The loader
// walks the whole tree once, with the Mark line numbers yaml-cpp records,
// and refuses:
//   - a key given twice in one mapping ("FILE: line 12: key 'faults' given
//     twice (first at line 4)");
//   - a second document (`---` followed by content);
//   - a key with no value (`torque_rate_Nm_s:` or `~`/null), which readers
//     would otherwise take for "absent" and fill with the default: leave the
//     key out to take the default;
//   - a key that is not a scalar, nesting deeper than kMaxYamlDepth and
//     more than kMaxYamlNodes nodes;
//   - anchors and aliases, tags (`!!str`, `!foo`, `!!python/object:...`)
//     and a token yaml-cpp cannot start a node with (which made its LoadAll
//     loop for ever): found on the event stream, before any node tree is
//     built, with line and column;
//   - a carriage return no line feed follows (CR-only line endings, which
//     yaml-cpp reads as one long line).
// Errors are StrictYamlError "<source>: line <n>: <problem>; expected <what>".
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace stiffrt::common {

inline constexpr int kMaxYamlDepth = 64;
inline constexpr std::size_t kMaxYamlNodes = 1'000'000;

class StrictYamlError : public Error {
 public:
  explicit StrictYamlError(const std::string& message) : Error(ErrorKind::kConfig, message) {}
};

// The single document in `text` (a Null node for an empty text).
YAML::Node load_strict_yaml(const std::string& text, const std::string& source);

// A scalar the user quoted ("1000" or '1000'): a string, never a number.
bool is_quoted(const YAML::Node& node);
// A plain (unquoted) scalar in strict decimal notation (strict_number.hpp),
// or nullopt: quoted, not a scalar, hexadecimal, .inf/.nan, not a number.
std::optional<double> yaml_number(const YAML::Node& node);
// Integers also in YAML's hexadecimal form (0x7FF), as CAN ids are written.
std::optional<std::int64_t> yaml_integer(const YAML::Node& node);
// A node as YAML text that keeps which scalars were quoted, so that a
// section handed on as text (the runtime config's `simulation` and inline
// `joint_bus_map`) is read by its own reader as strictly as the file was:
// yaml-cpp's emitter would write '10' back as a plain 10.
std::string emit_yaml(const YAML::Node& node);

// 1-based line of a node for messages, 0 when yaml-cpp has none.
int yaml_line(const YAML::Node& node);

}  // namespace stiffrt::common
