#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "robot/energy_model.hpp"
#include "sim/scripted_mission.hpp"
#include "sim_test_util.hpp"
#include "world/scenario.hpp"

using namespace morphnav;
using namespace morphnav::sim;

namespace {

// Runs the cast_arena script with a seed; returns the trajectory log.
std::string castArenaLog(std::uint64_t seed, bool* ok = nullptr) {
  const auto scenario = world::loadBuiltinScenario("cast_arena");
  SimParams p;
  p.seed = seed;
  Simulation sim = Simulation::fromScenario(scenario, p);
  ScriptedMission mission(castArenaScript());
  const bool done = mission.run(sim, 300.0);
  if (ok) *ok = done;
  EXPECT_TRUE(done) << mission.error() << " after step " << mission.completedSteps();
  return sim.trajectoryCsv();
}

// A clock that only moves when asked to sleep: pacing must go through it.
class FakeWallClock final : public core::Clock {
 public:
  std::int64_t nowNs() const override { return now_; }
  void sleepFor(double s) override {
    if (s > 0) now_ += core::secondsToNs(s), ++sleeps;
  }
  bool isSimulated() const override { return false; }
  int sleeps = 0;

 private:
  std::int64_t now_ = 0;
};

}  // namespace

TEST(Simulation, CastArenaMissionCompletesWithoutFailures) {
  const auto scenario = world::loadBuiltinScenario("cast_arena");
  Simulation sim = Simulation::fromScenario(scenario);
  ScriptedMission mission(castArenaScript());
  ASSERT_TRUE(mission.run(sim, 300.0)) << mission.error() << " at " << mission.completedSteps();
  EXPECT_EQ(sim.collisionCount(), 0);
  const auto& p = sim.vehicle().pose().position;
  EXPECT_LT(std::hypot(p.x() - 3.2, p.y() + 1.0), 0.2);
  const auto& b = sim.vehicle().battery();
  EXPECT_GT(b.energyJ(EnergyBucket::kGround), 0.0);
  EXPECT_GT(b.energyJ(EnergyBucket::kAir), 0.0);
  EXPECT_NEAR(b.energyJ(EnergyBucket::kTransition), 192.0 + 144.0, 1e-6);  // two morphs
  EXPECT_NEAR(b.energyDrawnJ(),
              b.energyJ(EnergyBucket::kGround) + b.energyJ(EnergyBucket::kAir) +
                  b.energyJ(EnergyBucket::kTransition),
              1e-6);
}

TEST(Simulation, SameSeedIsByteIdenticalDifferentSeedDiffers) {
  const std::string a = castArenaLog(7);
  const std::string b = castArenaLog(7);
  const std::string c = castArenaLog(8);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Simulation, PacedRunsSleepOnlyThroughTheGivenClock) {
  SimParams p;
  p.real_time = true;
  p.real_time_factor = 2.0;  // twice as fast as the wall clock
  Simulation sim(test_util::flatWorld(), robot::builtinM4Profile(),
                 core::Pose3::fromXyzYaw(0, 0, 0, 0), p);
  FakeWallClock wall;
  sim.setPacingClock(&wall);
  sim.runFor(4.0);
  EXPECT_GT(wall.sleeps, 0);
  // 4 s of sim time at factor 2 -> 2 s of wall time (minus the last step, not yet paced).
  EXPECT_NEAR(wall.now(), 2.0, 0.01);
  EXPECT_NEAR(sim.time(), 4.0, 1e-12);
}

