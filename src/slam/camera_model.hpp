#pragma once
// The RGB-D camera as SLAM sees it: pinhole intrinsics, the depth range and noise model, and
// where the optical frame sits on the body. Optical frame: x right, y down, z forward
// (RealSense / ROS convention); depth is z in metres, 0 where there is no return.

#include <cmath>
#include <optional>

#include "core/geometry.hpp"

namespace morphnav::slam {

struct PinholeIntrinsics {
  int width = 0;
  int height = 0;
  /// Pixels, OpenCV / ROS camera_info convention: the centre of pixel (u, v) is at (u, v), so
  /// OpenCV keypoint coordinates project and back-project without offsets.
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;

  /// Pixel of a point in the optical frame (z > 0 required; nullopt behind the camera).
  std::optional<core::Vec2> project(const core::Vec3& p) const {
    if (!(p.z() > 1e-9)) return std::nullopt;
    return core::Vec2(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  }
  /// The optical-frame point at pixel (u, v) with depth z.
  core::Vec3 backProject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  bool inImage(const core::Vec2& px, double border = 0.0) const {
    return px.x() >= border && px.y() >= border && px.x() < width - border &&
           px.y() < height - border;
  }
};

/// Stereo depth noise: sigma(z) = coeff z^2 (D455: the error grows with the square of range).
struct DepthModel {
  double min_m = 0.4;
  double max_m = 6.0;
  double noise_coeff = 0.002;  ///< 1/m; 3.2 cm at 4 m
  bool valid(double z) const { return std::isfinite(z) && z >= min_m && z <= max_m; }
  double sigma(double z) const { return noise_coeff * z * z; }
};

struct CameraModel {
  PinholeIntrinsics intrinsics;
  DepthModel depth;
  core::Pose3 body_to_camera;  ///< optical frame in the body (FLU) frame
};

/// Intrinsics of an ideal pinhole with the principal point at the image centre and the given
/// full fields of view (rad), as the simulated D455 renders them.
PinholeIntrinsics intrinsicsFromFov(int width, int height, double hfov_rad, double vfov_rad);

/// Rotation of the optical frame (x right, y down, z forward) in the body FLU frame for a
/// camera looking along body +x, pitched down by `pitch_rad`.
core::Quat opticalInBody(double pitch_rad);

}  // namespace morphnav::slam
