#include <gtest/gtest.h>

#include "core/clock.hpp"

using namespace morphnav::core;

TEST(Clock, SimClockAdvancesExactly) {
  SimClock c;
  EXPECT_EQ(c.nowNs(), 0);
  for (int i = 0; i < 1000; ++i)
    c.advance(0.001);
  EXPECT_EQ(c.nowNs(), 1'000'000'000);  // integer ns: no floating-point drift
  c.sleepFor(0.5);
  EXPECT_DOUBLE_EQ(c.now(), 1.5);
  c.advance(-1.0);  // ignored
  EXPECT_DOUBLE_EQ(c.now(), 1.5);
  EXPECT_TRUE(c.isSimulated());
}

TEST(Clock, RealClockIsMonotonic) {
  RealClock c;
  const auto a = c.nowNs();
  c.sleepFor(0.002);
  const auto b = c.nowNs();
  EXPECT_GE(b - a, 2'000'000);
  EXPECT_FALSE(c.isSimulated());
}

TEST(Clock, SecondsToNsRounds) {
  EXPECT_EQ(secondsToNs(1e-9 * 0.6), 1);
  EXPECT_EQ(secondsToNs(2.5), 2'500'000'000);
}
