#pragma once
// Deterministic random numbers for the simulator.
//
// Two kinds: a counter-based hash (noise that must not depend on evaluation order, e.g. per
// camera pixel rendered by several threads) and a small sequential generator per component
// (one stream per seed and component id, so adding a sensor does not change the vehicle's
// noise). Both are defined bit-for-bit here instead of via <random> distributions, whose
// output differs between standard libraries.

#include <cmath>
#include <cstdint>

namespace morphnav::sim {

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Hash of a tuple of counters: hashOf(seed, a, b, c) is a pure function of its arguments.
constexpr std::uint64_t hashOf(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                               std::uint64_t c = 0) {
  return mix64(mix64(mix64(mix64(seed) ^ a) ^ b) ^ c);
}

/// Uniform in [0, 1) from the top 53 bits of a hash.
constexpr double unitFromHash(std::uint64_t h) {
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// Standard normal from two hashes (Box-Muller).
inline double gaussianFromHashes(std::uint64_t h1, std::uint64_t h2) {
  const double u1 = 1.0 - unitFromHash(h1);  // (0, 1]: log finite
  const double u2 = unitFromHash(h2);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// Sequential stream: the n-th draw is hashOf(seed, stream, n).
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream) : seed_(seed), stream_(stream) {}
  std::uint64_t next() { return hashOf(seed_, stream_, counter_++); }
  double uniform() { return unitFromHash(next()); }
  double gaussian() {
    const std::uint64_t a = next();
    return gaussianFromHashes(a, next());
  }
  double gaussian(double sigma) { return sigma > 0.0 ? sigma * gaussian() : 0.0; }

 private:
  std::uint64_t seed_, stream_, counter_ = 0;
};

/// Component stream ids (fixed: changing one changes every seeded run).
enum class RngStream : std::uint64_t {
  kGroundSlip = 1,
  kWind = 2,
  kImu = 3,
  kCamera = 4,
};

inline Rng makeRng(std::uint64_t seed, RngStream stream) {
  return Rng(seed, static_cast<std::uint64_t>(stream));
}

}  // namespace morphnav::sim
