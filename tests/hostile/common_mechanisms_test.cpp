// The shared mechanisms the hostile table relies on, checked directly:
// strict decimal numbers, the strict YAML loader, the bounded reader and the
// streamed output file.
#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scratch_files.hpp"
#include "stiffrt/common/bounded_file.hpp"
#include "stiffrt/common/output_file.hpp"
#include "stiffrt/common/strict_number.hpp"
#include "stiffrt/common/strict_yaml.hpp"

namespace stiffrt::common {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    load_strict_yaml(yaml, "t.yaml");
  } catch (const StrictYamlError& e) {
    return e.what();
  }
  return "";
}

// Property: only plain decimal text is a number; the value is exact for
// numbers a person writes.
TEST(StrictNumber, AcceptsDecimalAndRefusesTheRest) {
  EXPECT_EQ(parse_decimal("1000"), 1000.0);
  EXPECT_EQ(parse_decimal("-2.5"), -2.5);
  EXPECT_EQ(parse_decimal("+3"), 3.0);
  EXPECT_EQ(parse_decimal("1e-3"), 0.001);
  for (const char* bad : {"0x10", "0X10", " 5", "5 ", "inf", "-inf", "nan", "1e999", "", "+", "1..2", "e5", "1e",
                          "++1", "1,5", "0x1p3"}) {
    EXPECT_FALSE(parse_decimal(bad).has_value()) << "'" << bad << "'";
  }
  EXPECT_EQ(parse_decimal_integer("-9223372036854775808"), INT64_MIN);
  EXPECT_FALSE(parse_decimal_integer("9223372036854775808").has_value());
  EXPECT_FALSE(parse_decimal_integer("1.0").has_value());
}

// Property: a repeated key is found at any depth, with both lines (1-based).
TEST(StrictYaml, DuplicateKeyNamesItsLineAndTheFirst) {
  const std::string e = error_of("a: 1\nb:\n  c: 1\n  d: [1, 2]\n  c: 2\n");
  EXPECT_NE(e.find("t.yaml: line 5: key 'c' given twice (first at line 3)"), std::string::npos) << e;
  EXPECT_NE(error_of("- {x: 1, x: 2}\n").find("key 'x' given twice"), std::string::npos);
  EXPECT_EQ(error_of("a: {x: 1}\nb: {x: 1}\n"), "");  // the same key in two mappings is fine
}

TEST(StrictYaml, RefusesSecondDocumentsNullValuesAndDeepNesting) {
  EXPECT_NE(error_of("a: 1\n---\nb: 2\n").find("a second YAML document"), std::string::npos);
  EXPECT_EQ(error_of("---\na: 1\n"), "");  // one document with its start marker
  EXPECT_NE(error_of("a:\n").find("line 1: key 'a' has no value"), std::string::npos);
  EXPECT_NE(error_of("a: ~\n").find("has no value"), std::string::npos);
  EXPECT_NE(error_of("a: null\n").find("has no value"), std::string::npos);
  EXPECT_NE(error_of("a: [1, ~]\n").find("empty (null) list item"), std::string::npos);
  EXPECT_NE(error_of("a: " + std::string(65, '[') + std::string(65, ']') + "\n").find("nesting deeper"),
            std::string::npos);
  EXPECT_EQ(error_of("a: " + std::string(60, '[') + std::string(60, ']') + "\n"), "");
  EXPECT_EQ(error_of("a: '[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[['\n"), "");  // quoted
}

// yaml-cpp 0.7's LoadAll loops for ever on a token that cannot start a
// node in block context (it yields a null document without consuming it):
// a lone ',' grew the fuzzer by about 200 MB/s. Each of these must come back
// as one error with its line and column, in bounded time and memory (ctest's
// timeout is the bound; before the fix each ran until the allocator failed).
TEST(StrictYaml, StuckTokensAreErrorsNotEndlessDocuments) {
  for (const char* bad : {",", ",a", "- a\n,", "!x ,", "---\n,", "a: 1\n---\nb: 2\n,"}) {
    const std::string e = error_of(bad);
    EXPECT_NE(e.find("t.yaml: line"), std::string::npos) << "'" << bad << "': " << e;
    EXPECT_NE(e.find("column"), std::string::npos) << "'" << bad << "': " << e;
  }
  EXPECT_NE(error_of(",").find("line 1, column 1: not valid YAML"), std::string::npos) << error_of(",");
  EXPECT_NE(error_of("a:\n  - 1\n,\n").find("line 3, column 1"), std::string::npos) << error_of("a:\n  - 1\n,\n");
}

