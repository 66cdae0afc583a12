#pragma once
// Depth frames rendered analytically from a world of boxes (World::raycast), for the live map
// tests and measurements.

#include <Eigen/Geometry>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/occupancy_map.hpp"
#include "world/world.hpp"

namespace morphnav::mapping::testing {

/// Optical frame (z forward, x right, y down) at `pos`, looking along `yaw`, pitched down.
inline core::Pose3 cameraPose(const core::Vec3& pos, double yaw, double pitch_down) {
  Eigen::Matrix3d optical;
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, core::Vec3::UnitZ()) *
                             Eigen::AngleAxisd(pitch_down, core::Vec3::UnitY()))
                                .toRotationMatrix() *
                            optical;
  return {pos, core::Quat(r)};
}

/// Every `stride`-th pixel of a 640 x 480 D455-like frame, in the camera frame. Rays without a
/// hit within max_range + 1 m give a point at that distance (clears free space to max_range).
inline std::vector<Eigen::Vector3f> renderFrame(const world::World& w, const core::Pose3& cam,
                                                int stride, double max_range) {
  const CameraIntrinsics k;
  const Eigen::Matrix3d r = cam.orientation.toRotationMatrix();
  std::vector<Eigen::Vector3f> pts;
  for (int v = 0; v < k.height; v += stride) {
    for (int u = 0; u < k.width; u += stride) {
      const core::Vec3 dc = core::Vec3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).normalized();
      const core::Vec3 dm = r * dc;
      const auto hit = w.raycast(cam.position, dm, max_range + 1.0);
      const core::Vec3 pm = hit ? hit->point : core::Vec3(cam.position + dm * (max_range + 1.0));
      pts.push_back((r.transpose() * (pm - cam.position)).cast<float>());
    }
  }
  return pts;
}

}  // namespace morphnav::mapping::testing
