#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/geometry.hpp"
#include "core/units.hpp"

using namespace morphnav::core;

TEST(Geometry, WrapAngleRange) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrapAngle(kPi), kPi);   // (-pi, pi]: pi stays
  EXPECT_DOUBLE_EQ(wrapAngle(-kPi), kPi);  // -pi maps to pi
  EXPECT_NEAR(wrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-5 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(100.0), 100.0 - 32 * kPi, 1e-9);
}

TEST(Geometry, AngleDiffIsShortestSigned) {
  EXPECT_NEAR(angleDiff(degToRad(170), degToRad(-170)), degToRad(-20), 1e-12);
  EXPECT_NEAR(angleDiff(degToRad(-170), degToRad(170)), degToRad(20), 1e-12);
}

TEST(Geometry, YawRoundTrip) {
  for (double yaw = -3.1; yaw < 3.1; yaw += 0.37) {
    EXPECT_NEAR(yawOf(quatFromYaw(yaw)), yaw, 1e-12);
  }
}

TEST(Geometry, RpyRoundTripAndKnownRotation) {
  const Quat q = quatFromRpy(0.1, -0.2, 0.3);
  const Vec3 rpy = rpyOf(q);
  EXPECT_NEAR(rpy.x(), 0.1, 1e-12);
  EXPECT_NEAR(rpy.y(), -0.2, 1e-12);
  EXPECT_NEAR(rpy.z(), 0.3, 1e-12);
  // Yaw 90 deg maps body x (forward) onto world y (north).
  const Vec3 v = quatFromYaw(kPi / 2) * Vec3::UnitX();
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 1.0, 1e-12);
}

TEST(Geometry, PoseComposeInverse) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 50; ++i) {
    const Pose3 a{Vec3(u(rng), u(rng), u(rng)), quatFromRpy(u(rng), u(rng) / 2, u(rng))};
    const Pose3 b{Vec3(u(rng), u(rng), u(rng)), quatFromRpy(u(rng), u(rng) / 2, u(rng))};
    const Pose3 id = a * a.inverse();
    EXPECT_NEAR(id.position.norm(), 0.0, 1e-12);
    EXPECT_NEAR(id.orientation.angularDistance(Quat::Identity()), 0.0, 1e-9);
    const Vec3 p(u(rng), u(rng), u(rng));
    // (a*b).transform(p) == a.transform(b.transform(p)) and matches Eigen's isometry.
    EXPECT_NEAR(((a * b).transform(p) - a.transform(b.transform(p))).norm(), 0.0, 1e-12);
    EXPECT_NEAR(((a.isometry() * b.isometry()) * p - (a * b).transform(p)).norm(), 0.0, 1e-12);
  }
}

TEST(Geometry, BoxContains) {
  const Aabb box{Vec3(0, 0, 0), Vec3(1, 2, 3)};
  EXPECT_TRUE(box.contains(Vec3(0.5, 1, 1)));
  EXPECT_TRUE(box.contains(Vec3(1, 2, 3)));
  EXPECT_FALSE(box.contains(Vec3(1.01, 1, 1)));
  EXPECT_EQ(box.center(), Vec3(0.5, 1, 1.5));
}
