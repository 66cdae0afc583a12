// The simulated EKF's ExternalNav source (sim/fc/ext_nav_estimate.hpp) with hand-derived values.
#include <gtest/gtest.h>

#include "core/clock.hpp"
#include "sim/fc/ext_nav_estimate.hpp"

using namespace morphnav;
using sim::fc::AirframeState;
using sim::fc::ExtNavConfig;
using sim::fc::ExtNavEstimator;

namespace {
// Truth flying east at 1 m/s from the origin, heading 0; sampled every 10 ms up to t.
AirframeState truthAt(double t) {
  AirframeState s;
  s.position = core::Vec3(t, 0.0, 1.0);
  s.velocity = core::Vec3(1.0, 0.0, 0.0);
  return s;
}
std::int64_t ns(double t) {
  return core::secondsToNs(t);
}
}  // namespace

TEST(ExtNav, UsesTheCaptureTimeNotTheArrival) {
  ExtNavEstimator est(ExtNavConfig::externalNav());
  for (double t = 0.0; t <= 2.0 + 1e-9; t += 0.01)
    est.recordTruth(ns(t), truthAt(t));
  // A perfect pose captured at 1.8 s (x = 1.8) arriving at 2.0 s: no error. Had the FC taken it
  // as current, it would be 0.2 m behind.
  ASSERT_TRUE(est.onVision({1.8, 0.0, 1.0}, 0.0, ns(1.8), ns(2.0)));
  EXPECT_NEAR(est.positionError().norm(), 0.0, 1e-9);
  const auto e = est.estimate(ns(2.0), truthAt(2.0));
  EXPECT_NEAR(e.position.x(), 2.0, 1e-9);
  EXPECT_TRUE(e.healthy);
  // A pose 0.3 m north and 0.1 rad left at capture 1.9 s: that error carries to now.
  ASSERT_TRUE(est.onVision({1.9, 0.3, 1.0}, 0.1, ns(1.9), ns(2.0)));
  EXPECT_NEAR(est.positionError().y(), 0.3, 1e-9);
  EXPECT_NEAR(est.positionError().x(), 0.0, 1e-9);
  EXPECT_NEAR(est.yawError(), 0.1, 1e-9);
  // Older than the last one: ignored.
  EXPECT_FALSE(est.onVision({0.0, 0.0, 0.0}, 0.0, ns(1.85), ns(2.0)));
  EXPECT_NEAR(est.positionError().y(), 0.3, 1e-9);
}

TEST(ExtNav, TimeoutAndDefaultSources) {
  ExtNavConfig cfg = ExtNavConfig::externalNav();
  cfg.timeout_s = 0.5;
  ExtNavEstimator est(cfg);
  est.recordTruth(0, truthAt(0));
  EXPECT_FALSE(est.healthy(0));  // nothing received yet
  ASSERT_TRUE(est.onVision({0.0, 0.0, 1.0}, 0.0, 0, ns(0.1)));
  EXPECT_TRUE(est.healthy(ns(0.6)));
  EXPECT_FALSE(est.healthy(ns(0.6) + 1));

  // Only POSXY = 6: z and yaw stay truth.
  ExtNavConfig xy;
  xy.pos_xy = true;
  ExtNavEstimator e2(xy);
  e2.recordTruth(0, truthAt(0));
  ASSERT_TRUE(e2.onVision({0.5, 0.0, 3.0}, 1.0, 0, 0));
  EXPECT_NEAR(e2.positionError().x(), 0.5, 1e-12);
  EXPECT_EQ(e2.positionError().z(), 0.0);
  EXPECT_EQ(e2.yawError(), 0.0);

  // Defaults (GPS / baro / compass): truth, always healthy, vision ignored.
  ExtNavEstimator off{ExtNavConfig{}};
  off.recordTruth(0, truthAt(0));
  EXPECT_FALSE(off.onVision({9, 9, 9}, 1.0, 0, 0));
  EXPECT_TRUE(off.healthy(ns(100)));
  EXPECT_EQ(off.estimate(0, truthAt(0)).position, truthAt(0).position);
}
