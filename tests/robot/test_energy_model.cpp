// Energy model against hand-computed numbers (profile values chosen so arithmetic is exact).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robot/energy_model.hpp"

using namespace morphnav;
using core::Vec3;
using robot::LocomotionMode;

namespace {
// A round-number profile: m g = 50 N, P_m = 20 W at v_g = 0.5 (40 J/m),
// P_f = 1000 W at v_f = 2 (500 J/m), eta_drive = 0.5.
robot::RobotProfile roundProfile() {
  robot::RobotProfile p;
  p.mass = 5.0;
  p.gravity = 10.0;
  p.ground.cruise_speed = 0.5;
  p.air.cruise_speed = 2.0;
  p.power_inputs.drivetrain_efficiency = 0.5;
  p.power.drive_power_w = 20.0;
  p.power.hover_power_w = 1000.0;
  p.power.morph_to_uas_j = 192.0;
  p.power.morph_to_ugv_j = 144.0;
  return p;
}
}  // namespace

TEST(EnergyModel, GroundEdgeFlat) {
  const robot::EnergyModel m(roundProfile());
  // 3-4-5 triangle: d = 5 m, t = 10 s, 20 W -> 200 J.
  EXPECT_DOUBLE_EQ(m.groundEdgeCost(Vec3(0, 0, 0), Vec3(3, 4, 0)), 200.0);
}

TEST(EnergyModel, GroundEdgeSlopeUpAndDown) {
  const robot::EnergyModel m(roundProfile());
  // Up a ramp: d = 5 (3 horizontal, 4 up): 40*5 + 50*4/0.5 = 200 + 400 = 600 J.
  EXPECT_DOUBLE_EQ(m.groundEdgeCost(Vec3(0, 0, 0), Vec3(3, 0, 4)), 600.0);
  // Down the same ramp: no regeneration, only the driving term = 200 J.
  EXPECT_DOUBLE_EQ(m.groundEdgeCost(Vec3(3, 0, 4), Vec3(0, 0, 0)), 200.0);
}

TEST(EnergyModel, FlyingEdgeLevelClimbDescend) {
  const robot::EnergyModel m(roundProfile());
  // Level 10 m: 1000 W * 10 m / 2 m/s = 5000 J.
  EXPECT_DOUBLE_EQ(m.flyingEdgeCost(Vec3(0, 0, 1), Vec3(6, 8, 1)), 5000.0);
  // Climb 3 m over a 5 m segment (4 horizontal): 500*5 + 50*3 = 2650 J.
  EXPECT_DOUBLE_EQ(m.flyingEdgeCost(Vec3(0, 0, 0), Vec3(4, 0, 3)), 2650.0);
  // Descend the same: 2500 - 150 = 2350 J.
  EXPECT_DOUBLE_EQ(m.flyingEdgeCost(Vec3(4, 0, 3), Vec3(0, 0, 0)), 2350.0);
}

TEST(EnergyModel, FlyingEdgeDescentClampedAtZero) {
  auto p = roundProfile();
  p.power.hover_power_w = 40.0;  // 20 J/m, weaker than m g = 50 N
  const robot::EnergyModel m(p);
  // Vertical descent of 2 m: 20*2 - 50*2 = -60 -> clamped to 0.
  EXPECT_DOUBLE_EQ(m.flyingEdgeCostUnclamped(Vec3(0, 0, 2), Vec3(0, 0, 0)), -60.0);
  EXPECT_DOUBLE_EQ(m.flyingEdgeCost(Vec3(0, 0, 2), Vec3(0, 0, 0)), 0.0);
}

// The roadmap builder's one-square-root form must give the very same costs (roadmap edges are
// compared bit for bit with flightCost()).
TEST(EnergyModel, FlyingCostsBothWaysEqualTwoSingleCalls) {
  auto p = roundProfile();
  p.power.hover_power_w = 40.0;  // also exercises the clamp
  for (const auto& profile : {roundProfile(), p}) {
    const robot::EnergyModel m(profile);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int i = 0; i < 2000; ++i) {
      const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
      const auto [ab, ba] = m.flyingEdgeCostsBothWays(a, b);
      EXPECT_EQ(ab, m.flyingEdgeCost(a, b));
      EXPECT_EQ(ba, m.flyingEdgeCost(b, a));
    }
  }
}

