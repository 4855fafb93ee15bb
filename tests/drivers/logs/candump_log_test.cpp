// candump -l log format: parsing (against hand-written expectations), exact
// round trip, malformed lines with file:line and reason, and interoperability
// with can-utils' log2asc.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/logs/candump_log.hpp"

using namespace stiffrt::drivers;

namespace {
CanFrame make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, std::int64_t ts_ns = 0) {
  CanFrame f;
  f.id = id;
  f.timestamp_ns = ts_ns;
  f.len = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (auto b : bytes) f.data[i++] = b;
  return f;
}
}  // namespace

TEST(CandumpParse, StandardFrameFromTheFormatDescription) {
  const ParsedLine p = parse_candump_line("(1436509053.850870) can0 123#DEADBEEF");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_EQ(p.frame.timestamp_ns, 1436509053850870000LL);
  EXPECT_EQ(p.interface, "can0");
  EXPECT_EQ(p.frame.id, 0x123u);
  EXPECT_FALSE(p.frame.extended);
  ASSERT_EQ(p.frame.len, 4);
  EXPECT_EQ(p.frame.data[0], 0xDE);
  EXPECT_EQ(p.frame.data[3], 0xEF);
  EXPECT_EQ(p.direction, Direction::kUnknown);
}

TEST(CandumpParse, ExtendedRtrFdErrorAndDirection) {
  ParsedLine p = parse_candump_line("(1.000001) can0 12345678#R");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_TRUE(p.frame.extended);
  EXPECT_TRUE(p.frame.rtr);
  EXPECT_EQ(p.frame.id, 0x12345678u);
  EXPECT_EQ(p.frame.len, 0);

  p = parse_candump_line("(1.000001) can0 123#R7");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_TRUE(p.frame.rtr);
  EXPECT_EQ(p.frame.len, 7);

  p = parse_candump_line("(1.000001) can0 123##1112233");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_TRUE(p.frame.fd);
  EXPECT_EQ(p.frame.fd_flags, kFdFlagBrs);
  ASSERT_EQ(p.frame.len, 3);
  EXPECT_EQ(p.frame.data[0], 0x11);
  EXPECT_EQ(p.frame.data[2], 0x33);

  p = parse_candump_line("(1.000001) can0 20000080#0000000000000000");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_TRUE(p.frame.error);
  EXPECT_FALSE(p.frame.extended);
  EXPECT_EQ(p.frame.id, 0x80u);
  EXPECT_EQ(p.frame.len, 8);

  p = parse_candump_line("(1.000001) can0 5AA# T");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_EQ(p.frame.len, 0);
  EXPECT_EQ(p.direction, Direction::kTx);
  p = parse_candump_line("(1.000001) can0 5AA#01 R");
  ASSERT_EQ(p.kind, LineKind::kFrame) << p.error;
  EXPECT_EQ(p.direction, Direction::kRx);
}

TEST(CandumpParse, LinesNotStartingWithAParenthesisAreComments) {
  for (const char* line : {"", "# recorded on the bench", "   (1.000000) can0 123#00", "hello"}) {
    EXPECT_EQ(parse_candump_line(line).kind, LineKind::kComment) << line;
  }
}

