// Drivable surfaces: a platform top is a second surface at its height; the cast_arena
// enclosure interior is a surface of its own; samples land on free cells of their surface.

#include <gtest/gtest.h>

#include "mapping/costmap_builder.hpp"
#include "mapping/drivable_surfaces.hpp"
#include "mapping/occupancy_map.hpp"
#include "world/scenario.hpp"

namespace morphnav::mapping {
namespace {

TEST(DrivableSurfaces, PlatformIsASecondSurfaceAtItsHeight) {
  const core::Aabb area{{0, 0, 0}, {6, 6, 3}};
  const world::World w(area, 0.0, {world::Solid::box({4, 3, 0.6}, {2, 2, 1.2}, 0.0, true)});
  OccupancyMap map(0.05);
  map.fillFromWorld(w, true);
  CostmapBuilder b(area, 0.0, CostmapParams{});
  b.build(map);
  const DrivableSurfaces s = DrivableSurfaces::extract(b, 0.39);
  ASSERT_EQ(s.surfaces().size(), 2u);
  EXPECT_NEAR(s.surfaces()[0].height, 0.0, 1e-6);
  EXPECT_NEAR(s.surfaces()[1].height, 1.2, 1e-6);
  // The top: 38 x 38 cells inside the lethal side ring, minus those within the inscribed
  // radius (0.175 m = 3.5 cells) of it: 3 cells per side -> 32 x 32.
  EXPECT_EQ(s.surfaces()[1].cells.size(), 32u * 32u);
  EXPECT_EQ(s.surfaceAt(4.0, 3.0), 1);
  EXPECT_EQ(s.surfaceAt(1.0, 1.0), 0);
  EXPECT_EQ(s.surfaceAt(3.02, 3.0), -1);  // the lethal edge
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const core::Vec3 p = s.sample(1, rng);
    EXPECT_DOUBLE_EQ(p.z(), double(float(1.2)));
    EXPECT_EQ(s.surfaceAt(p.x(), p.y()), 1);
    int mx, my;
    ASSERT_TRUE(b.costmap().worldToMap(p.x(), p.y(), mx, my));
    EXPECT_LT(b.costmap().cost(mx, my), kInscribedInflatedObstacle);
  }
  int id = -1, on_top = 0;
  for (int i = 0; i < 2000; ++i) {
    s.sampleAny(rng, &id);
    on_top += id == 1;
  }
  const double frac = s.surfaces()[1].area_m2 / s.totalArea();
  EXPECT_NEAR(on_top / 2000.0, frac, 0.03);
}

TEST(DrivableSurfaces, CastArenaEnclosureIsSeparateFromTheOutside) {
  const world::Scenario sc = world::loadBuiltinScenario("cast_arena");
  OccupancyMap map(sc.mapping.resolution);
  map.fillFromWorld(sc.world, true);
  CostmapBuilder b(sc.world.bounds(), sc.world.groundHeight(),
                   CostmapParams::fromProfile(sc.robot, sc.mapping));
  b.build(map);
  const DrivableSurfaces s = DrivableSurfaces::extract(b, sc.robot.ugv.circumscribedRadius());
  const auto at = [&](const core::Vec3& p) { return s.surfaceAt(p.x(), p.y()); };
  const int outside = at(sc.start.position);
  EXPECT_GE(outside, 0);
  EXPECT_EQ(at(sc.goals[0].position), outside);
  EXPECT_GE(at(sc.goals[1].position), 0);
  EXPECT_NE(at(sc.goals[1].position), outside);
  EXPECT_EQ(at(sc.goals[2].position), at(sc.goals[1].position));
  EXPECT_NEAR(s.surfaces()[at(sc.goals[1].position)].height, 0.0, 1e-6);
}

}  // namespace
}  // namespace morphnav::mapping

namespace morphnav::mapping {
namespace {

// Which surface each goal (and the start) lies on, for every shipped scenario.
std::vector<int> surfaceIds(const std::string& name) {
  const world::Scenario sc = world::loadBuiltinScenario(name);
  OccupancyMap map(sc.mapping.resolution);
  map.fillFromWorld(sc.world, true);
  CostmapBuilder b(sc.world.bounds(), sc.world.groundHeight(),
                   CostmapParams::fromProfile(sc.robot, sc.mapping));
  b.build(map);
  const auto s = DrivableSurfaces::extract(b, sc.robot.ugv.circumscribedRadius());
  std::vector<int> ids{s.surfaceAt(sc.start.position.x(), sc.start.position.y())};
  for (const auto& g : sc.goals)
    ids.push_back(s.surfaceAt(g.position.x(), g.position.y()));
  return ids;
}

TEST(DrivableSurfaces, ShippedScenarioGoalsLieOnTheIntendedSurfaces) {
  EXPECT_EQ(surfaceIds("open_field"), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(surfaceIds("warehouse"), (std::vector<int>{0, 0, 0, 0, 0}));  // aisles passable
  EXPECT_EQ(surfaceIds("gap_detour"), (std::vector<int>{0, 0}));          // connected via the gap
  EXPECT_EQ(surfaceIds("platform"), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(surfaceIds("cast_arena"), (std::vector<int>{0, 0, 1, 1}));
}

}  // namespace
}  // namespace morphnav::mapping
