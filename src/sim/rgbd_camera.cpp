#include "sim/rgbd_camera.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

#include "sim/rng.hpp"

#include "world/ray_solid.hpp"

namespace morphnav::sim {

using core::Vec3;

namespace {

constexpr int kTile = 8;                 // tile edge, pixels
constexpr int kMaxTileCandidates = 16;   // a tile with more solids left uses World::raycast
constexpr int kMaxFrameCandidates = 64;  // a frame with more solids in view: World::raycast only
constexpr double kInf = std::numeric_limits<double>::infinity();

// World::raycast's own kernels, so that every hit is bit-identical.
using world::ray::intersectSolid;
using world::ray::slab;

// A solid as World::raycast sees it (bounds and yaw cos/sin computed by the same expressions as
// World's constructor), plus its bounds as centre / half size for culling.
struct SceneSolid {
  int id = 0;
  const world::Solid* solid = nullptr;
  core::Vec2 cos_sin;
  core::Aabb box;
  Vec3 center, half;
  double margin = 0.0;  ///< culling margin, m (see mayBeHit)
};

// The rays through a rectangle of pixel edges [u0, u1) x [v0, v1): a pyramid with its apex at the
// camera centre, as the outward normals (map frame) of its four sides and of the plane z_opt = 0.
// A pixel centre lies half a pixel inside every side, so its ray is strictly inside.
using Pyramid = std::array<Vec3, 5>;

Pyramid pyramidOf(const CameraIntrinsics& k, const Eigen::Matrix3d& rot, int u0, int u1, int v0,
                  int v1) {
  const double a = (u0 - k.cx) / k.fx, b = (u1 - k.cx) / k.fx;
  const double c = (v0 - k.cy) / k.fy, e = (v1 - k.cy) / k.fy;
  return {rot * Vec3(-1.0, 0.0, a), rot * Vec3(1.0, 0.0, -b), rot * Vec3(0.0, -1.0, c),
          rot * Vec3(0.0, 1.0, -e), rot * Vec3(0.0, 0.0, -1.0)};
}

// False only when no ray inside the pyramid comes, over [0, reach] from the camera centre o,
// within s.margin of the solid's bounds. Then World::raycast's slab test of those bounds fails for
// each of these rays whatever its current best distance (<= reach): a miss by a margin shows as a
// gap of at least s.margin between the slab parameter intervals (|d| = 1), and rounding moves
// them by about 1e-16 of the scene scale, which s.margin exceeds by nine orders of magnitude. So
// the solid can be left out of these rays without changing any result. Tested against boxes grown
// by 2 margins (sides) and 3 margins (range), which also absorbs the rounding of this test.
bool mayBeHit(const SceneSolid& s, const Vec3& o, const Pyramid& pyramid, double reach) {
  const Vec3 rel = s.center - o;
  const Vec3 grown = s.half + Vec3::Constant(2.0 * s.margin);
  for (const Vec3& n : pyramid) {
    if (n.dot(rel) - n.cwiseAbs().dot(grown) > 0.0) return false;
  }
  const Vec3 gap = (rel.cwiseAbs() - s.half).cwiseMax(0.0);
  return gap.norm() <= reach + 3.0 * s.margin;
}

// One pixel's ray after World::raycast's ground-plane step.
struct PixelRay {
  Vec3 d;               // map frame, unit
  double max_t = 0.0;   // the range limit passed to World::raycast
  double best_t = 0.0;  // max_t, or the ground hit when nearer
  bool ground = false;
};

}  // namespace

struct RgbdCamera::FrameJob {
  const world::World& world;
  core::Vec3 origin;
  Eigen::Matrix3d rot;
  double ground = 0.0;
  bool world_only = false;         ///< every pixel through World::raycast
  std::vector<SceneSolid> solids;  ///< solids that may be visible in this frame
  SurfaceShader shader;
  std::uint64_t noise_prefix = 0;  ///< hashOf(seed, frame, i, c) = mix64(mix64(prefix ^ i) ^ c)
};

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
  max_t_.reserve(rays_.size());
  for (const Vec3& d : rays_) {
    max_t_.push_back(params_.max_range_m / d.z());
    max_ray_length_ = std::max(max_ray_length_, max_t_.back());
  }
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

