// Ground navigation on the shipped scenarios: the paper's no_path signal on cast_arena, and
// closed-loop A* + DWA driving a kinematic unicycle through open_field and warehouse.

#include <gtest/gtest.h>

#include "ground_loop.hpp"
#include "mapping/scenario_maps.hpp"
#include "world/scenario.hpp"

using namespace morphnav;

namespace {

struct Fixture {
  world::Scenario sc;
  mapping::ScenarioMaps maps;
};

Fixture load(const std::string& name) {
  auto sc = world::loadBuiltinScenario(name);
  auto maps = mapping::buildScenarioMaps(sc, {false, false});
  return {std::move(sc), std::move(maps)};
}

control::InflationShape shapeOf(const mapping::CostmapParams& p) {
  return {p.inscribed_radius, p.inflation_radius, p.cost_scaling};
}

void driveAllGoals(const std::string& name) {
  const Fixture f = load(name);
  const auto& map = f.maps.costmap.costmap();
  const control::FootprintChecker fast(f.sc.robot.ugv, map.resolution(),
                                       shapeOf(f.maps.costmap.params()));
  const control::FootprintChecker exact(f.sc.robot.ugv, map.resolution(), std::nullopt);
  core::Pose2 pose{f.sc.start.position.x(), f.sc.start.position.y(), f.sc.start.yaw()};
  ASSERT_FALSE(exact.check(map, pose).collision) << name << ": start pose in collision";
  for (const auto& goal : f.sc.goals) {
    const auto out = testutil::driveToGoal(map, pose, goal.position.head<2>(), f.sc.robot.ground,
                                           fast, exact, 300.0);
    ASSERT_TRUE(out.planned) << name << " -> " << goal.name;
    EXPECT_TRUE(out.reached) << name << " -> " << goal.name << " after " << out.steps << " steps";
    EXPECT_EQ(out.collisions, 0) << name << " -> " << goal.name;
    EXPECT_EQ(out.lethal_rollouts, 0) << name << " -> " << goal.name;
    ASSERT_FALSE(out.trajectory.empty());
    pose = out.trajectory.back();
  }
}

}  // namespace

TEST(GroundScenarios, CastArenaEnclosureIsNoPathFromOutside) {
  const Fixture f = load("cast_arena");
  const auto& map = f.maps.costmap.costmap();
  planning::GridAStar astar;
  const core::Vec2 start = f.sc.start.position.head<2>();
  const auto to_wp1 = astar.plan(map, start, f.sc.goals[0].position.head<2>());
  EXPECT_TRUE(to_wp1.ok());
  const auto to_wp2 =
      astar.plan(map, f.sc.goals[0].position.head<2>(), f.sc.goals[1].position.head<2>());
  EXPECT_EQ(to_wp2.status, planning::GridPlanStatus::kNoPath);
  // Bounded by the reachable region: the cells outside the enclosure, not the whole map.
  std::size_t traversable = 0;
  for (std::size_t i = 0; i < map.cellCount(); ++i)
    traversable += astar.traversable(map.data()[i]);
  EXPECT_LT(to_wp2.expansions, traversable);
  EXPECT_GT(to_wp2.expansions, traversable / 2);
  // Inside, waypoint 3 is reachable by ground from waypoint 2.
  EXPECT_TRUE(
      astar.plan(map, f.sc.goals[1].position.head<2>(), f.sc.goals[2].position.head<2>()).ok());
}

TEST(GroundScenarios, ClosedLoopOpenField) {
  driveAllGoals("open_field");
}

TEST(GroundScenarios, ClosedLoopWarehouse) {
  driveAllGoals("warehouse");
}
