#include "stiffrt/common/strict_yaml.hpp"

#include <charconv>
#include <map>
#include <string_view>
#include <vector>

#include "stiffrt/common/strict_number.hpp"

namespace stiffrt::common {

namespace {

// "FILE: line N" - the form every stiffrt config error starts with.
std::string at(const std::string& source, int line) {
  std::string out = source;
  if (line > 0) {
    out += ": line ";
    out += std::to_string(line);
  }
  return out;
}

// yaml-cpp parses flow collections by recursion: a text of a million '['
// would overflow the stack before any check could run. Count flow depth
// outside quotes and comments first.
void check_flow_depth(const std::string& text, const std::string& source) {
  int depth = 0;
  int line = 1;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      if (quote == 0) continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t' || text[i - 1] == '\n')) {
      comment = true;
    } else if ((c == '"' || c == '\'') &&
               (i == 0 || std::string_view(" \t\n:[{,-").find(text[i - 1]) != std::string_view::npos)) {
      quote = c;  // a quoted scalar starts here (an apostrophe inside a word does not)
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxYamlDepth) {
        throw StrictYamlError(at(source, line) + ": nesting deeper than " + std::to_string(kMaxYamlDepth) +
                              " levels; expected a config-sized document");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

class Walker {
 public:
  explicit Walker(const std::string& source) : source_(source) {}

  void walk(const YAML::Node& node, int depth) {
    if (++nodes_ > kMaxYamlNodes) {
      throw StrictYamlError(at(source_, yaml_line(node)) + ": more than " + std::to_string(kMaxYamlNodes) +
                            " nodes (aliases expanding?); expected a config-sized document");
    }
    if (depth > kMaxYamlDepth) {
      throw StrictYamlError(at(source_, yaml_line(node)) + ": nesting deeper than " +
                            std::to_string(kMaxYamlDepth) + " levels; expected a config-sized document");
    }
    if (node.IsMap()) {
      std::map<std::string, int> seen;  // key -> line of its first use
      for (const auto& entry : node) {
        const YAML::Node& key = entry.first;
        const int line = yaml_line(key);
        if (!key.IsScalar()) {
          throw StrictYamlError(at(source_, line) + ": a mapping key that is not a plain word; expected key: value");
        }
        const auto [it, fresh] = seen.emplace(key.Scalar(), line);
        if (!fresh) {
          throw StrictYamlError(at(source_, line) + ": key '" + key.Scalar() + "' given twice (first at line " +
                                std::to_string(it->second) + "); expected each key at most once per mapping");
        }
        if (!entry.second.IsDefined() || entry.second.IsNull()) {
          throw StrictYamlError(at(source_, line) + ": key '" + key.Scalar() +
                                "' has no value (empty or null); expected a value, or leave the key out to take "
                                "its default");
        }
        walk(entry.second, depth + 1);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) {
        if (item.IsNull()) {
          throw StrictYamlError(at(source_, yaml_line(item) > 0 ? yaml_line(item) : yaml_line(node)) +
                                ": an empty (null) list item; expected a value");
        }
        walk(item, depth + 1);
      }
    }
  }

 private:
  const std::string& source_;
  std::size_t nodes_ = 0;
};

}  // namespace

namespace {
void emit_node(YAML::Emitter& out, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      out << YAML::BeginMap;
      for (const auto& kv : n) {
        out << YAML::Key;
        emit_node(out, kv.first);
        out << YAML::Value;
        emit_node(out, kv.second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      out << YAML::BeginSeq;
      for (const auto& item : n) emit_node(out, item);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (is_quoted(n)) {
        out << YAML::DoubleQuoted << n.Scalar();
      } else {
        out << n.Scalar();
      }
      break;
    default:
      out << YAML::Null;
      break;
  }
}
}  // namespace

std::string emit_yaml(const YAML::Node& node) {
  YAML::Emitter out;
  emit_node(out, node);
  return out.c_str();
}

int yaml_line(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

YAML::Node load_strict_yaml(const std::string& text, const std::string& source) {
  check_flow_depth(text, source);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    std::string where = at(source, e.mark.line >= 0 ? e.mark.line + 1 : 0);
    if (e.mark.line >= 0) where += ", column " + std::to_string(e.mark.column + 1);
    throw StrictYamlError(where + ": not valid YAML: " + e.msg + "; expected a YAML mapping");
  }
  if (docs.empty()) return YAML::Node(YAML::NodeType::Null);
  if (docs.size() > 1) {
    throw StrictYamlError(at(source, yaml_line(docs[1])) + ": a second YAML document (after `---`); expected " +
                          "one document per file");
  }
  Walker(source).walk(docs[0], 0);
  return docs[0];
}

bool is_quoted(const YAML::Node& node) { return node.IsDefined() && node.IsScalar() && node.Tag() == "!"; }

std::optional<double> yaml_number(const YAML::Node& node) {
  if (!node.IsDefined() || !node.IsScalar() || is_quoted(node)) return std::nullopt;
  return parse_decimal(node.Scalar());
}

std::optional<std::int64_t> yaml_integer(const YAML::Node& node) {
  if (!node.IsDefined() || !node.IsScalar() || is_quoted(node)) return std::nullopt;
  // YAML's own hexadecimal integers (CAN ids are written so); never in a double.
  const std::string& t = node.Scalar();
  if (t.size() > 2 && t.size() <= 18 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) {
    std::uint64_t v = 0;
    const auto [p, ec] = std::from_chars(t.data() + 2, t.data() + t.size(), v, 16);
    if (ec != std::errc() || p != t.data() + t.size() || v > static_cast<std::uint64_t>(INT64_MAX)) return std::nullopt;
    return static_cast<std::int64_t>(v);
  }
  return parse_decimal_integer(t);
}

}  // namespace stiffrt::common