  const auto& solids = world.solids();
  FrameJob job{world,
               cam.position,
               cam.orientation.toRotationMatrix(),
               world.groundHeight(),
               false,
               {},
               SurfaceShader(texture_, static_cast<int>(solids.size())),
               mix64(mix64(seed_) ^ f.index)};
  const Vec3& o = job.origin;
  // A camera at or below the ground sees the ground at distance 0 everywhere (World::raycast's
  // first case); a non-finite pose is not worth a fast path.
  job.world_only = !(o.z() > job.ground) || !o.allFinite() || !job.rot.allFinite();
  if (!job.world_only) {
    const Pyramid view =
        pyramidOf(intrinsics_, job.rot, 0, intrinsics_.width, 0, intrinsics_.height);
    const double scale = 1.0 + o.lpNorm<Eigen::Infinity>() + max_ray_length_;
    for (std::size_t i = 0; i < solids.size(); ++i) {
      SceneSolid s;
      s.id = static_cast<int>(i);
      s.solid = &solids[i];
      s.cos_sin = {std::cos(solids[i].yaw), std::sin(solids[i].yaw)};
      s.box = solids[i].aabb();
      s.center = 0.5 * (s.box.min + s.box.max);
      s.half = 0.5 * (s.box.max - s.box.min);
      s.margin =
          1e-6 * (scale + s.center.lpNorm<Eigen::Infinity>() + s.half.lpNorm<Eigen::Infinity>());
      if (mayBeHit(s, o, view, max_ray_length_)) job.solids.push_back(s);
    }
    // Tile culling is linear in the solids in view; past a few dozen the BVH is the better bet.
    if (job.solids.size() > kMaxFrameCandidates) job.world_only = true;
  }

  const int tile_rows = (intrinsics_.height + kTile - 1) / kTile;
  int threads =
      params_.threads > 0 ? params_.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, tile_rows);
  // Tile rows are handed out one at a time (the cost per row varies a lot); the image does not
  // depend on which thread renders a row.
  std::atomic<int> next_row{0};
  auto work = [&] {
    for (int r = next_row.fetch_add(1); r < tile_rows; r = next_row.fetch_add(1))
      renderTileRow(job, r, f);
  };
  if (threads == 1) {
    work();
    return f;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(work);
  work();
  for (auto& th : pool)
    th.join();
  return f;
}

