// The end of every run, as the drives see it: after the stop ramp (or at once
// from fault) the loop sends the drives' disable (exit-motor-mode) frame this
// many consecutive ticks, so that one lost frame cannot leave a drive enabled.
// Public because `stiffrt replay` recognises a faulted or stopped loop in a
// recorded session by exactly this run of disable-only bursts.
#pragma once

namespace stiffrt::firmware_rt {

inline constexpr int kDisableRepeats = 3;  // exit-motor-mode frames are sent this many ticks

}  // namespace stiffrt::firmware_rt
