#include <gtest/gtest.h>

#include <cmath>

#include "control/dwa_local_planner.hpp"
#include "ground_loop.hpp"
#include "support/random_costmaps.hpp"

using namespace morphnav;

namespace {
const robot::BoxSize kUgv{0.70, 0.35, 0.35};
constexpr double kInflation = 0.55, kDecay = 5.0;

robot::GroundLimits limits() {
  return robot::GroundLimits{};
}

control::FootprintChecker fastChecker() {
  return control::FootprintChecker(
      kUgv, 0.05, control::InflationShape{kUgv.inscribedRadius(), kInflation, kDecay});
}

mapping::Costmap2D inflatedClutter(std::uint32_t seed, double fill) {
  auto map = testutil::clutterCostmap(200, 200, fill, seed, 0.05);
  for (std::size_t i = 0; i < map.cellCount(); ++i) {
    if (map.data()[i] != mapping::kLethalObstacle) map.data()[i] = 0;
  }
  // Walls around the arena, as in every shipped scenario.
  for (int i = 0; i < 200; ++i) {
    map.setCost(i, 0, 254), map.setCost(i, 199, 254), map.setCost(0, i, 254),
        map.setCost(199, i, 254);
  }
  testutil::inflateBruteForce(map, kUgv.inscribedRadius(), kInflation, kDecay);
  return map;
}
}  // namespace

TEST(Dwa, RolloutIsAnExactArc) {
  control::DwaLocalPlanner dwa({}, limits(), fastChecker());
  std::vector<core::Pose2> poses;
  dwa.rollout({1.0, 2.0, 0.0}, {0.5, 0.5}, poses);
  ASSERT_EQ(poses.size(), 17u);
  const double t = 1.7, r = 0.5 / 0.5;
  EXPECT_NEAR(poses.back().x, 1.0 + r * std::sin(0.5 * t), 1e-12);
  EXPECT_NEAR(poses.back().y, 2.0 + r * (1.0 - std::cos(0.5 * t)), 1e-12);
  EXPECT_NEAR(poses.back().yaw, 0.5 * t, 1e-12);
}

TEST(Dwa, CommandStaysInsideTheDynamicWindow) {
  mapping::Costmap2D map(100, 100, 0.05, {0.0, 0.0});
  control::DwaLocalPlanner dwa({}, limits(), fastChecker());
  dwa.setPath({{1.0, 2.5}, {4.0, 2.5}});
  const auto r = dwa.computeVelocity(map, {1.0, 2.5, 0.0}, {0.0, 0.0}, 0.0);
  ASSERT_EQ(r.status, control::LocalPlanStatus::kFollowing);
  EXPECT_EQ(r.total_samples, 400);
  EXPECT_LE(r.cmd.v, limits().max_accel * 0.1 + 1e-12);
  EXPECT_GT(r.cmd.v, 0.0);
  EXPECT_LE(std::abs(r.cmd.w), limits().max_yaw_accel * 0.1 + 1e-12);
  // At cruise, the window is centred on the current twist.
  const auto r2 = dwa.computeVelocity(map, {1.0, 2.5, 0.0}, {0.45, 0.0}, 0.1);
  EXPECT_LE(r2.cmd.v, limits().max_speed + 1e-12);
  EXPECT_GE(r2.cmd.v, 0.45 - limits().max_accel * 0.1 - 1e-12);
}

TEST(Dwa, RejectsEveryRolloutTouchingAnObstacle) {
  mapping::Costmap2D map(100, 100, 0.05, {0.0, 0.0});
  for (int y = 0; y < 100; ++y)
    map.setCost(60, y, mapping::kLethalObstacle);  // wall at x = 3
  testutil::inflateBruteForce(map, kUgv.inscribedRadius(), kInflation, kDecay);
  control::DwaLocalPlanner dwa({}, limits(), fastChecker());
  dwa.setPath({{2.0, 2.5}, {4.5, 2.5}});  // the path goes through the wall
  const control::FootprintChecker exact(kUgv, 0.05, std::nullopt);
  const auto r = dwa.computeVelocity(map, {2.2, 2.5, 0.0}, {0.5, 0.0}, 0.0);
  EXPECT_LT(r.valid_samples, r.total_samples);
  for (const auto& p : r.best_rollout)
    EXPECT_FALSE(exact.check(map, p).collision);
}

TEST(Dwa, RotatesInPlaceWhenThePathIsBehind) {
  mapping::Costmap2D map(100, 100, 0.05, {0.0, 0.0});
  control::DwaLocalPlanner dwa({}, limits(), fastChecker());
  dwa.setPath({{2.5, 2.5}, {1.0, 2.5}});
  const auto r = dwa.computeVelocity(map, {2.5, 2.5, 0.0}, {0.0, 0.0}, 0.0);
  EXPECT_EQ(r.status, control::LocalPlanStatus::kRotatingInPlace);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_NE(r.cmd.w, 0.0);
}

