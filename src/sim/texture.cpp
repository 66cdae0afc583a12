#include "sim/texture.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"

namespace morphnav::sim {
namespace {

// Fixed light from above-front: surfaces differ in brightness by orientation.
const core::Vec3& lightDirection() {
  static const core::Vec3 kLight = core::Vec3(0.3, 0.2, 1.0).normalized();
  return kLight;
}

// static_cast<int64_t>(std::floor(x)) without the libm call (x86-64 baseline has no roundsd):
// identical for every |x| < 2^63, where the cast of the floor is defined.
std::int64_t floorToInt(double x) {
  auto t = static_cast<std::int64_t>(x);  // towards zero; exact, |x| < 2^53 or x integral
  if (static_cast<double>(t) > x) --t;
  return t;
}

// floorToInt(x / t) from x * inv_t (inv_t = 1 / t) where that is provably the same, i.e. where x
// * inv_t is not within a few ulps of an integer: both it and the rounded quotient lie within
// 3.02 * 2^-53 |x * inv_t| of the exact quotient, so the rounded quotient is on the same side
// of every integer when x * inv_t is farther than that from one. The others (about 2^-46 of all
// x, and |x / t| >= 2^40) divide.
std::int64_t floorOfQuotient(double x, double t, double inv_t) {
  const double q = x * inv_t;
  if (std::abs(q) < 0x1p40) {  // (also false for NaN)
    const std::int64_t k = floorToInt(q);
    const double frac = q - static_cast<double>(k);  // exact, or within 2^-54 for -1 < q < 0
    const double tol = 0x1p-48 * (std::abs(q) + 1.0);
    if (frac > tol && frac < 1.0 - tol) return k;
  }
  return floorToInt(x / t);
}

}  // namespace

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
  const double shade = 0.45 + 0.55 * std::max(0.0, hit.normal.dot(lightDirection()));
  Rgb out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<std::uint8_t>(std::clamp(255.0 * base[c] * level * shade, 0.0, 255.0));
  return out;
}

SurfaceShader::SurfaceShader(const TextureParams& params, int object_count)
    : params_(params), div_(std::max(1, params.detail_divisions)), light_(lightDirection()) {
  objects_.resize(static_cast<std::size_t>(std::max(0, object_count) + 1));
  for (std::size_t k = 0; k < objects_.size(); ++k) {
    // The same expressions as in shadeHit(), so that every value is bit-identical.
    const bool ground = k == 0;
    const std::uint64_t oid = k;  // object_id + 1
    Object& o = objects_[k];
    o.tile = ground ? params.ground_tile_size_m : params.tile_size_m;
    o.sub = o.tile / div_;
    o.inv_tile = 1.0 / o.tile;
    o.inv_sub = 1.0 / o.sub;
    o.tile_prefix = mix64(mix64(params.seed) ^ oid);
    o.detail_prefix = mix64(mix64(params.seed ^ 0xD37A11) ^ oid);
    const std::uint64_t hc = hashOf(params.seed, oid, 0xC0104);
    std::array<double, 3> base = {0.75, 0.72, 0.66};
    if (!ground) {
      base = {0.35 + 0.65 * unitFromHash(hc), 0.35 + 0.65 * unitFromHash(mix64(hc)),
              0.35 + 0.65 * unitFromHash(mix64(hc + 1))};
    }
    for (int c = 0; c < 3; ++c)
      o.base255[c] = 255.0 * base[c];
  }
}

Rgb SurfaceShader::shade(const world::RayHit& hit, Memo& memo) const {
  const auto k = static_cast<std::size_t>(static_cast<std::int64_t>(hit.object_id) + 1);
  if (hit.object_id < -1 || k >= objects_.size()) return shadeHit(hit, params_);
  const Object& o = objects_[k];
  const double x = hit.surface_uv.x(), y = hit.surface_uv.y();
  const auto ti = static_cast<std::uint64_t>(floorOfQuotient(x, o.tile, o.inv_tile));
  const auto tj = static_cast<std::uint64_t>(floorOfQuotient(y, o.tile, o.inv_tile));
  std::uint64_t si = 0, sj = 0;
  if (div_ > 1) {
    si = static_cast<std::uint64_t>(floorOfQuotient(x, o.sub, o.inv_sub));
    sj = static_cast<std::uint64_t>(floorOfQuotient(y, o.sub, o.inv_sub));
  }
  if (k != memo.object || ti != memo.ti || tj != memo.tj || si != memo.si || sj != memo.sj) {
    // hashOf(seed, oid, a, b) = mix64(mix64(prefix ^ a) ^ b), prefix = mix64(mix64(seed) ^ oid).
    const std::uint64_t h = mix64(mix64(o.tile_prefix ^ ti) ^ tj);
    const double detail =
        div_ > 1 ? params_.detail_contrast *
                       (2.0 * unitFromHash(mix64(mix64(o.detail_prefix ^ si) ^ sj)) - 1.0)
                 : 0.0;
    memo = {k, ti, tj, si, sj, (0.25 + 0.75 * unitFromHash(h)) * (1.0 + detail)};
  }
  const double level = memo.level;
  const double shade = 0.45 + 0.55 * std::max(0.0, hit.normal.dot(light_));
  Rgb out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<std::uint8_t>(std::clamp(o.base255[c] * level * shade, 0.0, 255.0));
  return out;
}

}  // namespace morphnav::sim
