#pragma once
// RGB-D camera modelled on the Intel RealSense D455 (the M4's only exteroceptive sensor):
// pinhole depth + aligned colour, 87 x 58 deg field of view, 0.4-6 m, depth noise
// sigma = k z^2 (stereo: error grows with the square of the distance), mounted at the front of
// the body. Rendering casts one ray per pixel against the world, in 8 x 8 pixel tiles shared out
// over threads; the noise of a pixel is a hash of (seed, frame, pixel), so the image does not
// depend on the thread count.
//
// The image is exactly what World::raycast() gives per pixel: each tile first drops the solids
// that provably no ray of the tile reaches (outside the tile's view pyramid or beyond its
// range, with a margin far above rounding error), then intersects the few that are left with
// the same arithmetic as World::raycast(); a pixel where two solids are hit at (nearly) the same
// distance, so that World's traversal order could decide, is cast with World::raycast() itself.
// tests/sim/test_camera_exact.cpp compares frames against a brute-force reference bit for bit.
//
// Frames follow the RealSense / ROS optical convention: camera frame x right, y down, z
// forward; depth is z (not range) in metres, 0 where there is no valid return.

#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "sim/sim_params.hpp"
#include "sim/texture.hpp"
#include "world/world.hpp"

namespace morphnav::sim {

struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< pixels; pixel (u, v) centre is u+0.5
};

struct RgbdFrame {
  std::int64_t stamp_ns = 0;
  std::uint64_t index = 0;  ///< frame counter (part of the noise hash)
  CameraIntrinsics intrinsics;
  core::Pose3 camera_pose;        ///< optical frame in map (ground truth)
  std::vector<float> depth;       ///< width * height, row-major, metres, 0 = invalid
  std::vector<std::uint8_t> rgb;  ///< width * height * 3, row-major RGB8
  float depthAt(int u, int v) const {
    return depth[static_cast<std::size_t>(v) * intrinsics.width + u];
  }
};

class RgbdCamera {
 public:
  /// Throws std::invalid_argument for a resolution outside 160x120 .. 848x480.
  RgbdCamera(const CameraParams& params, std::uint64_t seed, TextureParams texture = {});

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const CameraParams& params() const { return params_; }
  /// Optical frame in the body (FLU) frame: mount offset and pitch.
  const core::Pose3& mountPose() const { return mount_; }

  /// Renders from a body pose (FLU, map frame).
  RgbdFrame render(const world::World& world, const core::Pose3& body_pose, std::int64_t stamp_ns);
  /// Renders from an optical-frame pose directly (tests, dataset export).
  RgbdFrame renderFromCamera(const world::World& world, const core::Pose3& camera_pose,
                             std::int64_t stamp_ns);
  std::uint64_t framesRendered() const { return next_index_; }

 private:
  struct FrameJob;  // rgbd_camera.cpp
  void renderTileRow(const FrameJob& job, int tile_row, RgbdFrame& frame) const;

  const CameraParams params_;
  const std::uint64_t seed_;
  const TextureParams texture_;
  CameraIntrinsics intrinsics_;
  core::Pose3 mount_;
  std::vector<core::Vec3> rays_;  // unit directions per pixel, optical frame
  std::vector<double> max_t_;     // per pixel: max_range_m / ray z (the depth limit is on z)
  double max_ray_length_ = 0.0;   // the largest max_t_
  std::uint64_t next_index_ = 0;
};

}  // namespace morphnav::sim