// Property: the line parser never allocates, whatever the line (its header
// says so; every field step works on views of the line). Each kind of line
// and each step's refusal once, under the allocation counter.
TEST(CandumpParse, ParsingAnyLineDoesNotAllocate) {
  static constexpr std::string_view kLines[] = {
      "(1436509053.850870) can0 123#DEADBEEF",     "(1436509053.850870) can0 12345678#01.02 T",
      "(1436509053.850870) can0 124##5112233 R",    "(1436509053.850870) can0 123#R4",
      "(1436509053.850870) can0 20000040#0000000000000000", "# a comment",
      "(1436509053.85087) can0 123#00",             "(1436509053.850870) can0 12#00",
      "(1436509053.850870) can0 123##9",            "(1436509053.850870) can0 123#0",
      "(1436509053.850870) averyverylonginterfacename 123#00", "(1436509053.850870) can0 123#00 X",
      "(1436509053.850870) can0 12345#00",          "(1436509053.850870) can0 123#00_1",
  };
  std::size_t frames = 0, errors = 0;
  stiffrt::test::AllocationCounter counter;
  for (const std::string_view line : kLines) {
    const ParsedLine p = parse_candump_line(line);
    frames += p.kind == LineKind::kFrame;
    errors += p.kind == LineKind::kError;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(frames, 5u);
  EXPECT_EQ(errors, 8u);
}

TEST(CandumpParse, MalformedLinesAreRejectedWithAReason) {
  const char* bad[] = {
      "(",
      "(1436509053) can0 123#00",
      "(1436509053.85087) can0 123#00",
      "(1436509053.850870 can0 123#00",
      "(1436509053.850870)can0 123#00",
      "(1.000000) can0",
      "(1.000000) can0 123",
      "(1.000000) can0 1234#00",
      "(1.000000) can0 800#00",
      "(1.000000) can0 12G#00",
      "(1.000000) can0 123#0",
      "(1.000000) can0 123#0G",
      "(1.000000) can0 123#000102030405060708",
      "(1.000000) can0 123##",
      "(1.000000) can0 123##X00",
      "(1.000000) can0 123##8",
      "(1.000000) can0 123##0000102030405060708",
      "(1.000000) can0 123#R9",
      "(1.000000) can0 123#Rx",
      "(1.000000) can0 123#00 X",
      "(1.000000) can0 123#00 T T",
      "(1.000000) can0 E0000000#00",
      "(1.000000) can0 123#1122334455667788_E",
      "(1.000000) averyveryverylongname 123#00",
      "(12345678901.000000) can0 123#00",
      "(9436509053.855000) can1 321##300112233445566778899AABB",  // found by fuzzing: ns overflow
  };
  for (const char* line : bad) {
    const ParsedLine p = parse_candump_line(line);
    EXPECT_EQ(p.kind, LineKind::kError) << line;
    EXPECT_FALSE(p.error.empty()) << line;
  }
}

TEST(CandumpRead, ErrorMessageNamesFileLineAndReason) {
  std::istringstream in("# comment\n(1.000000) can0 123#00\n(1.000001) can0 123#0\n");
  try {
    read_candump(in, "bench.log");
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bench.log:3:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("odd number of hex digits"), std::string::npos) << msg;
    EXPECT_NE(msg.find("123#0"), std::string::npos) << msg;
  }
}

TEST(CandumpRead, ReadsTheCanUtilsSampleLog) {
  const auto records = read_candump_file(STIFFRT_TEST_DATA_DIR "/canutils_sample.log");
  ASSERT_EQ(records.size(), 9u);
  EXPECT_EQ(records[0].frame.id, 0x123u);
  EXPECT_TRUE(records[1].frame.extended && records[1].frame.rtr);
  EXPECT_EQ(records[2].frame.len, 3);
  EXPECT_EQ(records[3].frame.len, 0);
  EXPECT_EQ(records[4].interface, "vcan0");
  EXPECT_TRUE(records[4].frame.fd);
  EXPECT_TRUE(records[5].frame.error);
  EXPECT_EQ(records[6].direction, Direction::kTx);
  EXPECT_EQ(records[6].frame.id, 0x1FFFFFFFu);
  EXPECT_EQ(records[7].frame.fd_flags, kFdFlagBrs | kFdFlagEsi);
  EXPECT_EQ(records[7].frame.len, 12);
  EXPECT_EQ(records[7].frame.data[11], 0xBB);
  EXPECT_EQ(records[7].direction, Direction::kRx);
  // '.'-separated data bytes, as can-utils accepts them.
  EXPECT_EQ(records[8].frame.len, 6);
  EXPECT_EQ(records[8].frame.data[1], 0x7F);
}

