// cannelloni packets against hand-annotated bytes, round trip, and every
// malformed packet rejected whole.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "stiffrt/drivers/buses/cannelloni.hpp"

using namespace stiffrt::drivers;

TEST(Cannelloni, EncodesTheDocumentedLayout) {
  std::array<CanFrame, 3> frames{};
  frames[0].id = 0x123;
  frames[0].len = 2;
  frames[0].data[0] = 0xAB;
  frames[0].data[1] = 0xCD;
  frames[1].id = 0x1ABCDEF;
  frames[1].extended = true;
  frames[1].rtr = true;
  frames[1].len = 4;
  frames[2].id = 0x7FF;
  frames[2].fd = true;
  frames[2].fd_flags = kFdFlagBrs;
  frames[2].len = 1;
  frames[2].data[0] = 0x55;
  std::array<std::uint8_t, 64> out{};
  const std::size_t n = cannelloni_encode(frames, 0x2A, out);
  const std::vector<std::uint8_t> expected = {
      0x02,                    // version 2
      0x00,                    // op code 0 = data
      0x2A,                    // sequence number
      0x00, 0x03,              // 3 frames, big-endian
      0x00, 0x00, 0x01, 0x23,  // id 0x123, no flags
      0x02,                    // len 2
      0xAB, 0xCD,              // data
      0xC1, 0xAB, 0xCD, 0xEF,  // id 0x01ABCDEF | EFF 0x80000000 | RTR 0x40000000
      0x04,                    // len 4, RTR: no data follows
      0x00, 0x00, 0x07, 0xFF,  // id 0x7FF
      0x81,                    // len 1 | 0x80 (CAN FD)
      0x01,                    // FD flags: BRS
      0x55,                    // data
  };
  ASSERT_EQ(n, expected.size());
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(out[i], expected[i]) << "byte " << i;

  std::array<CanFrame, 4> back{};
  const auto d = cannelloni_decode(std::span<const std::uint8_t>(out.data(), n), back);
  ASSERT_TRUE(d.ok()) << d.error;
  ASSERT_EQ(d.frames, 3u);
  EXPECT_EQ(d.sequence, 0x2A);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(same_on_wire(back[i], frames[i])) << i;
}

// An error frame keeps its ERR flag: 0x20000040 = bus-off class.
TEST(Cannelloni, DecodesAHandWrittenErrorFramePacket) {
  const std::vector<std::uint8_t> packet = {0x02, 0x00, 0x07, 0x00, 0x01, 0x20, 0x00, 0x00, 0x40, 0x08,
                                            0, 0, 0, 0, 0, 0, 0, 0};
  std::array<CanFrame, 2> out{};
  const auto d = cannelloni_decode(packet, out);
  ASSERT_TRUE(d.ok()) << d.error;
  ASSERT_EQ(d.frames, 1u);
  EXPECT_TRUE(out[0].error);
  EXPECT_EQ(out[0].id, 0x40u);
  EXPECT_EQ(out[0].len, 8);
}

TEST(Cannelloni, MalformedPacketsAreRejected) {
  const std::vector<std::vector<std::uint8_t>> bad = {
      {},
      {0x02, 0x00, 0x00, 0x00},                                   // short header
      {0x01, 0x00, 0x00, 0x00, 0x00},                             // version 1
      {0x02, 0x01, 0x00, 0x00, 0x00},                             // ack op code
      {0x02, 0x00, 0x00, 0x00, 0x01},                             // 1 frame announced, none there
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x23},     // truncated frame header
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x23, 0x02, 0xAA},  // truncated data
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x23, 0x09, 1, 2, 3, 4, 5, 6, 7, 8, 9},  // classical len 9
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x08, 0x00, 0x00},  // standard id 0x800
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x23, 0x8D, 0x00},  // FD len 13
      {0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x01, 0x23, 0x80, 0x04},  // unknown FD flag
      {0x02, 0x00, 0x00, 0x00, 0x00, 0xFF},                       // trailing byte
      {0x02, 0x00, 0x00, 0x00, 0x09},                             // more frames than the buffer holds (8)
  };
  std::array<CanFrame, 8> out{};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const auto d = cannelloni_decode(bad[i], out);
    EXPECT_FALSE(d.ok()) << "packet " << i;
    EXPECT_EQ(d.frames, 0u) << "packet " << i;
  }
}

TEST(Cannelloni, RandomPacketsRoundTripAndEncodingNeverOverflows) {
  std::mt19937 rng(3);
  constexpr std::array<std::uint8_t, 16> kFdLens = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int k = 0; k < 300; ++k) {
    std::vector<CanFrame> frames(rng() % 20);
    for (auto& f : frames) {
      f.extended = rng() % 2;
      f.id = rng() & (f.extended ? kExtendedIdMask : kStandardIdMask);
      if (rng() % 3 == 0) {
        f.fd = true;
        f.fd_flags = rng() % 4;
        f.len = kFdLens[rng() % 16];
      } else {
        f.rtr = rng() % 4 == 0;
        f.len = rng() % 9;
      }
      if (!f.rtr) {
        for (std::size_t i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(rng());
      }
    }
    std::vector<std::uint8_t> buf(kCannelloniHeaderBytes + frames.size() * kCannelloniMaxFrameBytes);
    const std::size_t n = cannelloni_encode(frames, static_cast<std::uint8_t>(k), buf);
    ASSERT_GT(n, 0u);
    // One byte too small is refused, not overrun.
    EXPECT_EQ(cannelloni_encode(frames, 0, std::span<std::uint8_t>(buf.data(), n - 1)), 0u);
    std::vector<CanFrame> back(frames.size());
    const auto d = cannelloni_decode(std::span<const std::uint8_t>(buf.data(), n), back);
    ASSERT_TRUE(d.ok()) << d.error;
    ASSERT_EQ(d.frames, frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(same_on_wire(back[i], frames[i]));
  }
}

TEST(Cannelloni, EncodeAndDecodeDoNotAllocate) {
  std::array<CanFrame, 14> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    frames[i].id = static_cast<std::uint32_t>(i);
    frames[i].len = 8;
  }
  std::array<std::uint8_t, 512> buf{};
  std::array<CanFrame, 14> back{};
  stiffrt::test::AllocationCounter counter;
  const std::size_t n = cannelloni_encode(frames, 1, buf);
  const auto d = cannelloni_decode(std::span<const std::uint8_t>(buf.data(), n), back);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(d.frames, 14u);
}
