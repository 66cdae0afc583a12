// The tiled, culling RGB-D renderer against straightforward references, bit for bit: every
// depth float (as bits) and every RGB byte of whole 640x480 frames, noise on.
//
// Reference pixel loop: the camera's loop as it was before tiling (one ray per pixel, shadeHit(),
// the noise hashes spelled out). Reference ray casts:
//  - brute force: the ground plane, then every solid in index order, each through World::raycast
//    of a world holding that solid alone (so the per-solid arithmetic is World's: no BVH, no
//    culling), the nearest hit winning (a solid wins a tie with the ground, a later solid a tie
//    with an earlier one);
//  - World::raycast of the whole world (what the renderer did before).
// The two may only differ where two solids are hit at the same distance to the last bit and the
// BVH visits them in another order than the index; no pose here has such a pixel except in the
// tie test, whose world is small enough for the BVH to visit in index order. The renderer must
// equal World::raycast there too.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/rgbd_camera.hpp"
#include "sim/rng.hpp"
#include "sim/texture.hpp"
#include "world/scenario.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using core::Vec3;

namespace {

using Cast = std::function<std::optional<world::RayHit>(const Vec3& o, const Vec3& d, double)>;

// Brute force over all solids, each in a world of its own (ground far below, never reached).
class BruteForce {
 public:
  explicit BruteForce(const world::World& w) : ground_(w.bounds(), w.groundHeight(), {}) {
    for (const world::Solid& s : w.solids())
      solo_.emplace_back(w.bounds(), -1e9, std::vector<world::Solid>{s});
  }
  std::optional<world::RayHit> operator()(const Vec3& o, const Vec3& d, double max_t) const {
    std::optional<world::RayHit> best = ground_.raycast(o, d, max_t);
    if (best && best->distance == 0.0 && o.z() <= ground_.groundHeight()) return best;
    double best_t = best ? best->distance : max_t;
    for (std::size_t i = 0; i < solo_.size(); ++i) {
      auto hit = solo_[i].raycast(o, d, best_t);
      if (hit && hit->distance <= best_t) {
        hit->object_id = static_cast<int>(i);
        best = hit;
        best_t = hit->distance;
      }
    }
    return best;
  }

 private:
  world::World ground_;
  std::vector<world::World> solo_;
};

// The renderer's per-pixel loop before tiling, with `cast` for the ray query.
RgbdFrame referenceFrame(const CameraParams& p, std::uint64_t seed, const RgbdFrame& like,
                         const Cast& cast) {
  RgbdFrame f;
  f.index = like.index;
  f.intrinsics = like.intrinsics;
  f.camera_pose = like.camera_pose;
  const CameraIntrinsics& k = like.intrinsics;
  const std::size_t n = static_cast<std::size_t>(k.width) * k.height;
  f.depth.assign(n, 0.0f);
  f.rgb.assign(3 * n, 0);
  const TextureParams texture;
  const core::Pose3& cam = like.camera_pose;
  const Eigen::Matrix3d rot = cam.orientation.toRotationMatrix();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width + u;
      const Vec3 d_cam = Vec3((u + 0.5 - k.cx) / k.fx, (v + 0.5 - k.cy) / k.fy, 1.0).normalized();
      const double max_t = p.max_range_m / d_cam.z();
      const auto hit = cast(cam.position, rot * d_cam, max_t);
      Rgb c = kSkyColor;
      if (hit) {
        c = shadeHit(*hit, texture);
        double z = hit->distance * d_cam.z();
        if (z >= p.min_range_m && z <= p.max_range_m) {
          if (p.noise && p.depth_noise_coeff > 0.0) {
            const double g =
                gaussianFromHashes(hashOf(seed, f.index, i, 1), hashOf(seed, f.index, i, 2));
            z += p.depth_noise_coeff * z * z * g;
          }
          f.depth[i] = static_cast<float>(std::max(0.0, z));
        }
      }
      if (p.noise) {
        const int jitter = static_cast<int>(hashOf(seed, f.index, i, 3) % 5) - 2;
        for (auto& ch : c)
          ch = static_cast<std::uint8_t>(std::clamp(int{ch} + jitter, 0, 255));
      }
      std::copy(c.begin(), c.end(), f.rgb.begin() + 3 * i);
    }
  }
  return f;
}

