// Links stiffrt-drivers through pkg-config: the all-zero MIT command with the
// Mini Cheetah ranges is 7F FF 7F F0 00 00 07 FF (docs/can-and-drivers.md).
#include "stiffrt/drivers/protocols/mit/mit_protocol.hpp"

int main() {
  using namespace stiffrt::drivers;
  CanFrame frame;
  MitCodec::encode_command(MitCommand{}, MitRanges{}, frame);
  const unsigned char expected[8] = {0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF};
  if (frame.len != 8 || frame.id != 1) return 1;
  for (int i = 0; i < 8; ++i)
    if (frame.data[i] != expected[i]) return 1;
  return 0;
}
