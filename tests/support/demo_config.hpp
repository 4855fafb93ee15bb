// The shipped 4-link demo config as text with absolute paths, so that a
// modified copy can live in a scratch folder, and the text edits the tests
// make on such copies; a fresh FIFO for the output tests. Header-only.
#pragma once
#include <sys/stat.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "scratch_files.hpp"

namespace stiffrt::test_support {

// `text` with its first `from` replaced by `to`. A `from` that is not there
// means the shipped file changed under the test: it throws rather than let
// the row test the unmodified text.
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test setup: '" + from + "' not in the text");
  return text.replace(at, from.size(), to);
}

inline std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size()) text.replace(at, from.size(), to);
  return text;
}

// config_dir/demo_4link_sim.yaml with its model and joint map paths made
// absolute (they are relative to the config's folder).
inline std::string demo_config_text(const std::string& config_dir) {
  std::string t = slurp(config_dir + "/demo_4link_sim.yaml");
  t = replace_all(t, "model: robots/", "model: " + config_dir + "/robots/");
  t = replace_all(t, "joint_bus_map: sim/", "joint_bus_map: " + config_dir + "/sim/");
  t = replace_all(t, "joint_map: sim/", "joint_map: " + config_dir + "/sim/");
  return t;
}

// A new FIFO at folder/name (whatever was there is removed first).
inline std::string make_fifo(const std::string& folder, const std::string& name) {
  const std::string path = folder + "/" + name;
  std::filesystem::remove(path);
  if (::mkfifo(path.c_str(), 0600) != 0) throw std::runtime_error("mkfifo " + path);
  return path;
}

}  // namespace stiffrt::test_support