// Anchors and aliases are refused on the event stream, before any tree is
// built: a nine-level alias tree expands to 10^9 nodes when walked or handed
// on as text (the `simulation` section is), and no config needs them.
TEST(StrictYaml, RefusesAnchorsAndAliasesWithLineAndColumn) {
  EXPECT_NE(error_of("a: &x 1\nb: 2\n").find("line 1, column 4: a YAML anchor"), std::string::npos)
      << error_of("a: &x 1\nb: 2\n");
  EXPECT_NE(error_of("a: 1\nb: *x\n").find("line 2"), std::string::npos);
  std::string bomb = "l0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    const std::string n = std::to_string(i);
    bomb.append("l").append(n).append(": &a").append(n).append(" [");
    for (int k = 0; k < 10; ++k) bomb.append(k == 0 ? "*a" : ", *a").append(std::to_string(i - 1));
    bomb.append("]\n");
  }
  EXPECT_NE(error_of(bomb).find("line 1, column 5: a YAML anchor (&a0)"), std::string::npos) << error_of(bomb);
  // Block nesting is bounded like flow nesting: "- - - ..." nests two
  // characters per level, and yaml-cpp recurses once per level.
  std::string dashes;
  for (int i = 0; i < 100000; ++i) dashes += "- ";
  EXPECT_NE(error_of(dashes + "x\n").find("nesting deeper than 64"), std::string::npos);
  EXPECT_NE(error_of("a: 1\n---\nb: 2\n").find("line 2: a second YAML document"), std::string::npos)
      << error_of("a: 1\n---\nb: 2\n");
}

TEST(StrictYaml, QuotedScalarsAreNotNumbers) {
  const YAML::Node n = load_strict_yaml("a: \"1000\"\nb: '5'\nc: 1000\nd: 0x7FF\ne: .inf\n", "t.yaml");
  EXPECT_TRUE(is_quoted(n["a"]));
  EXPECT_FALSE(yaml_number(n["a"]).has_value());
  EXPECT_FALSE(yaml_number(n["b"]).has_value());
  EXPECT_EQ(yaml_number(n["c"]), 1000.0);
  EXPECT_EQ(yaml_integer(n["d"]), 0x7FF);
  EXPECT_FALSE(yaml_number(n["d"]).has_value());
  EXPECT_FALSE(yaml_number(n["e"]).has_value());
  // emit_yaml keeps the quoting, so a section handed on as text stays strict.
  const YAML::Node again = load_strict_yaml(emit_yaml(n), "t2.yaml");
  EXPECT_TRUE(is_quoted(again["a"]));
  EXPECT_FALSE(is_quoted(again["c"]));
}

struct TempDir {
  std::string path = ::testing::TempDir() + "/common_mech_" + std::to_string(::getpid());
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() { std::filesystem::remove_all(path); }
};

std::string read_error(const std::string& path, std::size_t cap) {
  try {
    read_bounded_file(path, cap, "config file");
  } catch (const FileReadError& e) {
    return e.what();
  }
  return "";
}

// Property: the cap is exact (a file of cap bytes reads whole, one more is
// refused naming the cap), and non-regular files are refused by kind
// without blocking (a FIFO with no writer returns at once).
TEST(BoundedFile, CapIsExactAndNonRegularFilesAreNamed) {
  TempDir d;
  const std::string f = d.path + "/f.yaml";
  std::ofstream(f) << std::string(100, 'x');
  EXPECT_EQ(read_bounded_file(f, 100, "config file"), std::string(100, 'x'));
  EXPECT_NE(read_error(f, 99).find("100 bytes is larger than the 99 bytes cap"), std::string::npos) << read_error(f, 99);
  const std::string fifo = d.path + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(read_error(fifo, 1000).find("is a FIFO"), std::string::npos);
  EXPECT_NE(read_error(d.path, 1000).find("is a directory"), std::string::npos);
  EXPECT_NE(read_error("/dev/zero", 1000).find("is a character device"), std::string::npos);
  const std::string link = d.path + "/zero.yaml";
  std::filesystem::create_symlink("/dev/zero", link);
  EXPECT_NE(read_error(link, 1000).find("is a character device"), std::string::npos);
  EXPECT_NE(read_error(d.path + "/missing", 1000).find("cannot open config file: file not found"), std::string::npos);
  EXPECT_EQ(regular_file_problem(f), "");
  EXPECT_EQ(regular_file_problem(fifo), "is a FIFO (named pipe)");
}

using stiffrt::test_support::slurp;

// The temporaries (".NAME.tmp.PID.N") in dir, with what they hold.
std::vector<std::string> temporaries_in(const std::string& dir) {
  std::vector<std::string> held;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".") && name.find(".tmp.") != std::string::npos) held.push_back(slurp(e.path()));
  }
  return held;
}

