#include "world/world.hpp"

#include "world/ray_solid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace morphnav::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTouchEps = 1e-9;  // faces closer than this touch but do not collide
constexpr int kLeafSize = 4;

core::Aabb merge(const core::Aabb& a, const core::Aabb& b) {
  return {a.min.cwiseMin(b.min), a.max.cwiseMax(b.max)};
}

bool overlaps(const core::Aabb& a, const core::Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

}  // namespace

Solid Solid::box(const core::Vec3& center, const core::Vec3& size, double yaw, bool platform) {
  Solid s;
  s.kind = ShapeKind::kBox;
  s.center = center;
  s.half_extents = 0.5 * size;
  s.yaw = yaw;
  s.platform = platform;
  return s;
}

Solid Solid::cylinder(const core::Vec2& center_xy, double radius, double z_min, double z_max) {
  Solid s;
  s.kind = ShapeKind::kCylinder;
  s.center = {center_xy.x(), center_xy.y(), 0.5 * (z_min + z_max)};
  s.half_extents = {radius, radius, 0.5 * (z_max - z_min)};
  return s;
}

core::Aabb Solid::aabb() const {
  core::Vec3 h = half_extents;
  if (kind == ShapeKind::kBox) {
    const double c = std::abs(std::cos(yaw)), s = std::abs(std::sin(yaw));
    h.x() = c * half_extents.x() + s * half_extents.y();
    h.y() = s * half_extents.x() + c * half_extents.y();
  }
  return {center - h, center + h};
}

bool Solid::footprintContains(double x, double y) const {
  const double dx = x - center.x(), dy = y - center.y();
  if (kind == ShapeKind::kCylinder) return dx * dx + dy * dy <= radius() * radius();
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::abs(lx) <= half_extents.x() && std::abs(ly) <= half_extents.y();
}

World::World(const core::Aabb& bounds, double ground_height, std::vector<Solid> solids)
    : bounds_(bounds), ground_height_(ground_height), solids_(std::move(solids)) {
  for (std::size_t i = 0; i < solids_.size(); ++i) {
    const Solid& s = solids_[i];
    if (!(s.half_extents.array() > 0.0).all() || !s.center.allFinite() || !std::isfinite(s.yaw)) {
      throw std::invalid_argument("World: solid " + std::to_string(i) +
                                  " needs finite centre/yaw and positive sizes");
    }
    (s.platform ? platform_ids_ : obstacle_ids_).push_back(static_cast<int>(i));
    solid_boxes_.push_back(s.aabb());
    cos_sin_.emplace_back(std::cos(s.yaw), std::sin(s.yaw));
    order_.push_back(static_cast<int>(i));
  }
  if (!solids_.empty()) buildBvh(0, static_cast<int>(solids_.size()));
}

int World::buildBvh(int first, int count) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  core::Aabb box = solid_boxes_[order_[first]];
  for (int i = first + 1; i < first + count; ++i)
    box = merge(box, solid_boxes_[order_[i]]);
  nodes_[id].box = box;
  if (count <= kLeafSize) {
    nodes_[id].first = first;
    nodes_[id].count = count;
    return id;
  }
  // Median split of the centres along the longest axis.
  int axis = 0;
  box.size().maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                   [&](int a, int b) {
                     return solid_boxes_[a].center()[axis] < solid_boxes_[b].center()[axis];
                   });
  const int left = buildBvh(first, mid - first);
  const int right = buildBvh(mid, first + count - mid);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

template <typename Visit>
void World::visitOverlapping(const core::Aabb& query, Visit&& visit) const {
  if (nodes_.empty()) return;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& n = nodes_[stack[--top]];
    if (!overlaps(n.box, query)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        if (overlaps(solid_boxes_[order_[i]], query)) visit(order_[i]);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
}

namespace {

using ray::intersectSolid;
using ray::slab;

}  // namespace

std::optional<RayHit> World::raycast(const core::Vec3& origin, const core::Vec3& unit_direction,
                                     double max_range) const {
  std::optional<RayHit> best;
  double best_t = max_range;
  const core::Vec3& o = origin;
  const core::Vec3& d = unit_direction;
  // Ground plane.
  if (o.z() <= ground_height_) {
    best = RayHit{0.0, o, core::Vec3::UnitZ(), -1, o.head<2>()};
    return best;
  }
  if (d.z() < 0.0) {
    const double t = (ground_height_ - o.z()) / d.z();
    if (t <= best_t) {
      const core::Vec3 p(o.x() + t * d.x(), o.y() + t * d.y(), ground_height_);
      best = RayHit{t, p, core::Vec3::UnitZ(), -1, p.head<2>()};
      best_t = t;
    }
  }
  if (nodes_.empty()) return best;
  const core::Vec3 inv_d = d.cwiseInverse();
  // Front-to-back BVH traversal, pruned by the closest hit so far.
  std::pair<int, double> stack[64];
  int top = 0;
  double t_root;
  if (slab(nodes_[0].box, o, inv_d, best_t, t_root)) stack[top++] = {0, t_root};
  RayHit hit;
  while (top > 0) {
    const auto [ni, t_node] = stack[--top];
    if (t_node > best_t) continue;
    const BvhNode& n = nodes_[ni];
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int sid = order_[i];
        double t_box;
        if (!slab(solid_boxes_[sid], o, inv_d, best_t, t_box)) continue;
        if (intersectSolid(solids_[sid], cos_sin_[sid], o, d, best_t, hit) &&
            hit.distance <= best_t) {
          hit.object_id = sid;
          best = hit;
          best_t = hit.distance;
        }
      }
      continue;
    }
    double tl = kInf, tr = kInf;
    const bool hl = slab(nodes_[n.left].box, o, inv_d, best_t, tl);
    const bool hr = slab(nodes_[n.right].box, o, inv_d, best_t, tr);
    // Push the farther child first so the nearer one is visited first.
    if (hl && hr) {
      if (tl < tr) {
        stack[top++] = {n.right, tr};
        stack[top++] = {n.left, tl};
      } else {
        stack[top++] = {n.left, tl};
        stack[top++] = {n.right, tr};
      }
    } else if (hl) {
      stack[top++] = {n.left, tl};
    } else if (hr) {
      stack[top++] = {n.right, tr};
    }
  }
  return best;
}