TEST(EnergyModel, TransitionPerDirection) {
  const robot::EnergyModel m(roundProfile());
  EXPECT_DOUBLE_EQ(m.transitionCost(LocomotionMode::kGround, LocomotionMode::kAir), 192.0);
  EXPECT_DOUBLE_EQ(m.transitionCost(LocomotionMode::kAir, LocomotionMode::kGround), 144.0);
  EXPECT_DOUBLE_EQ(m.transitionCost(LocomotionMode::kAir, LocomotionMode::kAir), 0.0);
  EXPECT_THROW(m.transitionCost(LocomotionMode::kGround, LocomotionMode::kMip),
               std::invalid_argument);
}

TEST(EnergyModel, HeuristicHandValues) {
  const robot::EnergyModel m(roundProfile());
  // Flat: 40 J/m * 5 m = 200.
  EXPECT_DOUBLE_EQ(m.heuristic(Vec3(0, 0, 0), Vec3(3, 4, 0)), 200.0);
  // Pure climb of 2 m: r_up = sqrt(500^2 - 40^2) + 50.
  const double r_air = std::sqrt(500.0 * 500.0 - 40.0 * 40.0);
  EXPECT_NEAR(m.heuristic(Vec3(0, 0, 0), Vec3(0, 0, 2)), 2 * (r_air + 50.0), 1e-9);
  // Descent of 2 m: r_down = r_air - 50.
  EXPECT_NEAR(m.heuristic(Vec3(0, 0, 2), Vec3(0, 0, 0)), 2 * (r_air - 50.0), 1e-9);
  // With ramps the cheaper climb is driving: m g / eta = 100 J per metre up.
  EXPECT_NEAR(m.heuristic(Vec3(0, 0, 0), Vec3(0, 0, 2), true), 200.0, 1e-9);
  EXPECT_NEAR(m.heuristic(Vec3(0, 0, 2), Vec3(0, 0, 0), true), 0.0, 1e-9);
  // The paper's form: 40*0 + 500*2 + 50*2 = 1100 for the climb.
  EXPECT_DOUBLE_EQ(m.paperHeuristic(Vec3(0, 0, 0), Vec3(0, 0, 2)), 1100.0);
}

TEST(EnergyModel, PaperHeuristicOverestimatesSteepFlightButOursDoesNot) {
  const robot::EnergyModel m(roundProfile());
  // A steep air edge: 0.1 m horizontal, 3 m up. Its true cost is below the paper's h.
  const Vec3 a(0, 0, 0), b(0.1, 0, 3);
  const double edge = m.flyingEdgeCost(a, b);
  EXPECT_GT(m.paperHeuristic(a, b), edge);
  EXPECT_LE(m.heuristic(a, b), edge + 1e-9);
}

TEST(EnergyModel, HeuristicBoundsEveryEdgeAndIsSubadditive) {
  // Random profiles (incl. weak hover power and driving dearer than flying) and random edges.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-5.0, 5.0), pw(5.0, 3000.0), sp(0.1, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    auto p = roundProfile();
    p.power.hover_power_w = pw(rng);
    p.power.drive_power_w = pw(rng) / 10.0;
    p.air.cruise_speed = sp(rng);
    p.ground.cruise_speed = sp(rng);
    const robot::EnergyModel m(p);
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    EXPECT_LE(m.heuristic(a, b), m.flyingEdgeCost(a, b) + 1e-9);
    const Vec3 b_flat(b.x(), b.y(), a.z());
    EXPECT_LE(m.heuristic(a, b_flat), m.groundEdgeCost(a, b_flat) + 1e-9);
    EXPECT_LE(m.heuristic(a, b, true), m.groundEdgeCost(a, b) + 1e-9);
    EXPECT_LE(m.heuristic(a, b, true), m.flyingEdgeCost(a, b) + 1e-9);
    // Triangle inequality (consistency along any chain of edges).
    EXPECT_LE(m.heuristic(a, c), m.heuristic(a, b) + m.heuristic(b, c) + 1e-9);
    EXPECT_LE(m.heuristic(a, c, true), m.heuristic(a, b, true) + m.heuristic(b, c, true) + 1e-9);
  }
}
