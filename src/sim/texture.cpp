#include "sim/texture.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"

namespace morphnav::sim {

Rgb shadeHit(const world::RayHit& hit, const TextureParams& params) {
  const bool ground = hit.object_id < 0;
  const double tile = ground ? params.ground_tile_size_m : params.tile_size_m;
  const auto oid = static_cast<std::uint64_t>(hit.object_id + 1);
  // Floor division keeps tiles square across negative coordinates.
  const auto ti = static_cast<std::int64_t>(std::floor(hit.surface_uv.x() / tile));
  const auto tj = static_cast<std::int64_t>(std::floor(hit.surface_uv.y() / tile));
  const std::uint64_t h =
      hashOf(params.seed, oid, static_cast<std::uint64_t>(ti), static_cast<std::uint64_t>(tj));
  // A finer mosaic on top (detail_divisions per tile edge, +-detail_contrast): real surfaces have
  // texture at every scale, and without it a camera 0.5 m from a wall sees a few flat tiles and
  // nothing to track.
  const int div = std::max(1, params.detail_divisions);
  const double sub = tile / div;
  const auto si = static_cast<std::int64_t>(std::floor(hit.surface_uv.x() / sub));
  const auto sj = static_cast<std::int64_t>(std::floor(hit.surface_uv.y() / sub));
  const double detail = div > 1 ? params.detail_contrast *
                                      (2.0 * unitFromHash(hashOf(params.seed ^ 0xD37A11, oid,
                                                                 static_cast<std::uint64_t>(si),
                                                                 static_cast<std::uint64_t>(sj))) -
                                       1.0)
                                : 0.0;
  const double level = (0.25 + 0.75 * unitFromHash(h)) * (1.0 + detail);
  // Base colour per object (ground: warm grey), slightly varied per tile.
  const std::uint64_t hc = hashOf(params.seed, oid, 0xC0104);
  std::array<double, 3> base = {0.75, 0.72, 0.66};
  if (!ground) {
    base = {0.35 + 0.65 * unitFromHash(hc), 0.35 + 0.65 * unitFromHash(mix64(hc)),
            0.35 + 0.65 * unitFromHash(mix64(hc + 1))};
  }
  // Fixed light from above-front: surfaces differ in brightness by orientation.
  static const core::Vec3 kLight = core::Vec3(0.3, 0.2, 1.0).normalized();
  const double shade = 0.45 + 0.55 * std::max(0.0, hit.normal.dot(kLight));
  Rgb out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<std::uint8_t>(std::clamp(255.0 * base[c] * level * shade, 0.0, 255.0));
  return out;
}

}  // namespace morphnav::sim
