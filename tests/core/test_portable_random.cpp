// Our uniform draws on std::mt19937_64 (core/portable_random.hpp): the engine's 10000th output
// as the C++ standard fixes it, first draws pinned as numbers (so any toolchain that computes
// them differently fails here), bit-equality with libstdc++'s distributions where we are built
// with it (the roadmaps of this toolchain did not change), range and uniformity.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "core/portable_random.hpp"

using namespace morphnav::core;

TEST(PortableRandom, TheEngineIsTheStandardOne) {
  // [rand.predef]: the 10000th consecutive invocation of a default-constructed mt19937_64.
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ull);
}

TEST(PortableRandom, FirstDrawsArePinned) {
  std::mt19937_64 g(42);
  // 42's first output is 13930160852258120406; / 2^64 = 0.7551..., the double nearest to it.
  EXPECT_DOUBLE_EQ(uniformUnit(g), 13930160852258120406.0 / 18446744073709551616.0);
  std::mt19937_64 h(42);
  EXPECT_DOUBLE_EQ(uniformReal(h, -2.0, 3.0),
                   13930160852258120406.0 / 18446744073709551616.0 * 5.0 - 2.0);
  std::mt19937_64 k(42);
  // floor(x * 10 / 2^64) for x = 13930160852258120406 is 7 (no rejection: low part >= 10).
  EXPECT_EQ(uniformIndex(k, 10), 7u);
}

#ifdef __GLIBCXX__
TEST(PortableRandom, MatchesLibstdcxxBitForBit) {
  std::mt19937_64 a(7), b(7);
  std::uniform_real_distribution<double> ur(-3.5, 12.25);
  for (int i = 0; i < 20000; ++i)
    ASSERT_EQ(uniformReal(a, -3.5, 12.25), ur(b)) << i;
  for (std::uint64_t n : {1ull, 2ull, 3ull, 7ull, 1000ull, 123456789ull, (1ull << 63) + 5}) {
    std::uniform_int_distribution<std::uint64_t> ui(0, n - 1);
    for (int i = 0; i < 2000; ++i)
      ASSERT_EQ(uniformIndex(a, n), ui(b)) << n << " " << i;
  }
}
#endif

TEST(PortableRandom, IndicesAreInRangeAndUniform) {
  std::mt19937_64 g(3);
  std::array<int, 6> counts{};
  constexpr int kDraws = 60000;
  for (int i = 0; i < kDraws; ++i) {
    const auto k = uniformIndex(g, 6);
    ASSERT_LT(k, 6u);
    ++counts[k];
  }
  // Chi-square with 5 degrees of freedom: 20.5 is its 99.9 % quantile.
  double chi2 = 0.0;
  for (int c : counts)
    chi2 += (c - kDraws / 6.0) * (c - kDraws / 6.0) / (kDraws / 6.0);
  EXPECT_LT(chi2, 20.5);
  for (int i = 0; i < 10000; ++i) {
    const double u = uniformUnit(g);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(PortableRandom, Multiply64IsTheFullProduct) {
  std::uint64_t hi = 0, lo = 0;
  multiply64(~0ull, ~0ull, hi, lo);  // (2^64 - 1)^2 = 2^128 - 2^65 + 1
  EXPECT_EQ(hi, ~0ull - 1);
  EXPECT_EQ(lo, 1u);
  multiply64(13930160852258120406ull, 10, hi, lo);
  EXPECT_EQ(hi, 7u);
  EXPECT_EQ(lo, 10174400006614342748ull);
  multiply64(1ull << 32, 1ull << 32, hi, lo);
  EXPECT_EQ(hi, 1u);
  EXPECT_EQ(lo, 0u);
}
