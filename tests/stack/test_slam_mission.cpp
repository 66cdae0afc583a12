// The paper's experiment on the robot's own pose: the executive and the autopilot run on the
// SLAM's estimate from the simulated D455 + IMU (ground truth only scores it).
#include <gtest/gtest.h>

#include "stack/sim_runner.hpp"

using namespace morphnav;

namespace {

TEST(SlamMission, PaperExperimentOnTheSlamPose) {
  stack::MissionWorld world(world::loadBuiltinScenario("cast_arena"));
  stack::RunOptions opt;
  opt.policy = mission::Policy::kGroundFirst;
  opt.perception = stack::Perception::kSlam;
  const auto r = stack::runSimMission(world, opt);
  EXPECT_EQ(r.outcome, "success");
  for (const auto& g : r.goals)
    EXPECT_TRUE(g.report.reached) << g.report.name;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_FALSE(r.final_armed);
  ASSERT_TRUE(r.slam);
  EXPECT_EQ(r.slam_stats.tracking_losses, 0);
  EXPECT_EQ(r.slam_stats.tracked_frames, r.slam_stats.frames);
  EXPECT_GT(r.slam_stats.frames, 300);  // the camera ran at its rate for the whole mission
  // The bounds for the mission: RMSE <= 3 cm, maximum <= 10 cm.
  EXPECT_LT(r.slam->rmse_m, 0.03);
  EXPECT_LT(r.slam->max_m, 0.10);
}

TEST(SlamMission, FullStackFromAnEmptyMapMeetsTheSlamBounds) {
  // SLAM pose and the map built online from the camera at the profile's 640 x 480 (at 320 x 240
  // the SLAM's yaw drifts by 1 mrad/s on this mission and it does not finish): the paper's
  // mission from nothing, as `morphnav demo` runs it. About a minute of CPU. On this seed
  // ground-first's loop candidates are all aliased matches (8-27 cm off where its error is under
  // 3 cm), which the SLAM's loop confirmation refuses: it closes none, and the re-anchor is
  // covered by LiveMap.ReanchorRebuildsFromKeyframes (and by the demo's energy-optimal run).
  stack::MissionWorld world(world::loadBuiltinScenario("cast_arena"));
  stack::RunOptions opt;
  opt.policy = mission::Policy::kGroundFirst;
  opt.perception = stack::Perception::kSlam;
  opt.map = stack::MapSource::kOnline;
  const auto r = stack::runSimMission(world, opt);
  EXPECT_EQ(r.outcome, "success");
  EXPECT_EQ(r.collisions, 0);
  EXPECT_TRUE(r.sim_failures.empty());
  EXPECT_FALSE(r.final_armed);
  ASSERT_TRUE(r.slam && r.online_map);
  // Every loop closure re-anchored the live map (and told the executive); no wrong closure.
  EXPECT_EQ(r.online_map->stats.reanchors, r.slam_stats.loop_closures);
  EXPECT_GE(r.map_changes, r.online_map->stats.reanchors);
  // The map from the SLAM's poses: most of the true obstacle cells passed, none where the
  // scenario is free.
  EXPECT_GT(r.online_map->lethal_cells_seen, r.online_map->lethal_cells_truth / 2);
  EXPECT_EQ(r.online_map->lethal_cells_false, 0u);
  // The bounds (measured 15 / 29 mm).
  EXPECT_LT(r.slam->rmse_m, 0.03);
  EXPECT_LT(r.slam->max_m, 0.10);
  std::cerr << "SLAM " << r.slam->rmse_m << " / " << r.slam->max_m << " m, "
            << r.slam_stats.loop_closures << " loop closures, " << r.slam_stats.gyro_rejections
            << " weak poses rejected\n";
}

}  // namespace