void RgbdCamera::renderTileRow(const FrameJob& job, int tile_row, RgbdFrame& f) const {
  const int w = intrinsics_.width;
  const int v0 = tile_row * kTile, v1 = std::min(intrinsics_.height, v0 + kTile);
  const Vec3& o = job.origin;
  std::array<PixelRay, kTile * kTile> px;
  std::array<int, kMaxTileCandidates> cand;
  world::RayHit hit_store, best, h;  // reused: a RayHit is 88 bytes
  SurfaceShader::Memo memo;
  for (int u0 = 0; u0 < w; u0 += kTile) {
    const int u1 = std::min(w, u0 + kTile);
    // World::raycast's first step per pixel (the same expressions): direction, range limit
    // (on z, so it grows towards the image corners) and the ground plane.
    double reach = 0.0;
    int p = 0;
    for (int v = v0; v < v1; ++v) {
      for (int u = u0; u < u1; ++u, ++p) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const Vec3& d_cam = rays_[i];
        PixelRay& r = px[p];
        r.max_t = max_t_[i];
        r.d = job.rot * d_cam;
        r.best_t = r.max_t;
        r.ground = false;
        if (r.d.z() < 0.0) {
          const double t = (job.ground - o.z()) / r.d.z();
          if (t <= r.best_t) {
            r.best_t = t;
            r.ground = true;
          }
        }
        reach = std::max(reach, r.best_t);
      }
    }
    // The solids some ray of this tile may reach.
    int nc = 0;
    bool world_only = job.world_only;
    if (!world_only) {
      const Pyramid tile = pyramidOf(intrinsics_, job.rot, u0, u1, v0, v1);
      for (std::size_t s = 0; s < job.solids.size(); ++s) {
        if (!mayBeHit(job.solids[s], o, tile, reach)) continue;
        if (nc == kMaxTileCandidates) {
          world_only = true;
          break;
        }
        cand[nc++] = static_cast<int>(s);
      }
    }
    p = 0;
    for (int v = v0; v < v1; ++v) {
      for (int u = u0; u < u1; ++u, ++p) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const Vec3& d_cam = rays_[i];
        const PixelRay& r = px[p];
        const world::RayHit* hit = nullptr;
        auto askWorld = [&] {
          if (const auto wh = job.world.raycast(o, r.d, r.max_t)) {
            hit_store = *wh;
            hit = &hit_store;
          }
        };
        if (world_only) {
          askWorld();
        } else if (nc > 0) {
          // Every candidate against the range left after the ground. World::raycast takes
          // solid s iff it passes its slab test (entry e_s) and intersection test (distance d_s)
          // and max(e_s, d_s) <= its best distance so far, then sets the best distance to d_s.
          // Hence, whatever its visiting order, it ends with the nearest solid m when m passes
          // both tests and every other passing s has d_s > d_m and d_s >= max(e_m, d_m). That
          // holds a fortiori when "every other s" includes those that fail only the slab test,
          // so the slab test is needed for m alone. Otherwise (a near tie) ask World itself.
          bool found = false;
          int best_s = -1;
          double best_d = kInf, second = kInf;
          for (int c = 0; c < nc; ++c) {
            const SceneSolid& s = job.solids[cand[c]];
            if (!intersectSolid(*s.solid, s.cos_sin, o, r.d, r.best_t, h) || h.distance > r.best_t)
              continue;
            if (!found || h.distance < best_d) {
              second = best_d;
              best_d = h.distance;
              best = h;
              best_s = cand[c];
              found = true;
            } else {
              second = std::min(second, h.distance);
            }
          }
          if (found) {
            const SceneSolid& m = job.solids[best_s];
            double e = 0.0;
            if (slab(m.box, o, r.d.cwiseInverse(), r.best_t, e) && second > best_d &&
                second >= std::max(e, best_d)) {
              best.object_id = m.id;
              hit = &best;
            } else {
              askWorld();
            }
          }
        }
        if (!world_only && !hit && r.ground) {
          const core::Vec3 g(o.x() + r.best_t * r.d.x(), o.y() + r.best_t * r.d.y(), job.ground);
          hit_store = world::RayHit{r.best_t, g, core::Vec3::UnitZ(), -1, g.head<2>()};
          hit = &hit_store;
        }
        Rgb c = kSkyColor;
        std::uint64_t q = 0;  // hashOf(seed, frame, i, k) = mix64(q ^ k)
        if (params_.noise) q = mix64(job.noise_prefix ^ i);
        if (hit) {
          c = job.shader.shade(*hit, memo);
          double z = hit->distance * d_cam.z();
          if (z >= params_.min_range_m && z <= params_.max_range_m) {
            if (params_.noise && params_.depth_noise_coeff > 0.0) {
              const double g = gaussianFromHashes(mix64(q ^ 1), mix64(q ^ 2));
              z += params_.depth_noise_coeff * z * z * g;
            }
            f.depth[i] = static_cast<float>(std::max(0.0, z));
          }
        }
        if (params_.noise) {  // +-2 levels of sensor noise, also from the pixel hash
          const int jitter = static_cast<int>(mix64(q ^ 3) % 5) - 2;
          for (auto& ch : c)
            ch = static_cast<std::uint8_t>(std::clamp(int{ch} + jitter, 0, 255));
        }
        std::copy(c.begin(), c.end(), f.rgb.begin() + 3 * i);
      }
    }
  }
}

}  // namespace morphnav::sim
