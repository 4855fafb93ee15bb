// Scratch files of a test process: one folder per tag and process under the
// test temp dir (pid-unique, so two suites at once never share a file), and
// whole-file read and write. Header-only.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace stiffrt::test_support {

// <TempDir>/<tag><pid>, created on first use.
inline std::string scratch_dir(const std::string& tag) {
  const std::string p = ::testing::TempDir() + "/" + tag + std::to_string(::getpid());
  std::filesystem::create_directories(p);
  return p;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` to <folder>/<name> and returns the path.
inline std::string write_file(const std::string& folder, const std::string& name, const std::string& text) {
  const std::string path = folder + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace stiffrt::test_support
