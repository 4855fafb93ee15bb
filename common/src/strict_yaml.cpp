#include "stiffrt/common/strict_yaml.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <charconv>
#include <map>
#include <sstream>
#include <string_view>

#include "stiffrt/common/printable.hpp"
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

// A carriage return that no line feed follows. yaml-cpp reads CRLF but not a
// lone CR as a line break: a file saved with CR-only (classic Mac OS) line
// endings is then one line, and when it starts with a comment the whole file
// is that comment - it was reported as "file is empty". A lone CR elsewhere
// ("200\r\r\n") ends up inside a value, where no message shows it.
void check_line_endings(const std::string& text, const std::string& source) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    } else if (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) {
      throw StrictYamlError(at(source, line) + ", column " + std::to_string(i - line_start + 1) +
                            ": a carriage return (\\r) not followed by a line feed; expected LF or CRLF line "
                            "endings (a file saved with CR-only line endings reads as one line: convert it, "
                            "e.g. tr '\\r' '\\n')");
    }
  }
}

// "FILE: line N, column C" for a yaml-cpp mark.
std::string at_mark(const std::string& source, const YAML::Mark& mark) {
  std::string out = at(source, mark.line >= 0 ? mark.line + 1 : 0);
  if (mark.line >= 0 && mark.column >= 0) out += ", column " + std::to_string(mark.column + 1);
  return out;
}

// The event stream of the text, checked before any node tree is built.
//
// yaml-cpp 0.7's document loop does not always consume input: a token that
// cannot start a node in block context (a ',' at the top level, after a
// block list item, after a tag or an anchor) yields a null document and is
// left in the queue, so the next document starts at the same token again.
// YAML::LoadAll then appends null documents for ever (about 200 MB/s; the
// fuzzer's "memory growth inside LoadAll" was this, not alias expansion).
// Here every document must start beyond the previous one's start; one that
// does not is the stuck token, reported with its line and column.
//
// Also refused on the events, so that no tree is ever built for them:
// tags (`!!str 200`, `!foo`, `!!python/object:...`: yaml-cpp keeps the tag
// and hands on the text, so `!!str 200` was read as the number 200 and any
// other tag was ignored without a word; a config means plain values),
// anchors and aliases (a config has no use for them, and an alias tree
// walked or emitted as text grows exponentially with its nesting), nesting
// deeper than kMaxYamlDepth of any kind (yaml-cpp recurses per level, and
// "- - - - ..." nests block lists two characters per level), and more than
// kMaxYamlNodes nodes.
class StructureScan : public YAML::EventHandler {
 public:
  explicit StructureScan(const std::string& source) : source_(source) {}

  // Throws StrictYamlError on any of the above or on a second document.
  void scan(const std::string& text) {
    text_ = &text;
    std::istringstream in(text);
    YAML::Parser parser(in);
    int documents = 0;
    long previous_start = -1;
    // Three documents at most: the third can only tell a stuck second one
    // (reported as the stuck token) from a real one (a second document).
    while (documents < 3) {
      bool more = false;
      try {
        more = parser.HandleNextDocument(*this);
      } catch (const YAML::Exception& e) {
        throw StrictYamlError(at_mark(source_, e.mark) + ": not valid YAML: " + e.msg + "; expected a YAML mapping");
      }
      if (!more) break;
      if (document_start_.pos <= previous_start) {
        throw StrictYamlError(at_mark(source_, document_start_) +
                              ": not valid YAML: a token that cannot start a value here (a ',' outside a flow "
                              "[list] or {map}?); expected key: value");
      }
      previous_start = document_start_.pos;
      if (++documents == 2) second_start_ = document_start_;
    }
    if (documents > 1) {
      throw StrictYamlError(at(source_, second_start_.line + 1) + ": a second YAML document (after `---`); " +
                            "expected one document per file");
    }
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    document_start_ = mark;
    depth_ = 0;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { node(mark, anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw StrictYamlError(at_mark(source_, mark) +
                          ": a YAML alias (*name); expected plain values (stiffrt configs take no anchors or "
                          "aliases: write the value out)");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor, const std::string&) override {
    // yaml-cpp gives a plain scalar the tag "?" and a quoted or block one
    // "!", and also an explicit `! 200` "!": only the text tells them apart.
    if (tag != "?" && !(tag == "!" && starts_quoted_or_block(mark))) tag_error(mark, tag);
    node(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    if (tag != "?") tag_error(mark, tag);
    open(mark, anchor);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    if (tag != "?") tag_error(mark, tag);
    open(mark, anchor);
  }
  void OnMapEnd() override { --depth_; }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override { anchor_error(mark, name); }

 private:
  void node(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchor_error(mark, "");
    if (++nodes_ > kMaxYamlNodes) {
      throw StrictYamlError(at_mark(source_, mark) + ": more than " + std::to_string(kMaxYamlNodes) +
                            " nodes; expected a config-sized document");
    }
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    node(mark, anchor);
    if (++depth_ > kMaxYamlDepth) {
      throw StrictYamlError(at_mark(source_, mark) + ": nesting deeper than " + std::to_string(kMaxYamlDepth) +
                            " levels; expected a config-sized document");
    }
  }
  bool starts_quoted_or_block(const YAML::Mark& mark) const {
    if (text_ == nullptr || mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text_->size()) return false;
    const char c = (*text_)[static_cast<std::size_t>(mark.pos)];
    return c == '"' || c == '\'' || c == '|' || c == '>';
  }
  [[noreturn]] void tag_error(const YAML::Mark& mark, const std::string& tag) {
    // Shown as written: yaml-cpp expands the `!!` shorthand to its URI.
    static const std::string kCore = "tag:yaml.org,2002:";
    const std::string written = tag.rfind(kCore, 0) == 0 ? "!!" + tag.substr(kCore.size()) : tag;
    throw StrictYamlError(at_mark(source_, mark) + ": a YAML tag (" + printable(written, 60) +
                          "); expected a plain value (stiffrt configs take no tags: write 200 for a number, "
                          "\"200\" for a string)");
  }
  [[noreturn]] void anchor_error(const YAML::Mark& mark, const std::string& name) {
    throw StrictYamlError(at_mark(source_, mark) + ": a YAML anchor" + (name.empty() ? "" : " (&" + name + ")") +
                          "; expected plain values (stiffrt configs take no anchors or aliases)");
  }

  const std::string& source_;
  const std::string* text_ = nullptr;
  YAML::Mark document_start_ = YAML::Mark::null_mark();
  YAML::Mark second_start_ = YAML::Mark::null_mark();
  int depth_ = 0;
  std::size_t nodes_ = 0;
};

class Walker {
 public:
  explicit Walker(const std::string& source) : source_(source) {}

  void walk(const YAML::Node& node, int depth) {
    if (++nodes_ > kMaxYamlNodes) {
      throw StrictYamlError(at(source_, yaml_line(node)) + ": more than " + std::to_string(kMaxYamlNodes) +
                            " nodes; expected a config-sized document");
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
  check_line_endings(text, source);
  check_flow_depth(text, source);
  StructureScan(source).scan(text);  // one document, syntax, no anchors, bounded: before any tree
  YAML::Node doc;
  try {
    doc = YAML::Load(text);  // the first (and, checked above, only) document; never LoadAll
  } catch (const YAML::Exception& e) {
    throw StrictYamlError(at_mark(source, e.mark) + ": not valid YAML: " + e.msg + "; expected a YAML mapping");
  }
  if (!doc.IsDefined()) return YAML::Node(YAML::NodeType::Null);
  Walker(source).walk(doc, 0);
  return doc;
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
