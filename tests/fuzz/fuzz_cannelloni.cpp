// cannelloni decoder: any datagram decodes or is rejected whole; a packet it
// accepts encodes back to the same bytes.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "stiffrt/drivers/buses/cannelloni.hpp"

using namespace stiffrt::drivers;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::array<CanFrame, 64> frames;
  const auto d = cannelloni_decode(std::span<const std::uint8_t>(data, size), frames);
  if (!d.ok()) {
    if (d.frames != 0) std::abort();
    return 0;
  }
  static std::array<std::uint8_t, kCannelloniHeaderBytes + 64 * kCannelloniMaxFrameBytes> out;
  const std::size_t n = cannelloni_encode(std::span<const CanFrame>(frames.data(), d.frames), d.sequence, out);
  if (n != size || std::memcmp(out.data(), data, size) != 0) std::abort();
  return 0;
}
