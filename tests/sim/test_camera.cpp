#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "core/units.hpp"
#include "sim/rgbd_camera.hpp"
#include "sim_test_util.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using core::Vec3;
using sim::test_util::flatWorld;

namespace {

CameraParams quietCamera(int w = 160, int h = 120) {
  CameraParams p;
  p.width = w;
  p.height = h;
  p.noise = false;
  p.threads = 2;
  return p;
}

// Optical-frame pose: camera at `pos`, heading `yaw`, pitched down by `pitch_down`.
core::Pose3 cameraPose(const Vec3& pos, double yaw, double pitch_down) {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical -> FLU
  const core::Quat body = core::quatFromRpy(0.0, pitch_down, yaw);
  return {pos, (body * core::Quat(r)).normalized()};
}

// Unit ray of pixel (u, v) in the optical frame, from the intrinsics.
Vec3 pixelRay(const CameraIntrinsics& k, int u, int v) {
  return Vec3((u + 0.5 - k.cx) / k.fx, (v + 0.5 - k.cy) / k.fy, 1.0).normalized();
}

}  // namespace

TEST(Camera, IntrinsicsFollowTheD455FieldOfView) {
  RgbdCamera cam(quietCamera(848, 480), 1);
  const auto& k = cam.intrinsics();
  EXPECT_NEAR(2.0 * std::atan(k.cx / k.fx), core::degToRad(87.0), 1e-3);
  EXPECT_NEAR(2.0 * std::atan(k.cy / k.fy), core::degToRad(58.0), 1e-3);
  EXPECT_THROW(RgbdCamera(quietCamera(100, 120), 1), std::invalid_argument);
  EXPECT_THROW(RgbdCamera(quietCamera(320, 600), 1), std::invalid_argument);
}

TEST(Camera, DepthOfTheGroundPlaneSeenAtAnAngle) {
  // Camera 1.2 m above the ground, pitched down 35 deg: every pixel whose ray meets the plane
  // z = 0 within 0.4-6 m has depth = (h / -d_world.z) * d_cam.z; the others are 0.
  const double h = 1.2, pitch = core::degToRad(35.0);
  RgbdCamera cam(quietCamera(), 1);
  const core::Pose3 pose = cameraPose({0.5, -0.3, h}, 0.4, pitch);
  const RgbdFrame f = cam.renderFromCamera(flatWorld(), pose, 0);
  const auto& k = f.intrinsics;
  int valid = 0, invalid = 0;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Vec3 d = pixelRay(k, u, v);
      const Vec3 dw = pose.orientation * d;
      double expected = 0.0;
      if (dw.z() < 0.0) {
        const double z = h / -dw.z() * d.z();
        if (z >= 0.4 && z <= 6.0) expected = z;
      }
      ASSERT_NEAR(f.depthAt(u, v), expected, 1e-5 * std::max(1.0, expected)) << u << "," << v;
      (expected > 0.0 ? valid : invalid)++;
    }
  }
  EXPECT_GT(valid, k.width * k.height / 3);
  EXPECT_GT(invalid, 0);  // the upper rows see past 6 m
}