namespace {

// Separating-axis test of two rectangles in the plane (centre, half sizes, axis (cos, sin)).
bool rectanglesOverlap(const core::Vec2& c1, const core::Vec2& h1, const core::Vec2& a1,
                       const core::Vec2& c2, const core::Vec2& h2, const core::Vec2& a2) {
  const core::Vec2 axes[4] = {a1, {-a1.y(), a1.x()}, a2, {-a2.y(), a2.x()}};
  const core::Vec2 u1[2] = {axes[0], axes[1]}, u2[2] = {axes[2], axes[3]};
  const core::Vec2 dc = c2 - c1;
  for (const core::Vec2& ax : axes) {
    const double r1 = h1.x() * std::abs(u1[0].dot(ax)) + h1.y() * std::abs(u1[1].dot(ax));
    const double r2 = h2.x() * std::abs(u2[0].dot(ax)) + h2.y() * std::abs(u2[1].dot(ax));
    if (std::abs(dc.dot(ax)) >= r1 + r2 - kTouchEps) return false;
  }
  return true;
}

bool rectangleCircleOverlap(const core::Vec2& c, const core::Vec2& h, const core::Vec2& axis,
                            const core::Vec2& centre, double r) {
  const core::Vec2 rel = centre - c;
  const double lx = axis.x() * rel.x() + axis.y() * rel.y();
  const double ly = -axis.y() * rel.x() + axis.x() * rel.y();
  const double dx = std::max(std::abs(lx) - h.x(), 0.0);
  const double dy = std::max(std::abs(ly) - h.y(), 0.0);
  const double gap = r - std::sqrt(dx * dx + dy * dy);
  return gap > kTouchEps;
}

}  // namespace

bool World::boxCollides(const core::Vec3& center, const core::Vec3& half_extents,
                        double yaw) const {
  if (center.z() - half_extents.z() < ground_height_ - kTouchEps) return true;
  const Solid probe = Solid::box(center, 2.0 * half_extents, yaw);
  const core::Vec2 axis(std::cos(yaw), std::sin(yaw));
  bool hit = false;
  visitOverlapping(probe.aabb(), [&](int sid) {
    if (hit) return;
    const Solid& s = solids_[sid];
    const double z_overlap = std::min(probe.zMax(), s.zMax()) - std::max(probe.zMin(), s.zMin());
    if (z_overlap <= kTouchEps) return;
    if (s.kind == ShapeKind::kCylinder) {
      hit = rectangleCircleOverlap(center.head<2>(), half_extents.head<2>(), axis,
                                   s.center.head<2>(), s.radius());
    } else {
      hit = rectanglesOverlap(center.head<2>(), half_extents.head<2>(), axis, s.center.head<2>(),
                              s.half_extents.head<2>(), cos_sin_[sid]);
    }
  });
  return hit;
}

bool World::pointOccupied(const core::Vec3& p) const {
  if (p.z() < ground_height_) return true;
  bool inside = false;
  visitOverlapping({p, p}, [&](int sid) {
    const Solid& s = solids_[sid];
    inside =
        inside || (p.z() >= s.zMin() && p.z() <= s.zMax() && s.footprintContains(p.x(), p.y()));
  });
  return inside;
}

double World::surfaceHeightAt(double x, double y) const {
  double z = ground_height_;
  const core::Aabb column{{x, y, -kInf}, {x, y, kInf}};
  visitOverlapping(column, [&](int sid) {
    const Solid& s = solids_[sid];
    if (s.platform && s.footprintContains(x, y)) z = std::max(z, s.zMax());
  });
  return z;
}

}  // namespace morphnav::world