TEST(Simulation, TimeAdvancesInWholeSteps) {
  Simulation sim(test_util::flatWorld(), robot::builtinM4Profile(),
                 core::Pose3::fromXyzYaw(0, 0, 0, 0));
  for (int i = 0; i < 1000; ++i)
    sim.step();
  EXPECT_EQ(sim.clock().nowNs(), 5'000'000'000);
  EXPECT_TRUE(sim.clock().isSimulated());
}

TEST(Simulation, StartInsideAnObstacleIsRejected) {
  world::Solid box = world::Solid::box({0.0, 0.0, 0.5}, {1.0, 1.0, 1.0});
  EXPECT_THROW(Simulation(test_util::flatWorld({box}), robot::builtinM4Profile(),
                          core::Pose3::fromXyzYaw(0, 0, 0, 0)),
               std::invalid_argument);
}

TEST(Simulation, CameraFramesAtTheirRateWhenEnabled) {
  SimParams p;
  p.camera.enabled = true;
  p.camera.width = 160;
  p.camera.height = 120;
  p.camera.rate_hz = 5.0;
  Simulation sim = Simulation::fromScenario(world::loadBuiltinScenario("cast_arena"), p);
  int frames = 0;
  for (int i = 0; i < 200; ++i) {  // 1 s
    sim.step();
    if (auto f = sim.takeFrame()) {
      ++frames;
      EXPECT_EQ(f->stamp_ns, sim.clock().nowNs());
      EXPECT_EQ(f->depth.size(), 160u * 120u);
    }
  }
  EXPECT_EQ(frames, 6);  // the first step, then every 0.2 s up to and including t = 1 s
}

TEST(SimParams, LoadsAndValidatesTheSimBlock) {
  const auto node = core::ConfigNode::loadString(
      "step_s: 0.002\nseed: 9\nair:\n  command_latency_s: 0.5\n  wind:\n    enabled: true\n"
      "    mean_mps: [1, 0, 0]\ncamera:\n  width: 640\n  height: 480\n",
      "<test>");
  const SimParams p = loadSimParams(node);
  EXPECT_DOUBLE_EQ(p.step_s, 0.002);
  EXPECT_EQ(p.seed, 9u);
  EXPECT_DOUBLE_EQ(p.air.command_latency_s, 0.5);
  EXPECT_TRUE(p.air.wind_enabled);
  EXPECT_DOUBLE_EQ(p.air.wind_mean_mps.x(), 1.0);
  EXPECT_EQ(p.camera.width, 640);
  EXPECT_DOUBLE_EQ(p.ground.slip_sigma, GroundSimParams{}.slip_sigma);  // default kept

  for (const char* bad : {"stepp_s: 0.01\n", "camera:\n  width: 2000\n",
                          "air:\n  command_latency_s: -1\n", "camera:\n  max_range_m: 0.2\n"}) {
    const auto n = core::ConfigNode::loadString(bad, "<bad>");
    EXPECT_THROW(loadSimParams(n), core::ConfigError) << bad;
  }
}

TEST(Simulation, MeasuredEnergyIsComparableWithThePlannerModel) {
  // The planner's edge costs for the scripted path vs what the simulated actuators drew.
  const auto scenario = world::loadBuiltinScenario("cast_arena");
  Simulation sim = Simulation::fromScenario(scenario);
  ScriptedMission mission(castArenaScript());
  ASSERT_TRUE(mission.run(sim, 300.0));
  const robot::EnergyModel model(scenario.robot);
  using core::Vec3;
  const Vec3 start = scenario.start.position;
  const double ground_pred = model.groundEdgeCost(start, {-3.3, -1.0, 0}) +
                             model.groundEdgeCost({-3.3, -1.0, 0}, {-2.5, 2.0, 0}) +
                             model.groundEdgeCost({1.5, 1.0, 0}, {3.2, -1.0, 0});
  const double air_pred = model.flyingEdgeCost({-2.5, 2.0, 0}, {-2.5, 2.0, 1.5}) +
                          model.flyingEdgeCost({-2.5, 2.0, 1.5}, {1.5, 1.0, 1.5}) +
                          model.flyingEdgeCost({1.5, 1.0, 1.5}, {1.5, 1.0, 0});
  const auto& b = sim.vehicle().battery();
  const double ground = b.energyJ(EnergyBucket::kGround), air = b.energyJ(EnergyBucket::kAir);
  std::printf("ground: predicted %.0f J, measured %.0f J; air: predicted %.0f J, measured %.0f J\n",
              ground_pred, ground, air_pred, air);
  // Driving: the pure pursuit turns on the spot and stands still at times; within 2x.
  EXPECT_GT(ground, 0.5 * ground_pred);
  EXPECT_LT(ground, 2.0 * ground_pred);
  // Flying costs more than the model: the 1 s latency and settling are spent hovering.
  EXPECT_GT(air, air_pred);
  EXPECT_LT(air, 4.0 * air_pred);
}