// Empty when identical; otherwise the number of differing pixels and the first one.
std::string difference(const RgbdFrame& a, const RgbdFrame& b) {
  if (a.depth.size() != b.depth.size() || a.rgb.size() != b.rgb.size()) return "sizes differ";
  std::size_t count = 0, first = 0;
  for (std::size_t i = 0; i < a.depth.size(); ++i) {
    const bool same =
        std::bit_cast<std::uint32_t>(a.depth[i]) == std::bit_cast<std::uint32_t>(b.depth[i]) &&
        a.rgb[3 * i] == b.rgb[3 * i] && a.rgb[3 * i + 1] == b.rgb[3 * i + 1] &&
        a.rgb[3 * i + 2] == b.rgb[3 * i + 2];
    if (!same && count++ == 0) first = i;
  }
  if (count == 0) return {};
  const int w = a.intrinsics.width;
  return std::to_string(count) + " pixels differ, first (" + std::to_string(first % w) + ", " +
         std::to_string(first / w) + "): depth " + std::to_string(a.depth[first]) + " vs " +
         std::to_string(b.depth[first]) + ", red " + std::to_string(a.rgb[3 * first]) + " vs " +
         std::to_string(b.rgb[3 * first]);
}

// Optical-frame pose: at `pos`, heading `yaw`, pitched down by `pitch_down`, rolled by `roll`.
core::Pose3 cameraPose(const Vec3& pos, double yaw, double pitch_down, double roll = 0.0) {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical -> FLU
  const core::Quat body = core::quatFromRpy(roll, pitch_down, yaw);
  return {pos, (body * core::Quat(r)).normalized()};
}

struct Shot {
  std::string name;
  core::Pose3 pose;
  bool body = false;  ///< pose is a body pose (render()), else the optical frame
};

// Renders every shot and compares with both references.
void expectExact(const world::World& w, const std::vector<Shot>& shots, int width = 640,
                 int height = 480) {
  CameraParams p;
  p.width = width;
  p.height = height;
  p.threads = 2;
  const std::uint64_t seed = 11;
  RgbdCamera cam(p, seed);
  const BruteForce brute(w);
  const Cast world_cast = [&](const Vec3& o, const Vec3& d, double t) {
    return w.raycast(o, d, t);
  };
  for (const Shot& s : shots) {
    const RgbdFrame f = s.body ? cam.render(w, s.pose, 0) : cam.renderFromCamera(w, s.pose, 0);
    EXPECT_EQ(difference(f, referenceFrame(p, seed, f, std::cref(brute))), "")
        << s.name << " (brute force)";
    EXPECT_EQ(difference(f, referenceFrame(p, seed, f, world_cast)), "")
        << s.name << " (World::raycast)";
  }
}

std::vector<Shot> arenaShots() {
  return {
      {"start (body pose)", core::Pose3::fromXyzYaw(-3.5, -3.5, 0.0, 0.785), true},
      {"hovering over the wall (body pose)", core::Pose3::fromXyzYaw(0.0, 0.5, 1.4, -0.2), true},
      {"into the arena corner", cameraPose({-4.0, -4.0, 1.0}, -2.356, 0.0)},
      {"enclosure corner from outside", cameraPose({-0.5, -3.0, 0.6}, 0.855, 0.1)},
      {"down into the enclosure", cameraPose({2.25, 0.0, 2.5}, 0.3, 1.2)},
      {"rolled", cameraPose({0.0, 2.0, 1.5}, 2.0, 0.26, 0.44)},
      {"pillar close up", cameraPose({-1.0, 2.6, 1.0}, 1.5708, 0.05)},
      {"inside the crate", cameraPose({-2.0, -1.0, 0.2}, 0.4, 0.0)},
      {"below the ground", cameraPose({0.0, 0.0, -0.1}, 0.0, 0.0)},
      {"straight up", cameraPose({1.0, -3.0, 3.5}, 0.7, -1.5708)},
  };
}

}  // namespace

