#pragma once
// SHA-256 (FIPS 180-4, sec. 6.2) and HMAC-SHA256 (RFC 2104) for signing
// operator commands (command_auth.hpp). Written from the standards so the
// runtime needs no crypto library; tests/firmware_rt/hmac_sha256_test.cpp
// checks it against the FIPS 180-4 examples and every RFC 4231 test case.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace stiffrt::firmware_rt {

using Sha256Digest = std::array<std::uint8_t, 32>;

// Incremental SHA-256: update() any number of times, then finish() once.
class Sha256 {
 public:
  Sha256() noexcept;
  void update(std::span<const std::uint8_t> bytes) noexcept;
  Sha256Digest finish() noexcept;

 private:
  void compress(const std::uint8_t* block) noexcept;
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> block_{};
  std::size_t block_used_ = 0;
  std::uint64_t total_bytes_ = 0;
};

Sha256Digest sha256(std::span<const std::uint8_t> bytes) noexcept;

// Incremental HMAC-SHA256 with a key of any length (RFC 2104: a key longer
// than the 64-byte block is hashed first).
class HmacSha256 {
 public:
  explicit HmacSha256(std::span<const std::uint8_t> key) noexcept;
  void update(std::span<const std::uint8_t> bytes) noexcept { inner_.update(bytes); }
  Sha256Digest finish() noexcept;

 private:
  Sha256 inner_;
  std::array<std::uint8_t, 64> outer_pad_{};
};

// Equal in time independent of where the first difference is (a tag check
// must not tell a forger how many leading bytes were right).
bool equal_in_constant_time(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) noexcept;

}  // namespace stiffrt::firmware_rt