TEST(Camera, DepthOfARotatedWall) {
  // A wall rotated by 20 deg about z; its front face is the plane n . x = c.
  const double yaw = core::degToRad(20.0);
  world::Solid wall = world::Solid::box({3.0, 0.0, 5.0}, {0.2, 20.0, 10.0}, yaw);
  const Vec3 n(-std::cos(yaw), -std::sin(yaw), 0.0);  // faces the camera at the origin
  const double c = n.dot(wall.center) + 0.1;          // half thickness
  RgbdCamera cam(quietCamera(), 1);
  const core::Pose3 pose = cameraPose({0.0, 0.0, 1.0}, 0.0, 0.0);
  const RgbdFrame f = cam.renderFromCamera(flatWorld({wall}), pose, 0);
  const auto& k = f.intrinsics;
  int checked = 0;
  for (int v = 0; v < k.height / 2; ++v) {  // upper half: above the ground, wall only
    for (int u = 0; u < k.width; ++u) {
      const Vec3 d = pixelRay(k, u, v);
      const Vec3 dw = pose.orientation * d;
      const double t = (c - n.dot(pose.position)) / n.dot(dw);
      ASSERT_GT(t, 0.0);
      ASSERT_NEAR(f.depthAt(u, v), t * d.z(), 1e-5) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_EQ(checked, k.width * k.height / 2);
}

TEST(Camera, RangeLimits) {
  RgbdCamera cam(quietCamera(), 1);
  const core::Pose3 pose = cameraPose({0.0, 0.0, 1.0}, 0.0, 0.0);
  for (double x : {0.3, 6.5}) {  // closer than 0.4 m, farther than 6 m
    world::Solid wall = world::Solid::box({x + 0.5, 0.0, 1.0}, {1.0, 30.0, 30.0});
    const RgbdFrame f = cam.renderFromCamera(flatWorld({wall}), pose, 0);
    EXPECT_EQ(f.depthAt(80, 60), 0.0f) << x;
  }
}

TEST(Camera, NoiseGrowsWithTheSquareOfDepth) {
  CameraParams p = quietCamera();
  p.noise = true;
  RgbdCamera cam(p, 5);
  for (double z : {1.0, 4.0}) {
    // High above the ground, so that every pixel sees the wall.
    world::Solid wall = world::Solid::box({z + 0.5, 0.0, 9.0}, {1.0, 40.0, 40.0});
    const RgbdFrame f = cam.renderFromCamera(flatWorld({wall}), cameraPose({0, 0, 9.0}, 0, 0), 0);
    double sum = 0.0, sum2 = 0.0;
    for (float d : f.depth) {
      sum += d - z;
      sum2 += (d - z) * (d - z);
    }
    const double n = static_cast<double>(f.depth.size());
    const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    EXPECT_NEAR(sd, p.depth_noise_coeff * z * z, 0.03 * p.depth_noise_coeff * z * z) << z;
    EXPECT_NEAR(sum / n, 0.0, 5.0 * sd / std::sqrt(n));
  }
}

TEST(Camera, OutputDoesNotDependOnTheThreadCount) {
  world::Solid box = world::Solid::box({2.5, 0.3, 0.5}, {0.8, 0.8, 1.0}, 0.5);
  const auto world = flatWorld({box});
  RgbdFrame frames[3];
  int i = 0;
  for (int threads : {1, 2, 5}) {
    CameraParams p = quietCamera();
    p.noise = true;
    p.threads = threads;
    RgbdCamera cam(p, 11);
    frames[i++] = cam.render(world, core::Pose3::fromXyzYaw(0, 0, 0, 0.1), 0);
  }
  EXPECT_EQ(frames[0].depth, frames[1].depth);
  EXPECT_EQ(frames[0].depth, frames[2].depth);
  EXPECT_EQ(frames[0].rgb, frames[2].rgb);
}

TEST(Camera, FramesDifferInNoiseButNotInGeometry) {
  CameraParams p = quietCamera();
  p.noise = true;
  RgbdCamera cam(p, 3);
  const auto world = flatWorld();
  const core::Pose3 pose = core::Pose3::fromXyzYaw(0, 0, 0, 0);
  const RgbdFrame a = cam.render(world, pose, 0);
  const RgbdFrame b = cam.render(world, pose, 1);
  EXPECT_NE(a.depth, b.depth);
  EXPECT_EQ(a.index + 1, b.index);
}

TEST(Camera, TexturedSurfacesHaveManyDistinctTiles) {
  world::Solid box = world::Solid::box({2.5, 0.0, 1.0}, {0.5, 4.0, 2.0});
  RgbdCamera cam(quietCamera(320, 240), 1);
  const RgbdFrame f = cam.render(flatWorld({box}), core::Pose3::fromXyzYaw(0, 0, 0, 0), 0);
  std::set<int> colours;
  for (std::size_t i = 0; i < f.rgb.size(); i += 3)
    colours.insert(f.rgb[i] << 16 | f.rgb[i + 1] << 8 | f.rgb[i + 2]);
  EXPECT_GT(colours.size(), 50u);
}

TEST(Camera, MountedAtTheFrontOfTheBody) {
  RgbdCamera cam(quietCamera(), 1);
  const core::Pose3 body = core::Pose3::fromXyzYaw(1.0, 2.0, 0.0, core::kHalfPi);
  const RgbdFrame f = cam.render(flatWorld(), body, 0);
  EXPECT_NEAR((f.camera_pose.position - Vec3(1.0, 2.35, 0.25)).norm(), 0.0, 1e-12);
  // Optical z (viewing direction) is the body's forward axis: +y in the world here.
  EXPECT_NEAR((f.camera_pose.orientation * Vec3::UnitZ() - Vec3::UnitY()).norm(), 0.0, 1e-12);
}
