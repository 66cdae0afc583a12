#include "slam/camera_model.hpp"

namespace morphnav::slam {

PinholeIntrinsics intrinsicsFromFov(int width, int height, double hfov_rad, double vfov_rad) {
  PinholeIntrinsics k;
  k.width = width;
  k.height = height;
  // The image spans [-0.5, width - 0.5] in pixel-centre coordinates.
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  k.fx = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.fy = 0.5 * height / std::tan(0.5 * vfov_rad);
  return k;
}

core::Quat opticalInBody(double pitch_rad) {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // x_opt = -y_body, y_opt = -z_body, z_opt = x_body
  const core::Quat pitch(Eigen::AngleAxisd(pitch_rad, core::Vec3::UnitY()));
  return (pitch * core::Quat(r)).normalized();
}

}  // namespace morphnav::slam