TEST(Dwa, GoalReachedInsideTolerance) {
  mapping::Costmap2D map(100, 100, 0.05, {0.0, 0.0});
  control::DwaLocalPlanner dwa({}, limits(), fastChecker());
  dwa.setPath({{1.0, 1.0}, {2.0, 1.0}});
  EXPECT_EQ(dwa.computeVelocity(map, {1.9, 1.05, 0.0}, {}, 0.0).status,
            control::LocalPlanStatus::kGoalReached);
}

TEST(Dwa, ClosedLoopReachesGoalsInClutterWithoutTouchingObstacles) {
  const auto fast = fastChecker();
  const control::FootprintChecker exact(kUgv, 0.05, std::nullopt);
  int reached = 0, planned = 0;
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    const auto map = inflatedClutter(seed, 0.06);
    // Only worlds where the robot starts clear of obstacles.
    if (exact.check(map, {0.6, 0.6, 0.7}).collision) continue;
    const auto out = testutil::driveToGoal(map, {0.6, 0.6, 0.7}, {9.3, 9.3}, limits(), fast, exact);
    if (!out.planned) continue;
    ++planned;
    reached += out.reached;
    EXPECT_TRUE(out.reached) << "seed " << seed << " after " << out.steps << " steps";
    EXPECT_EQ(out.collisions, 0) << "seed " << seed;
    EXPECT_EQ(out.lethal_rollouts, 0) << "seed " << seed;
  }
  EXPECT_GE(planned, 10);
}

// The observation layer of a live map: the footprint may not enter cells never seen free.
TEST(Dwa, KeepsTheFootprintOffUnseenCellsButMayTurnWhereItStands) {
  mapping::Costmap2D map(100, 100, 0.05, {0.0, 0.0});
  map.enableUnseenLayer();
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 100; ++x)
      map.setUnseen(x, y, x >= 60 && x < 64);  // an unseen strip across the way, x = 3.0..3.2
  }
  const control::FootprintChecker checker = fastChecker();
  // entersUnseen: the strip is entered from the front; what the footprint sweeps turning at
  // the centre cell where the robot stands is exempt, and so is moving within that cell.
  EXPECT_FALSE(checker.entersUnseen(map, {2.0, 2.5, 0.0}, {2.0, 2.5}));
  EXPECT_TRUE(checker.entersUnseen(map, {2.7, 2.5, 0.0}, {2.0, 2.5}));
  EXPECT_FALSE(checker.entersUnseen(map, {2.7, 2.5, 0.0}, {2.7, 2.5}));
  EXPECT_FALSE(checker.entersUnseen(map, {2.7, 2.5, 1.5}, {2.7, 2.5}));    // turning there
  EXPECT_FALSE(checker.entersUnseen(map, {2.74, 2.5, 0.0}, {2.71, 2.5}));  // the same cell
  EXPECT_TRUE(checker.entersUnseen(map, {2.76, 2.5, 0.0}, {2.74, 2.5}));   // the next one
  EXPECT_TRUE(control::FootprintChecker::unseenWithin(map, {2.0, 2.5}, 1.05));
  EXPECT_FALSE(control::FootprintChecker::unseenWithin(map, {2.0, 2.5}, 0.9));

  // Closed loop along a path through the strip: with the rule the front stops short of it.
  const control::FootprintChecker exact(kUgv, 0.05, std::nullopt);
  for (const bool refuse : {true, false}) {
    control::DwaParams params;
    params.refuse_unseen = refuse;
    control::DwaLocalPlanner dwa(params, limits(), checker);
    dwa.setPath({{1.0, 2.5}, {4.5, 2.5}});
    core::Pose2 pose{1.0, 2.5, 0.0};
    control::Twist2 vel;
    double front_max = 0.0;
    for (double t = 0.0; t < 20.0; t += 0.1) {
      const auto r = dwa.computeVelocity(map, pose, vel, t);
      if (r.status == control::LocalPlanStatus::kGoalReached) break;
      vel = r.cmd;
      std::vector<core::Pose2> step;
      control::DwaParams one;
      one.sim_time = one.sim_dt = 0.1;
      control::DwaLocalPlanner(one, limits(), checker).rollout(pose, vel, step);
      pose = step.back();
      front_max = std::max(front_max, pose.x + 0.5 * kUgv.length);
    }
    if (refuse) {
      // Footprint cells are those within half a cell diagonal of the box around the centre
      // cell: at heading 0 they reach 7 cells ahead of it, so the centre stays in a cell
      // before 60 - 7 (x < 2.65) and the front before x = 3.0.
      EXPECT_LT(front_max, 3.0);
      EXPECT_GT(front_max, 2.85);
    } else {
      EXPECT_GT(pose.x, 4.0);  // without the rule the strip is nothing
    }
  }
}
