#pragma once
// World geometry of a scenario: a ground plane, solids (boxes rotated about z, vertical
// cylinders) and drivable platforms (boxes whose top face is a drivable surface), with exact
// ray casting (simulated depth camera, tests) and oriented-box collision checks (simulator).
//
// A World is immutable after construction, so every const member is thread-safe.

#include <optional>
#include <string>
#include <vector>

#include "core/geometry.hpp"

namespace morphnav::world {

enum class ShapeKind { kBox, kCylinder };

/// One solid. Boxes may be rotated about +z by `yaw`; cylinders stand upright (axis +z).
struct Solid {
  ShapeKind kind = ShapeKind::kBox;
  core::Vec3 center = core::Vec3::Zero();
  /// Box: half sizes along its own x, y, z. Cylinder: (radius, radius, half height).
  core::Vec3 half_extents = core::Vec3::Constant(0.5);
  double yaw = 0.0;       ///< box only, rad
  bool platform = false;  ///< the top face is a drivable surface
  std::string name;       ///< optional label from the scenario

  static Solid box(const core::Vec3& center, const core::Vec3& size, double yaw = 0.0,
                   bool platform = false);
  static Solid cylinder(const core::Vec2& center_xy, double radius, double z_min, double z_max);

  double radius() const { return half_extents.x(); }
  double zMin() const { return center.z() - half_extents.z(); }
  double zMax() const { return center.z() + half_extents.z(); }
  /// Axis-aligned bounds (of the rotated box / the cylinder).
  core::Aabb aabb() const;
  /// True when the horizontal point (x, y) lies inside the footprint (closed set).
  bool footprintContains(double x, double y) const;
};

struct RayHit {
  double distance = 0.0;  ///< along the unit direction, m
  core::Vec3 point = core::Vec3::Zero();
  core::Vec3 normal = core::Vec3::UnitZ();  ///< outward unit normal of the surface hit
  int object_id = -1;                       ///< index into World::solids(); -1 = ground plane
  /// Coordinates on the hit surface in metres, for procedural textures (ground: world x, y;
  /// box faces: in-face coordinates; cylinder side: arc length, height).
  core::Vec2 surface_uv = core::Vec2::Zero();
};

class World {
 public:
  World() = default;
  /// `solids` are indexed by RayHit::object_id in the given order.
  World(const core::Aabb& bounds, double ground_height, std::vector<Solid> solids);

  const core::Aabb& bounds() const { return bounds_; }
  double groundHeight() const { return ground_height_; }
  /// Every solid (obstacles and platforms); object ids index this vector.
  const std::vector<Solid>& solids() const { return solids_; }
  /// Ids of the solids that are not platforms / that are platforms.
  const std::vector<int>& obstacleIds() const { return obstacle_ids_; }
  const std::vector<int>& platformIds() const { return platform_ids_; }

  /// First surface hit in [0, max_range] along the ray (the ground plane is unbounded).
  /// A ray starting inside a solid hits it at distance 0 with normal -direction.
  /// Const, thread-safe and exact (analytic slab / quadratic tests over a BVH).
  std::optional<RayHit> raycast(const core::Vec3& origin, const core::Vec3& unit_direction,
                                double max_range) const;

  /// Oriented box (half extents in its own frame, rotated by yaw about +z) against every solid
  /// (touching faces do not collide, so a robot may rest on a platform top), and against the
  /// ground plane only when the box reaches below it.
  bool boxCollides(const core::Vec3& center, const core::Vec3& half_extents, double yaw) const;

  /// True when the point is inside a solid or below the ground.
  bool pointOccupied(const core::Vec3& p) const;

  /// Top of the drivable surface under (x, y): the highest platform top containing it, else the
  /// ground plane.
  double surfaceHeightAt(double x, double y) const;

 private:
  struct BvhNode {
    core::Aabb box;
    int left = -1;  ///< inner node: child indices into nodes_; -1 for a leaf
    int right = -1;
    int first = 0;  ///< leaf: range [first, first + count) of order_
    int count = 0;
  };
  int buildBvh(int first, int count);
  /// Calls visit(solid_id) for every solid whose bounds overlap `query`.
  template <typename Visit>
  void visitOverlapping(const core::Aabb& query, Visit&& visit) const;

  core::Aabb bounds_;
  double ground_height_ = 0.0;
  std::vector<Solid> solids_;
  std::vector<int> obstacle_ids_, platform_ids_;
  std::vector<core::Aabb> solid_boxes_;
  std::vector<core::Vec2> cos_sin_;  ///< (cos yaw, sin yaw) per solid
  std::vector<int> order_;           ///< solid ids permuted so that BVH leaves are ranges
  std::vector<BvhNode> nodes_;
};

}  // namespace morphnav::world