TEST(CameraExact, CastArenaFramesEqualTheReferences) {
  expectExact(world::loadBuiltinScenario("cast_arena").world, arenaShots());
}

TEST(CameraExact, WarehouseFramesEqualTheReferences) {
  expectExact(world::loadBuiltinScenario("warehouse").world,
              {
                  {"start (body pose)", core::Pose3::fromXyzYaw(8.0, -6.5, 0.0, 3.1416), true},
                  {"along an aisle", cameraPose({-5.0, -4.0, 0.5}, 0.0, 0.0)},
                  {"over the shelves", cameraPose({-3.0, 0.0, 3.5}, -1.0, 0.8)},
                  {"under the conveyor", cameraPose({5.0, 0.0, 1.0}, 0.5, -1.0)},
                  {"barrels", cameraPose({6.0, -3.0, 0.5}, 1.2, 0.15)},
                  {"rolled", cameraPose({0.0, 6.0, 2.0}, -2.5, 0.35, -0.52)},
              });
}

TEST(CameraExact, PartialTilesAndOtherResolutions) {
  // 643 x 477: the last tile column and row are partial.
  const world::World w = world::loadBuiltinScenario("cast_arena").world;
  expectExact(w, {arenaShots()[0], arenaShots()[3], arenaShots()[5]}, 643, 477);
  expectExact(w, {arenaShots()[2]}, 160, 120);
}

TEST(CameraExact, TouchingAndRotatedSolids) {
  // Walls of boxes sharing faces (coplanar fronts: hits on a seam are near ties), rotated boxes
  // whose bounds overlap, cylinders among them, seen obliquely.
  std::vector<world::Solid> solids;
  for (int k = 0; k < 10; ++k)
    solids.push_back(world::Solid::box({3.0, -2.25 + 0.5 * k, 0.75}, {0.2, 0.5, 1.5}));
  for (int k = 0; k < 6; ++k) {
    const double a = 0.4;
    const Vec3 c(1.5 + 0.4 * k * std::cos(a), 1.5 + 0.4 * k * std::sin(a), 0.4 + 0.1 * k);
    solids.push_back(world::Solid::box(c, {0.4, 0.3, 0.8}, a));
  }
  for (int k = 0; k < 4; ++k)
    solids.push_back(world::Solid::cylinder({1.6 + 0.35 * k, -1.5}, 0.175, 0.0, 0.5 + 0.3 * k));
  solids.push_back(world::Solid::box({2.0, 0.0, 1.6}, {1.0, 6.0, 0.2}, 0.0, true));  // overhead
  const world::World w(core::Aabb{Vec3(-10, -10, 0), Vec3(10, 10, 5)}, 0.0, solids);
  expectExact(w, {
                     {"seams, oblique", cameraPose({0.0, -2.0, 0.9}, 0.5, 0.05)},
                     {"seams, head on", cameraPose({0.5, 0.1, 0.75}, 0.0, 0.0)},
                     {"rotated row", cameraPose({0.0, 0.5, 1.2}, 0.6, 0.3, 0.2)},
                     {"cylinders", cameraPose({0.4, -2.2, 0.4}, 0.4, 0.1)},
                 });
}