TEST(CandumpWrite, WritesTheDocumentedLines) {
  EXPECT_EQ(format_candump_line(make(0x123, {0xDE, 0xAD, 0xBE, 0xEF}, 1436509053850870000LL), "can0"),
            "(1436509053.850870) can0 123#DEADBEEF");
  CanFrame fd = make(0x123, {0x11, 0x22, 0x33}, 1'000'000);
  fd.fd = true;
  fd.fd_flags = kFdFlagBrs;
  // FDF (4) | BRS (1): the nibble current candump writes for this frame.
  EXPECT_EQ(format_candump_line(fd, "can0", Direction::kTx), "(0.001000) can0 123##5112233 T");
  CanFrame rtr = make(0x12345678, {});
  rtr.extended = true;
  rtr.rtr = true;
  EXPECT_EQ(format_candump_line(rtr, "can1"), "(0.000000) can1 12345678#R");
  CanFrame err = make(0x40, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;
  EXPECT_EQ(format_candump_line(err, "can0", Direction::kRx), "(0.000000) can0 20000040#0000000000000000 R");
  EXPECT_EQ(format_candump_line(make(0x5AA, {}), "can0"), "(0.000000) can0 5AA#");
}

// Lines as Debian 12's candump -l writes them (can-utils 2020.11 on kernel
// 6.1, which sets CANFD_FDF = 4 on every received FD frame): FDF is in the
// nibble, alone or with BRS 1 and ESI 2. Each nibble read by hand.
TEST(CandumpParse, Debian12FdLinesCarryFdfInTheFlagsNibble) {
  struct Case {
    const char* line;
    std::uint8_t flags;  // BRS/ESI as CanFrame keeps them
    std::uint8_t len;
  } cases[] = {
      {"(1797458661.353860) vcan0 124##5112233", kFdFlagBrs, 3},
      {"(1797458661.353861) vcan0 124##4112233", 0, 3},
      {"(1797458661.353862) vcan0 124##6112233", kFdFlagEsi, 3},
      {"(1797458661.353863) vcan0 124##7112233", kFdFlagBrs | kFdFlagEsi, 3},
      {"(1797458661.353864) vcan0 12345678##5000102030405060708090A0B", kFdFlagBrs, 12},
      {"(1797458661.353865) vcan0 124##4", 0, 0},
  };
  for (const auto& c : cases) {
    const ParsedLine p = parse_candump_line(c.line);
    ASSERT_EQ(p.kind, LineKind::kFrame) << c.line << ": " << p.error;
    EXPECT_TRUE(p.frame.fd) << c.line;
    EXPECT_EQ(p.frame.fd_flags, c.flags) << c.line;
    EXPECT_EQ(p.frame.len, c.len) << c.line;
    EXPECT_EQ(p.interface, "vcan0");
  }
  const ParsedLine p = parse_candump_line("(1797458661.353860) vcan0 124##5112233");
  EXPECT_EQ(p.frame.id, 0x124u);
  EXPECT_EQ(p.frame.timestamp_ns, 1797458661353860000LL);
  EXPECT_EQ(p.frame.data[0], 0x11);
  EXPECT_EQ(p.frame.data[2], 0x33);
  // The same frame written by a tool that leaves FDF out is the same frame.
  const ParsedLine legacy = parse_candump_line("(1797458661.353860) vcan0 124##1112233");
  ASSERT_EQ(legacy.kind, LineKind::kFrame) << legacy.error;
  EXPECT_TRUE(same_on_wire(p.frame, legacy.frame));
  // And our writer gives back Debian's line.
  EXPECT_EQ(format_candump_line(p.frame, p.interface), "(1797458661.353860) vcan0 124##5112233");
  CanFrame esi = p.frame;
  esi.fd_flags = kFdFlagEsi;
  EXPECT_EQ(format_candump_line(esi, "vcan0"), "(1797458661.353860) vcan0 124##6112233");
  esi.fd_flags = 0;
  EXPECT_EQ(format_candump_line(esi, "vcan0"), "(1797458661.353860) vcan0 124##4112233");
}

// The nibble's 8 bit is no FD flag; CAN XL lines (either spelling) are
// refused by name rather than misread as a classical frame.
TEST(CandumpParse, UnknownFdFlagAndCanXlLinesAreRefusedWithTheReason) {
  ParsedLine p = parse_candump_line("(1797458661.353860) vcan0 124##8112233");
  ASSERT_EQ(p.kind, LineKind::kError);
  EXPECT_NE(p.error.find("bit 8"), std::string_view::npos) << p.error;
  p = parse_candump_line("(1797458661.353860) vcan0 124##D112233");
  ASSERT_EQ(p.kind, LineKind::kError);
  EXPECT_NE(p.error.find("FDF (4)"), std::string_view::npos) << p.error;
  for (const char* xl : {"(1797458661.353860) vcan0 124###8000112233",
                         "(1797458661.353860) xlcan0 00242#80:00:00000000#11223344"}) {
    p = parse_candump_line(xl);
    ASSERT_EQ(p.kind, LineKind::kError) << xl;
    EXPECT_NE(p.error.find("CAN XL"), std::string_view::npos) << xl << ": " << p.error;
  }
  std::istringstream log("(1.000000) vcan0 124##5112233\n(1.000100) vcan0 124###8000112233\n");
  try {
    read_candump(log, "xl.log");
    ADD_FAILURE() << "a CAN XL line was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("xl.log:2: CAN XL frame"), std::string::npos) << e.what();
  }
}

TEST(CandumpWrite, InvalidFramesAndInterfaceNamesAreRefused) {
  std::ostringstream out;
  CandumpWriter w(out);
  CanFrame too_long = make(0x123, {});
  too_long.len = 9;
  EXPECT_THROW(w.write(too_long, "can0"), std::invalid_argument);
  EXPECT_THROW(w.write(make(0x800, {}), "can0"), std::invalid_argument);
  EXPECT_THROW(w.write(make(0x1, {}), "can 0"), std::invalid_argument);
  EXPECT_THROW(w.write(make(0x1, {}), ""), std::invalid_argument);
  EXPECT_TRUE(out.str().empty());
}

// Random frames of every kind survive write -> read unchanged (on the wire,
// in timestamp, interface and direction).
TEST(CandumpRoundTrip, RandomFramesOfEveryKindRoundTripExactly) {
  std::mt19937 rng(1234);
  std::vector<LogRecord> written;
  constexpr std::array<std::uint8_t, 16> kFdLens = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int k = 0; k < 2000; ++k) {
    LogRecord r;
    CanFrame& f = r.frame;
    const int kind = static_cast<int>(rng() % 5);
    f.timestamp_ns = static_cast<std::int64_t>(rng() % 4'000'000'000u) * 1'000'000'000LL + (rng() % 1'000'000) * 1000;
    f.extended = rng() % 2;
    f.id = rng() & (f.extended ? kExtendedIdMask : kStandardIdMask);
    if (kind == 0) {
      f.len = static_cast<std::uint8_t>(rng() % 9);
    } else if (kind == 1) {
      f.rtr = true;
      f.len = static_cast<std::uint8_t>(rng() % 9);
    } else if (kind == 2) {
      f.fd = true;
      f.fd_flags = static_cast<std::uint8_t>(rng() % 4);
      f.len = kFdLens[rng() % kFdLens.size()];
    } else if (kind == 3) {
      f.error = true;
      f.extended = false;
      f.id = rng() & 0x3FF;
      f.len = 8;
    } else {
      f.len = 8;
    }
    if (!f.rtr) {
      for (std::size_t i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(rng());
    }
    r.interface = "can" + std::to_string(rng() % 3);
    r.direction = static_cast<Direction>(rng() % 3);
    written.push_back(r);
  }
  std::stringstream ss;
  CandumpWriter w(ss);
  for (const auto& r : written) w.write(r);
  const auto read = read_candump(ss, "roundtrip");
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_TRUE(same_on_wire(read[i].frame, written[i].frame)) << "record " << i;
    EXPECT_EQ(read[i].frame.timestamp_ns, written[i].frame.timestamp_ns) << i;
    EXPECT_EQ(read[i].interface, written[i].interface) << i;
    EXPECT_EQ(read[i].direction, written[i].direction) << i;
  }
}

namespace {
// The event text log2asc writes for one frame, built from the ASC format
// (id in hex, 'x' for extended, direction, d/r, length, bytes).
std::string asc_event(const LogRecord& r) {
  const CanFrame& f = r.frame;
  char buf[64];
  if (f.error) return "ErrorFrame";
  std::string id = f.extended ? (std::snprintf(buf, sizeof buf, "%Xx", f.id), buf) : (std::snprintf(buf, sizeof buf, "%X", f.id), buf);
  std::string dir = r.direction == Direction::kTx ? "Tx" : "Rx";
  std::string bytes;
  for (std::size_t i = 0; i < f.len && !f.rtr; ++i) {
    std::snprintf(buf, sizeof buf, " %02X", f.data[i]);
    bytes += buf;
  }
  if (f.fd) return "CANFD   1 " + dir + " " + id;  // then padding; bytes checked separately
  return id + " " + dir + " " + (f.rtr ? "r " : "d ") + std::to_string(f.len) + bytes;
}

std::string collapse_spaces(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == ' ' && !out.empty() && out.back() == ' ') continue;
    out += c;
  }
  return out;
}
}  // namespace