// Property: appended bytes are on disk (in the temporary) as they are
// appended, the name keeps its earlier content until commit, and commit
// makes the name hold everything appended and committed, in order.
TEST(OutputFile, AppendsStreamToTheTemporaryAndOnlyCommitReplacesTheName) {
  TempDir d;
  const std::string f = d.path + "/map.csv";
  std::ofstream(f) << "earlier\n";
  {
    OutputFile out(f, "--out");
    out.append("x,y\n");
    out.append("1,2\n");
    EXPECT_EQ(slurp(f), "earlier\n");
    EXPECT_EQ(temporaries_in(d.path), std::vector<std::string>{"x,y\n1,2\n"});
    out.commit("3,4\n");
  }
  EXPECT_EQ(slurp(f), "x,y\n1,2\n3,4\n");
  EXPECT_TRUE(temporaries_in(d.path).empty());
}

// Property: an output given up before its commit (an exception, a stop that
// never commits) leaves the name as it was and no temporary.
TEST(OutputFile, UncommittedAppendsLeaveTheNameAsItWas) {
  TempDir d;
  const std::string f = d.path + "/map.csv";
  std::ofstream(f) << "earlier\n";
  {
    OutputFile out(f, "--out");
    out.append(std::string(100000, 'r'));
  }
  EXPECT_EQ(slurp(f), "earlier\n");
  EXPECT_TRUE(temporaries_in(d.path).empty());
  const std::string fresh = d.path + "/new.csv";
  { OutputFile(fresh, "--out").append("x\n"); }
  EXPECT_FALSE(std::filesystem::exists(fresh));
}

// Property: a failed append is an OutputError naming the flag, the path and
// the errno text, and the output is done after it (a later append or commit
// is refused, not written after the hole).
TEST(OutputFile, AFailedAppendNamesThePathAndEndsTheOutput) {
  OutputFile out("/dev/full", "--out");
  try {
    out.append("x,y\n");
    FAIL() << "an append to /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out /dev/full: write failed: No space left on device"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(out.append("1,2\n"), OutputError);
  EXPECT_THROW(out.commit(""), OutputError);
}

// Property: where no temporary can be made beside the name (a directory the
// user may not write) and the file is written over itself, appends are held
// until the commit: a run killed before it (here: _exit, no destructor)
// leaves the earlier file whole, not a shorter one that looks complete. Run
// as `nobody` in a child, since root may create files anywhere.
TEST(OutputFile, WrittenOverItselfTheAppendsWaitForTheCommit) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to become nobody";
  TempDir d;
  ::chmod(d.path.c_str(), 0755);
  const std::string f = d.path + "/map.csv";
  std::ofstream(f) << "earlier\n";
  ::chmod(f.c_str(), 0666);
  const auto as_nobody = [&f](bool commit) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (::setgroups(0, nullptr) != 0 || ::setresgid(65534, 65534, 65534) != 0 || ::setresuid(65534, 65534, 65534) != 0) {
        ::_exit(10);
      }
      try {
        OutputFile* out = new OutputFile(f, "--out");  // never deleted: a kill runs no destructor
        out->append("x,y\n");
        out->append("1,2\n");
        if (slurp(f) != "earlier\n") ::_exit(11);
        if (commit) out->commit("3,4\n");
      } catch (...) {
        ::_exit(12);
      }
      ::_exit(0);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(as_nobody(false), 0);
  EXPECT_EQ(slurp(f), "earlier\n");
  ASSERT_EQ(as_nobody(true), 0);
  EXPECT_EQ(slurp(f), "x,y\n1,2\n3,4\n");
  EXPECT_TRUE(temporaries_in(d.path).empty());
}

// Property: written in place (a FIFO), a reader gets each append when it is
// made, before the commit.
TEST(OutputFile, AFifoReaderGetsEachAppendBeforeTheCommit) {
  TempDir d;
  const std::string fifo = d.path + "/rows.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int rd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(rd, 0);
  const auto read_some = [rd] {
    pollfd p{rd, POLLIN, 0};
    EXPECT_EQ(::poll(&p, 1, -1), 1);  // no clock: blocks until bytes are there
    char buf[256];
    const ssize_t n = ::read(rd, buf, sizeof buf);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  };
  {
    OutputFile out(fifo, "--out");
    out.append("x,y\n");
    EXPECT_EQ(read_some(), "x,y\n");
    out.append("1,2\n");
    EXPECT_EQ(read_some(), "1,2\n");
    out.commit("3,4\n");
    EXPECT_EQ(read_some(), "3,4\n");
  }
  ::close(rd);
}

}  // namespace
}  // namespace stiffrt::common