TEST(CameraExact, TiesGoToWorldRaycast) {
  // Exact ties: solid 1 duplicates solid 0, so World::raycast's visiting order decides (with at
  // most 4 solids its BVH is one leaf in index order: the later solid wins, as in the brute
  // force). Solid 2 shares their front face (hits there differ by rounding only) and solid 3
  // sits on their top face.
  const std::vector<world::Solid> solids = {
      world::Solid::box({3.0, 0.0, 1.0}, {1.0, 2.0, 2.0}),
      world::Solid::box({3.0, 0.0, 1.0}, {1.0, 2.0, 2.0}),
      world::Solid::box({2.75, 0.5, 0.5}, {0.5, 1.0, 1.0}),
      world::Solid::box({3.0, 0.0, 2.5}, {1.0, 2.0, 1.0}),
  };
  const world::World w(core::Aabb{Vec3(-10, -10, 0), Vec3(10, 10, 5)}, 0.0, solids);
  expectExact(w,
              {{"front", cameraPose({0.5, 0.2, 1.2}, 0.1, 0.1)},
               {"oblique", cameraPose({1.0, -2.0, 2.8}, 0.9, 0.4, 0.1)}},
              320, 240);
}

TEST(CameraExact, ManySolidsPerTileAndPerFrame) {
  // A deep stack of 30 slabs in one line of sight: tiles with more candidates than the fast
  // path takes (World::raycast per pixel there).
  std::vector<world::Solid> stack;
  for (int k = 0; k < 30; ++k)
    stack.push_back(
        world::Solid::box({1.0 + 0.15 * k, 0.0, 0.0}, {0.05, 0.2 + 0.05 * k, 0.4 + 0.1 * k}));
  expectExact(world::World(core::Aabb{Vec3(-10, -10, 0), Vec3(10, 10, 5)}, 0.0, stack),
              {{"deep stack", cameraPose({0.0, 0.05, 0.5}, 0.0, 0.1)}}, 320, 240);
  // 150 solids in view: more than the tile culling takes (World::raycast for the frame).
  std::vector<world::Solid> field;
  sim::Rng rng(5, 9);
  for (int k = 0; k < 150; ++k) {
    const Vec3 c(1.0 + 5.0 * rng.uniform(), -3.0 + 6.0 * rng.uniform(), 2.0 * rng.uniform());
    if (k % 3 == 0) {
      field.push_back(world::Solid::cylinder(c.head<2>(), 0.05 + 0.1 * rng.uniform(), c.z(),
                                             c.z() + 0.2 + rng.uniform()));
    } else {
      field.push_back(world::Solid::box(
          c, Vec3(0.1, 0.1, 0.1) + 0.3 * Vec3(rng.uniform(), rng.uniform(), rng.uniform()),
          3.0 * rng.uniform()));
    }
  }
  expectExact(world::World(core::Aabb{Vec3(-10, -10, 0), Vec3(10, 10, 5)}, 0.0, field),
              {{"field", cameraPose({0.0, 0.0, 1.0}, 0.0, 0.1)}}, 320, 240);
}

TEST(CameraExact, SurfaceShaderEqualsShadeHit) {
  // Including u, v exactly on and next to tile and detail-tile edges (where x * (1 / tile)
  // and x / tile may round to different sides of an integer).
  const TextureParams params;
  const SurfaceShader shader(params, 5);
  SurfaceShader::Memo memo;
  sim::Rng rng(3, 4);
  std::vector<double> coords;
  for (int k = -400; k <= 400; ++k) {
    for (const double tile : {params.tile_size_m, params.ground_tile_size_m}) {
      for (const double edge : {k * tile, k * tile / params.detail_divisions}) {
        coords.push_back(edge);
        coords.push_back(std::nextafter(edge, -1e300));
        coords.push_back(std::nextafter(edge, 1e300));
      }
    }
    coords.push_back(20.0 * (2.0 * rng.uniform() - 1.0));
  }
  int checked = 0;
  for (std::size_t k = 0; k < coords.size(); ++k) {
    world::RayHit hit;
    hit.object_id = static_cast<int>(k % 7) - 1;  // -1 (ground) .. 5; 5 is past the table
    hit.surface_uv = {coords[k], coords[(k * 7919) % coords.size()]};
    hit.normal = Vec3(rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5).normalized();
    const Rgb expected = shadeHit(hit, params);
    ASSERT_EQ(shader.shade(hit, memo), expected) << hit.surface_uv.transpose();
    ASSERT_EQ(shader.shade(hit), expected);
    ++checked;
  }
  EXPECT_GT(checked, 10000);
}
