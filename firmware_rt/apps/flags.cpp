#include "flags.hpp"

#include <sstream>

#include "stiffrt/common/strict_number.hpp"

namespace stiffrt::firmware_rt::app {

Flags parse_flags(const std::vector<std::string>& args, const std::vector<FlagSpec>& spec) {
  Flags flags;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string name = args[i];
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); name.starts_with("--") && eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const FlagSpec* found = nullptr;
    for (const auto& s : spec) {
      if (s.name == name) found = &s;
    }
    if (found == nullptr) {
      throw UsageError(name.starts_with("-") ? "unknown flag '" + name + "'" : "unexpected argument '" + name + "'");
    }
    if (flags.has(name)) throw UsageError("flag " + name + " given twice");
    if (found->value.empty()) {
      if (inline_value) throw UsageError("flag " + name + " takes no value, got '" + *inline_value + "'");
      flags.values_[name] = "";
      continue;
    }
    if (inline_value) {
      flags.values_[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      flags.values_[name] = args[++i];
    } else {
      throw UsageError("flag " + name + " needs a value (" + found->value + ")");
    }
    if (flags.values_[name].empty()) throw UsageError("flag " + name + " needs a non-empty value (" + found->value + ")");
  }
  return flags;
}

std::string flags_usage(const std::vector<FlagSpec>& spec) {
  std::ostringstream os;
  for (const auto& s : spec) {
    std::string left = "  " + s.name + (s.value.empty() ? "" : " " + s.value);
    if (left.size() < 26) left.resize(26, ' ');
    os << left << " " << s.help << "\n";
  }
  return os.str();
}

double parse_positive_number(const std::string& flag, const std::string& text, double max) {
  // Strict decimal: stod would take "0x10" as 16 and " 5" as 5.
  const std::optional<double> v = common::parse_decimal(text);
  if (!v || *v <= 0.0 || *v > max) {
    std::ostringstream os;
    os << flag << ": got '" << text << "'; expected a decimal number > 0 and <= " << max;
    throw UsageError(os.str());
  }
  return *v;
}

}  // namespace stiffrt::firmware_rt::app