// can-utils' log2asc reads a log we wrote and reports every frame.
TEST(CandumpInterop, Log2ascParsesEveryFrameWeWrite) {
  if (std::system("command -v log2asc >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "log2asc (can-utils) is not installed: apt-get install can-utils";
  }
  std::vector<LogRecord> records;
  const std::int64_t t0 = 1436509053850870000LL;
  auto add = [&](CanFrame f, Direction d, std::int64_t dt_us) {
    f.timestamp_ns = t0 + dt_us * 1000;
    records.push_back({f, "can0", d});
  };
  add(make(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), Direction::kUnknown, 0);
  CanFrame ext = make(0x1ABCDE, {1, 2, 3, 4, 5, 6, 7, 8});
  ext.extended = true;
  add(ext, Direction::kTx, 30);
  CanFrame rtr = make(0x7FF, {});
  rtr.rtr = true;
  rtr.len = 3;
  add(rtr, Direction::kRx, 130);
  add(make(0x5AA, {}), Direction::kTx, 1130);
  CanFrame fd = make(0x321, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xAA, 0xBB});
  fd.fd = true;
  fd.fd_flags = kFdFlagBrs;
  add(fd, Direction::kRx, 2000);
  CanFrame err = make(0x40, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;
  add(err, Direction::kUnknown, 2500);
  for (int k = 0; k < 20; ++k) add(make(static_cast<std::uint32_t>(k + 1), {0x7F, 0xFF, 0x7F, 0xF0, 0, 0, 7, 0xFF}), Direction::kTx, 3000 + k);

  const auto dir = std::filesystem::temp_directory_path() / ("stiffrt_log2asc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto log = (dir / "ours.log").string();
  const auto asc = (dir / "ours.asc").string();
  write_candump_file(log, records);
  ASSERT_EQ(std::system(("log2asc -I " + log + " -O " + asc + " can0").c_str()), 0);
  std::ifstream in(asc);
  std::vector<std::string> events;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == ' ') events.push_back(collapse_spaces(line));
  }
  std::filesystem::remove_all(dir);
  ASSERT_EQ(events.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::string want = collapse_spaces(asc_event(records[i]));
    EXPECT_NE(events[i].find(want), std::string::npos) << "frame " << i << ": want '" << want << "' in '" << events[i] << "'";
    // Relative time in seconds with 6 decimals.
    char t[32];
    std::snprintf(t, sizeof t, " %.6f ", static_cast<double>(records[i].frame.timestamp_ns - t0) * 1e-9);
    EXPECT_EQ(events[i].rfind(t, 0), 0u) << events[i] << " should start with '" << t << "'";
    if (records[i].frame.fd) {
      EXPECT_NE(events[i].find("00 11 22 33 44 55 66 77 88 99 AA BB"), std::string::npos);
    }
  }
}
