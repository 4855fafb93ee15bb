// Links stiffrt-firmware-rt through pkg-config (and its generated LCM types):
// a stiffness with a negative eigenvalue is refused, an SPD one accepted;
// an LCM message encodes and decodes to the same value.
#include <cstdint>
#include <vector>

#include "stiffrt/firmware_rt/safety/stiffness_check.hpp"
#include "stiffrt_lcm/timing_stats.hpp"

int main() {
  using namespace stiffrt::firmware_rt;
  StiffnessMatrix spd(2, 2), indefinite(2, 2);
  spd << 1000, 200, 200, 2000;
  indefinite << 1000, 2000, 2000, 1000;  // eigenvalues 3000 and -1000
  const StiffnessBounds bounds;
  if (stiffness_problem(spd, bounds).has_value()) return 1;
  if (!stiffness_problem(indefinite, bounds).has_value()) return 1;
  stiffrt_lcm::timing_stats msg{};
  msg.seq = 42;
  std::vector<std::uint8_t> buffer(msg.getEncodedSize());
  if (msg.encode(buffer.data(), 0, static_cast<int>(buffer.size())) < 0) return 1;
  stiffrt_lcm::timing_stats back{};
  if (back.decode(buffer.data(), 0, static_cast<int>(buffer.size())) < 0) return 1;
  return back.seq == 42 ? 0 : 1;
}
