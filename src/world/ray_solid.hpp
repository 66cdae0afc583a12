#pragma once
// The exact ray kernels of World::raycast: the slab test of an axis-aligned box and the
// ray-solid intersection in the solid's frame. Shared with the simulated camera's tiled renderer
// (src/sim/rgbd_camera.cpp), whose frames must be bit-identical to World::raycast's.

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "core/geometry.hpp"
#include "world/world.hpp"

namespace morphnav::world::ray {

// Slab test of a ray against an AABB, returning the parameter interval (may be empty).
inline bool slab(const core::Aabb& box, const core::Vec3& o, const core::Vec3& inv_d, double t_max,
                 double& t_enter) {
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    double ta = (box.min[a] - o[a]) * inv_d[a];
    double tb = (box.max[a] - o[a]) * inv_d[a];
    if (std::isnan(ta) || std::isnan(tb)) {  // 0 * inf: origin on the slab plane, parallel ray
      if (o[a] < box.min[a] || o[a] > box.max[a]) return false;
      continue;
    }
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  t_enter = t0;
  return true;
}

// A parameter interval with the outward normal (local frame) at its entry.
struct Interval {
  double enter = -std::numeric_limits<double>::infinity();
  double exit = std::numeric_limits<double>::infinity();
  core::Vec3 normal = core::Vec3::Zero();
  void clip(double lo, double hi, const core::Vec3& n_lo) {
    if (lo > enter) {
      enter = lo;
      normal = n_lo;
    }
    exit = std::min(exit, hi);
  }
};

// Intersects the slab |o + t d| <= h along one axis; false when parallel and outside.
inline bool clipAxis(Interval& iv, double o, double d, double h, const core::Vec3& axis) {
  if (d == 0.0) return std::abs(o) <= h;
  const double ta = (-h - o) / d, tb = (h - o) / d;
  if (ta < tb) {
    iv.clip(ta, tb, -axis);
  } else {
    iv.clip(tb, ta, axis);
  }
  return true;
}

// Exact ray-solid intersection in the solid's frame. Returns the entry parameter (0 when the
// origin is inside) or nothing; fills normal and uv of the entry point.
inline bool intersectSolid(const Solid& s, const core::Vec2& cs, const core::Vec3& o,
                           const core::Vec3& d, double t_max, RayHit& hit) {
  const core::Vec3 rel = o - s.center;
  const double c = cs.x(), sn = cs.y();
  // Into the local frame (rotation by -yaw about z); cylinders have yaw 0 by construction.
  const core::Vec3 lo(c * rel.x() + sn * rel.y(), -sn * rel.x() + c * rel.y(), rel.z());
  const core::Vec3 ld(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y(), d.z());
  const core::Vec3& h = s.half_extents;
  Interval iv;
  if (!clipAxis(iv, lo.z(), ld.z(), h.z(), core::Vec3::UnitZ())) return false;
  if (s.kind == ShapeKind::kBox) {
    if (!clipAxis(iv, lo.x(), ld.x(), h.x(), core::Vec3::UnitX())) return false;
    if (!clipAxis(iv, lo.y(), ld.y(), h.y(), core::Vec3::UnitY())) return false;
  } else {
    const double r = h.x();
    const double a = ld.x() * ld.x() + ld.y() * ld.y();
    const double b = lo.x() * ld.x() + lo.y() * ld.y();
    const double cc = lo.x() * lo.x() + lo.y() * lo.y() - r * r;
    if (a == 0.0) {
      if (cc > 0.0) return false;
    } else {
      const double disc = b * b - a * cc;
      if (disc < 0.0) return false;
      const double sq = std::sqrt(disc);
      const double t0 = (-b - sq) / a, t1 = (-b + sq) / a;
      const core::Vec3 p = lo + t0 * ld;
      iv.clip(t0, t1, core::Vec3(p.x() / r, p.y() / r, 0.0));
    }
  }
  if (iv.enter > iv.exit || iv.exit < 0.0 || iv.enter > t_max) return false;
  if (iv.enter <= 0.0) {  // origin inside the solid
    hit.distance = 0.0;
    hit.point = o;
    hit.normal = -d;
    hit.surface_uv.setZero();
    return true;
  }
  const core::Vec3 lp = lo + iv.enter * ld;
  const core::Vec3& n = iv.normal;
  hit.distance = iv.enter;
  hit.point = o + iv.enter * d;
  hit.normal = {c * n.x() - sn * n.y(), sn * n.x() + c * n.y(), n.z()};
  if (s.kind == ShapeKind::kCylinder && n.z() == 0.0) {
    hit.surface_uv = {h.x() * (std::atan2(lp.y(), lp.x()) + std::numbers::pi), lp.z() + h.z()};
  } else if (n.x() != 0.0) {
    hit.surface_uv = {lp.y() + h.y(), lp.z() + h.z()};
  } else if (n.y() != 0.0) {
    hit.surface_uv = {lp.x() + h.x(), lp.z() + h.z()};
  } else {
    hit.surface_uv = {lp.x() + h.x(), lp.y() + h.y()};
  }
  return true;
}

}  // namespace morphnav::world::ray
