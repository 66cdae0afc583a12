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

}  // namespace
