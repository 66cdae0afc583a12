#include "stack/slam_camera.hpp"

namespace morphnav::stack {

slam::CameraModel slamCameraModel(const robot::CameraProfile& c) {
  slam::CameraModel m;
  m.intrinsics = slam::intrinsicsFromFov(c.width, c.height, c.hfov_rad, c.vfov_rad);
  m.depth.min_m = c.min_range_m;
  m.depth.max_m = c.max_range_m;
  m.depth.noise_coeff = c.depth_noise_coeff;
  m.body_to_camera = {c.mount_offset, slam::opticalInBody(c.mount_pitch_rad)};
  return m;
}

slam::TumCameraInfo tumCameraInfo(const robot::CameraProfile& c) {
  slam::TumCameraInfo info;
  info.model = slamCameraModel(c);
  info.depth_factor = 5000.0;
  info.rate_hz = c.rate_hz;
  return info;
}

}  // namespace morphnav::stack
