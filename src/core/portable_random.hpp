#pragma once
// Uniform draws from a std::mt19937_64 defined by us, not by the standard library: the engine's
// sequence is fixed by the C++ standard, but std::uniform_real_distribution and
// std::uniform_int_distribution are not (libstdc++, libc++ and MSVC give different numbers), so
// a roadmap — and a plan — built from them could differ between toolchains for the same seed.
// These are written to match libstdc++'s algorithms for a 64-bit engine bit for bit (test
// PortableRandom.MatchesLibstdcxx), so the roadmaps of this toolchain did not change.

#include <cmath>
#include <cstdint>
#include <random>

namespace morphnav::core {

/// Uniform in [0, 1): one engine draw scaled by 2^-64 (libstdc++'s generate_canonical for a
/// 64-bit engine), never 1.0.
inline double uniformUnit(std::mt19937_64& g) {
  const double u = static_cast<double>(g()) * 0x1.0p-64;
  return u >= 1.0 ? std::nextafter(1.0, 0.0) : u;
}

/// Uniform in [a, b).
inline double uniformReal(std::mt19937_64& g, double a, double b) {
  return uniformUnit(g) * (b - a) + a;
}

/// The 128-bit product a * b as (high, low) 64-bit halves, in portable C++.
inline void multiply64(std::uint64_t a, std::uint64_t b, std::uint64_t& hi, std::uint64_t& lo) {
  const std::uint64_t a0 = a & 0xFFFFFFFFu, a1 = a >> 32, b0 = b & 0xFFFFFFFFu, b1 = b >> 32;
  const std::uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  const std::uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFu) + (p10 & 0xFFFFFFFFu);
  lo = (mid << 32) | (p00 & 0xFFFFFFFFu);
  hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/// Uniform integer in [0, n), n >= 1: Lemire's nearly divisionless method (ACM TOMACS 29(1),
/// 2019), unbiased — the high half of draw * n, redrawn while the low half is below 2^64 mod n.
inline std::uint64_t uniformIndex(std::mt19937_64& g, std::uint64_t n) {
  std::uint64_t hi = 0, lo = 0;
  multiply64(g(), n, hi, lo);
  if (lo < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (lo < threshold)
      multiply64(g(), n, hi, lo);
  }
  return hi;
}

}  // namespace morphnav::core
