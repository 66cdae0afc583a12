#pragma once
// Procedural surface texture for the simulated camera: a random mosaic of tiles on every
// surface (from RayHit::surface_uv), so that tile junctions give corner features and no two
// places look alike (bag-of-words loop closure needs distinctive appearance), with a colour
// per object and Lambert shading.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "world/world.hpp"

namespace morphnav::sim {

using Rgb = std::array<std::uint8_t, 3>;

struct TextureParams {
  double tile_size_m = 0.15;         ///< mosaic tile edge on obstacles and platforms
  double ground_tile_size_m = 0.25;  ///< on the ground plane
  int detail_divisions = 5;          ///< finer tiles per tile edge (1 = none)
  double detail_contrast = 0.15;     ///< their brightness variation, +- fraction
  std::uint64_t seed = 0x6d6f7270;   ///< the scene's look; independent of the noise seed
};

/// Colour of a surface point seen along `view_dir` (unit).
Rgb shadeHit(const world::RayHit& hit, const TextureParams& params);

/// shadeHit() for the objects of one world, with what depends only on the object (hash prefixes,
/// base colour, tile sizes) computed once instead of per pixel. Bit-identical to shadeHit()
/// (tests/sim/test_camera_exact.cpp); ids outside -1 .. object_count-1 go to shadeHit().
class SurfaceShader {
 public:
  SurfaceShader(const TextureParams& params, int object_count);

  /// The tile of the last call, so that neighbouring pixels on one tile skip its hashes (one per
  /// thread; the result does not depend on it).
  struct Memo {
    std::size_t object = static_cast<std::size_t>(-1);
    std::uint64_t ti = 0, tj = 0, si = 0, sj = 0;
    double level = 0.0;
  };
  Rgb shade(const world::RayHit& hit, Memo& memo) const;
  Rgb shade(const world::RayHit& hit) const {
    Memo memo;
    return shade(hit, memo);
  }

 private:
  struct Object {
    double tile = 0.0, sub = 0.0;  ///< mosaic tile and detail tile edge, m
    double inv_tile = 0.0, inv_sub = 0.0;
    std::uint64_t tile_prefix = 0;    ///< first two rounds of hashOf(seed, oid, ti, tj)
    std::uint64_t detail_prefix = 0;  ///< same for the detail hash
    std::array<double, 3> base255{};  ///< 255 * base colour
  };
  TextureParams params_;
  int div_ = 1;
  core::Vec3 light_;
  std::vector<Object> objects_;  ///< index object_id + 1
};

/// Background where a ray hits nothing.
inline constexpr Rgb kSkyColor = {178, 196, 214};

}  // namespace morphnav::sim
