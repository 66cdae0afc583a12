#pragma once
// Procedural surface texture for the simulated camera: a random mosaic of tiles on every
// surface (from RayHit::surface_uv), so that tile junctions give corner features and no two
// places look alike (bag-of-words loop closure needs distinctive appearance), with a colour
// per object and Lambert shading.

#include <array>
#include <cstdint>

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

/// Background where a ray hits nothing.
inline constexpr Rgb kSkyColor = {178, 196, 214};

}  // namespace morphnav::sim
