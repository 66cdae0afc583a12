#include <gtest/gtest.h>

#include <cmath>

#include "robot/energy_model.hpp"
#include "robot/robot_profile.hpp"

using namespace morphnav;

TEST(RobotProfile, BuiltinM4MatchesTableI) {
  const auto p = robot::builtinM4Profile();
  EXPECT_EQ(p.name, "m4");
  EXPECT_DOUBLE_EQ(p.mass, 6.0);
  EXPECT_DOUBLE_EQ(p.ugv.length, 0.70);
  EXPECT_DOUBLE_EQ(p.ugv.width, 0.35);
  EXPECT_DOUBLE_EQ(p.uas.width, 0.70);
  EXPECT_DOUBLE_EQ(p.mip.length, 1.00);
  EXPECT_EQ(p.joint_servos, 8);
  EXPECT_NEAR(p.thrustToWeight(), 8.8 / 6.0, 1e-12);
  // 6S 4000 mAh at 3.7 V/cell: 88.8 Wh = 319680 J.
  EXPECT_NEAR(p.battery.capacityJ(), 319680.0, 1e-6);
}

TEST(RobotProfile, DerivedHoverPowerFromMomentumTheory) {
  const auto p = robot::builtinM4Profile();
  const double T = 6.0 * 9.80665;
  const double A = 4 * M_PI * 0.12 * 0.12;
  const double ideal = std::pow(T, 1.5) / std::sqrt(2 * 1.225 * A);
  EXPECT_NEAR(p.idealHoverPowerW(), ideal, 1e-9);
  EXPECT_NEAR(p.power.hover_power_w, ideal / (0.7 * 0.85), 1e-9);
  EXPECT_NEAR(p.power.hover_power_w, 1139.3, 0.1);  // "about 1.2 kW" (DESIGN.md)
  EXPECT_EQ(p.power.hover_source, "derived");
}

TEST(RobotProfile, DerivedDriveAndMorph) {
  const auto p = robot::builtinM4Profile();
  // 0.05 * 58.84 * 0.4 / 0.6 + 4 * 4 + 8 * 0.5
  EXPECT_NEAR(p.power.drive_power_w, 0.05 * 6.0 * 9.80665 * 0.4 / 0.6 + 16.0 + 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(p.power.morph_to_uas_j, 8 * 8.0 * 3.0);
  EXPECT_DOUBLE_EQ(p.power.morph_to_ugv_j, 8 * 6.0 * 3.0);
}

TEST(RobotProfile, OverridesReplaceDerivedValues) {
  const auto p = robot::loadRobotProfile(
      core::ConfigNode::loadString("robot: {name: x, mass_kg: 6.0}\n"
                                   "energy:\n  hover: {power_w: 1500}\n  drive: {power_w: 30}\n"
                                   "  morph: {to_uas: {energy_j: 250}}\n",
                                   "override.yaml"));
  EXPECT_DOUBLE_EQ(p.power.hover_power_w, 1500.0);
  EXPECT_EQ(p.power.hover_source, "override");
  EXPECT_DOUBLE_EQ(p.power.drive_power_w, 30.0);
  EXPECT_DOUBLE_EQ(p.power.morph_to_uas_j, 250.0);
  EXPECT_EQ(p.power.morph_to_ugv_source, "derived");
  const robot::EnergyModel m(p);
  EXPECT_DOUBLE_EQ(m.airCostPerMetre(), 1500.0 / 1.0);
}

TEST(RobotProfile, ChangingAnInputChangesTheDerivedPower) {
  const auto p = robot::loadRobotProfile(core::ConfigNode::loadString(
      "robot: {name: x, mass_kg: 6.0}\nenergy:\n  hover: {figure_of_merit: 0.5}\n", "fm.yaml"));
  EXPECT_NEAR(p.power.hover_power_w, p.idealHoverPowerW() / (0.5 * 0.85), 1e-9);
}
