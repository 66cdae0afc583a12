#include "sim/rgbd_camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "sim/rng.hpp"

namespace morphnav::sim {

using core::Vec3;

RgbdCamera::RgbdCamera(const CameraParams& params, std::uint64_t seed, TextureParams texture)
    : params_(params), seed_(seed), texture_(texture) {
  if (params.width < 160 || params.width > 848 || params.height < 120 || params.height > 480) {
    throw std::invalid_argument("camera resolution " + std::to_string(params.width) + "x" +
                                std::to_string(params.height) +
                                " is outside 160x120 .. 848x480 (D455 depth modes)");
  }
  auto& k = intrinsics_;
  k.width = params.width;
  k.height = params.height;
  k.cx = 0.5 * k.width;
  k.cy = 0.5 * k.height;
  k.fx = k.cx / std::tan(0.5 * params.hfov_rad);
  k.fy = k.cy / std::tan(0.5 * params.vfov_rad);
  rays_.reserve(static_cast<std::size_t>(k.width) * k.height);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      rays_.push_back(Vec3((u + 0.5 - k.cx) / k.fx, (v + 0.5 - k.cy) / k.fy, 1.0).normalized());
  // Optical axes in FLU: x_opt = -y_body, y_opt = -z_body, z_opt = x_body; then pitch down.
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const core::Quat pitch(Eigen::AngleAxisd(params.mount_pitch_rad, Vec3::UnitY()));
  mount_ = {params.mount_offset, (pitch * core::Quat(r)).normalized()};
}

RgbdFrame RgbdCamera::render(const world::World& world, const core::Pose3& body_pose,
                             std::int64_t stamp_ns) {
  return renderFromCamera(world, body_pose * mount_, stamp_ns);
}

RgbdFrame RgbdCamera::renderFromCamera(const world::World& world, const core::Pose3& cam,
                                       std::int64_t stamp_ns) {
  RgbdFrame f;
  f.stamp_ns = stamp_ns;
  f.index = next_index_++;
  f.intrinsics = intrinsics_;
  f.camera_pose = cam;
  const std::size_t n = rays_.size();
  f.depth.assign(n, 0.0f);
  f.rgb.assign(3 * n, 0);
  int threads =
      params_.threads > 0 ? params_.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, intrinsics_.height);
  if (threads == 1) {
    renderRows(world, cam, f, 0, intrinsics_.height);
    return f;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int t = 0; t < threads; ++t) {
    const int v0 = intrinsics_.height * t / threads;
    const int v1 = intrinsics_.height * (t + 1) / threads;
    pool.emplace_back([&, v0, v1] { renderRows(world, cam, f, v0, v1); });
  }
  for (auto& th : pool)
    th.join();
  return f;
}

void RgbdCamera::renderRows(const world::World& world, const core::Pose3& cam, RgbdFrame& f, int v0,
                            int v1) const {
  const int w = intrinsics_.width;
  const Eigen::Matrix3d rot = cam.orientation.toRotationMatrix();
  for (int v = v0; v < v1; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Vec3& d_cam = rays_[i];
      // Depth limit on z, so the range limit grows towards the image corners.
      const double max_t = params_.max_range_m / d_cam.z();
      const auto hit = world.raycast(cam.position, rot * d_cam, max_t);
      Rgb c = kSkyColor;
      if (hit) {
        c = shadeHit(*hit, texture_);
        double z = hit->distance * d_cam.z();
        if (z >= params_.min_range_m && z <= params_.max_range_m) {
          if (params_.noise && params_.depth_noise_coeff > 0.0) {
            const double g =
                gaussianFromHashes(hashOf(seed_, f.index, i, 1), hashOf(seed_, f.index, i, 2));
            z += params_.depth_noise_coeff * z * z * g;
          }
          f.depth[i] = static_cast<float>(std::max(0.0, z));
        }
      }
      if (params_.noise) {  // +-2 levels of sensor noise, also from the pixel hash
        const int jitter = static_cast<int>(hashOf(seed_, f.index, i, 3) % 5) - 2;
        for (auto& ch : c)
          ch = static_cast<std::uint8_t>(std::clamp(int{ch} + jitter, 0, 255));
      }
      std::copy(c.begin(), c.end(), f.rgb.begin() + 3 * i);
    }
  }
}

}  // namespace morphnav::sim
