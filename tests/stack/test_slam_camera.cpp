// The SLAM camera model built from the robot profile (stack/slam_camera) against the simulator
// rendering with the same profile block: same rays, same mount, and box edges rendered at the
// pixels the SLAM model projects them to (this checks the half-pixel convention: the sim's
// pixel u spans [u, u+1) with cx = w/2, OpenCV's centre of pixel u is u with cx = w/2 - 0.5).
#include <gtest/gtest.h>

#include <cmath>

#include "../sim/sim_test_util.hpp"
#include "sim/rgbd_camera.hpp"
#include "sim/sim_params.hpp"
#include "stack/slam_camera.hpp"

using namespace morphnav;
using core::Vec3;

namespace {

sim::CameraParams quiet(const robot::CameraProfile& c) {
  sim::CameraParams base;
  base.noise = false;
  base.threads = 1;
  return sim::cameraParamsFromProfile(c, base);
}

}  // namespace

TEST(SlamCamera, RaysAndMountAgreeWithTheSimulator) {
  robot::CameraProfile prof = robot::builtinM4Profile().camera;  // 640x480, pitch 0
  prof.mount_pitch_rad = 0.2;
  const sim::RgbdCamera cam(quiet(prof), 1);
  const slam::CameraModel model = stack::slamCameraModel(prof);
  const auto& k = cam.intrinsics();
  EXPECT_EQ(model.intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(model.intrinsics.cx, 319.5);
  EXPECT_DOUBLE_EQ(model.intrinsics.fx, k.fx);
  for (const auto& [u, v] : {std::pair{0, 0}, {639, 479}, {320, 100}, {17, 401}}) {
    const Vec3 sim_ray = Vec3((u + 0.5 - k.cx) / k.fx, (v + 0.5 - k.cy) / k.fy, 1.0).normalized();
    const Vec3 slam_ray = model.intrinsics.backProject(u, v, 1.0).normalized();
    EXPECT_LT((sim_ray - slam_ray).norm(), 1e-12) << u << "," << v;
  }
  EXPECT_LT((cam.mountPose().position - model.body_to_camera.position).norm(), 1e-15);
  EXPECT_LT(cam.mountPose().orientation.angularDistance(model.body_to_camera.orientation), 1e-12);
  EXPECT_DOUBLE_EQ(model.depth.min_m, 0.4);
  EXPECT_DOUBLE_EQ(model.depth.noise_coeff, 0.002);
}

TEST(SlamCamera, BoxEdgesRenderWhereTheSlamModelProjectsThem) {
  robot::CameraProfile prof;
  prof.width = 160;
  prof.height = 120;
  sim::RgbdCamera cam(quiet(prof), 1);
  const slam::CameraModel model = stack::slamCameraModel(prof);
  const auto& k = model.intrinsics;
  // Body at the origin looking along +x: the optical centre is at (0.35, 0, 0.25). A box face
  // at x = 3 is 2.65 m deep. Place its left edge at u = 50.25 and its top edge at v = 20.75
  // (OpenCV pixel coordinates), a quarter pixel off the centres, so a half-pixel error in
  // either model moves the rendered edge by one pixel.
  const double depth = 2.65, u_edge = 50.25, v_edge = 20.75;
  const double y_left = -(u_edge - k.cx) * depth / k.fx;       // x_opt = -y_body
  const double z_top = 0.25 - (v_edge - k.cy) * depth / k.fy;  // y_opt = -(z - 0.25)
  const Vec3 lo(3.0, -3.0, 0.0), hi(4.0, y_left, z_top);
  world::Solid box = world::Solid::box(0.5 * (lo + hi), hi - lo);
  const auto f =
      cam.render(sim::test_util::flatWorld({box}), core::Pose3::fromXyzYaw(0, 0, 0, 0), 0);
  // The SLAM model projects the box corner to (u_edge, v_edge).
  const auto px = k.project(model.body_to_camera.inverse().transform(Vec3(3.0, y_left, z_top)));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), u_edge, 1e-9);
  EXPECT_NEAR(px->y(), v_edge, 1e-9);
  // Row 40 (above the horizon, the box face is behind): pixels 50 and left see sky (0),
  // 51 and right the face at 2.65 m.
  EXPECT_EQ(f.depthAt(50, 40), 0.0f);
  EXPECT_NEAR(f.depthAt(51, 40), depth, 1e-5);
  EXPECT_EQ(f.depthAt(10, 40), 0.0f);
  EXPECT_NEAR(f.depthAt(120, 40), depth, 1e-5);
  // Column 80: rows 20 and above see sky, 21 and below the face.
  EXPECT_EQ(f.depthAt(80, 20), 0.0f);
  EXPECT_NEAR(f.depthAt(80, 21), depth, 1e-5);
  // Back-projecting a rendered face pixel with the SLAM model lands on the face plane.
  const Vec3 p = model.body_to_camera.transform(k.backProject(100, 60, f.depthAt(100, 60)));
  EXPECT_NEAR(p.x(), 3.0, 1e-5);
}
