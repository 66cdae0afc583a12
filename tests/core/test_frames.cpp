#include <gtest/gtest.h>

#include <random>

#include "core/frames.hpp"
#include "core/units.hpp"

using namespace morphnav::core;

TEST(Frames, KnownVectors) {
  // East 1, north 2, up 3  ->  north 2, east 1, down -3.
  EXPECT_EQ(enuToNed(Vec3(1, 2, 3)), Vec3(2, 1, -3));
  EXPECT_EQ(nedToEnu(Vec3(2, 1, -3)), Vec3(1, 2, 3));
  // The reference's SET_POSITION_TARGET_LOCAL_NED golden frame: NED (1, 2, -3) is ENU (2, 1, 3).
  EXPECT_EQ(nedToEnu(Vec3(1, 2, -3)), Vec3(2, 1, 3));
}

TEST(Frames, YawKnownValues) {
  // ENU yaw 0 = facing east = NED yaw +90 deg; ENU +90 (north) = NED 0.
  EXPECT_NEAR(yawEnuToNed(0.0), kPi / 2, 1e-12);
  EXPECT_NEAR(yawEnuToNed(kPi / 2), 0.0, 1e-12);
  EXPECT_NEAR(yawEnuToNed(kPi), -kPi / 2, 1e-12);  // west
  EXPECT_NEAR(yawEnuToNed(-kPi / 2), kPi, 1e-12);  // south: NED 180
  EXPECT_NEAR(yawNedToEnu(kPi / 2), 0.0, 1e-12);
}

TEST(Frames, RoundTrips) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 v(u(rng), u(rng), u(rng));
    EXPECT_EQ(nedToEnu(enuToNed(v)), v);
    const double yaw = wrapAngle(u(rng));
    EXPECT_NEAR(angleDiff(yawNedToEnu(yawEnuToNed(yaw)), yaw), 0.0, 1e-12);
  }
}

TEST(Frames, OrientationConversionMatchesYawRule) {
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.5) {
    const Quat q_ned = orientationEnuFluToNedFrd(quatFromYaw(yaw));
    EXPECT_NEAR(angleDiff(yawOf(q_ned), yawEnuToNed(yaw)), 0.0, 1e-9) << "yaw " << yaw;
    const Vec3 rpy = rpyOf(q_ned);
    EXPECT_NEAR(rpy.x(), 0.0, 1e-9);
    EXPECT_NEAR(rpy.y(), 0.0, 1e-9);
    EXPECT_NEAR(orientationNedFrdToEnuFlu(q_ned).angularDistance(quatFromYaw(yaw)), 0.0, 1e-9);
  }
  // Nose pitched up in FLU (negative pitch about y-left) is positive pitch in FRD.
  const Quat nose_up_flu = quatFromRpy(0.0, -0.3, 0.0);
  EXPECT_NEAR(rpyOf(orientationEnuFluToNedFrd(nose_up_flu)).y(), 0.3, 1e-9);
  // The body's forward axis points the same physical way in both frames.
  const Quat q = quatFromRpy(0.2, -0.1, 0.7);
  const Vec3 fwd_enu = q * Vec3::UnitX();
  const Vec3 fwd_ned = orientationEnuFluToNedFrd(q) * Vec3::UnitX();
  EXPECT_NEAR((enuToNed(fwd_enu) - fwd_ned).norm(), 0.0, 1e-9);
}
