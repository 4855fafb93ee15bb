#pragma once
// A small seeded generator (SplitMix64) with its own uniform and normal draws,
// so that a run is bit-for-bit the same on every standard library (the
// std:: distributions are implementation-defined). No heap, noexcept.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace stiffrt::sim_bus {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) noexcept : state_(seed) {}

  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // In [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box–Muller; both uniforms always drawn).
  double normal() noexcept {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

// Independent streams from one configured seed.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
  Rng r(seed ^ (0xD1B54A32D192ED03ull * (stream + 1)));
  return r.next();
}

}  // namespace stiffrt::sim_bus
