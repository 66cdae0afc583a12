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

TEST(RobotProfile, CameraBlockHasD455DefaultsAndStrictKeys) {
  const auto p = robot::builtinM4Profile();
  EXPECT_EQ(p.camera.width, 640);
  EXPECT_EQ(p.camera.height, 480);
  EXPECT_DOUBLE_EQ(p.camera.rate_hz, 15.0);
  EXPECT_NEAR(p.camera.hfov_rad, 87.0 * M_PI / 180.0, 1e-4);
  EXPECT_NEAR(p.camera.vfov_rad, 58.0 * M_PI / 180.0, 1e-4);
  EXPECT_DOUBLE_EQ(p.camera.min_range_m, 0.4);
  EXPECT_DOUBLE_EQ(p.camera.max_range_m, 6.0);
  EXPECT_DOUBLE_EQ(p.camera.depth_noise_coeff, 0.002);
  EXPECT_EQ(p.camera.mount_offset, core::Vec3(0.35, 0.0, 0.25));

  const auto ok = robot::loadRobotProfile(core::ConfigNode::loadString(
      "robot: {name: x, mass_kg: 6.0}\ncamera:\n  width: 320\n  mount_pitch_rad: 0.2\n", "c.yaml"));
  EXPECT_EQ(ok.camera.width, 320);
  EXPECT_EQ(ok.camera.height, 480);  // default kept
  EXPECT_DOUBLE_EQ(ok.camera.mount_pitch_rad, 0.2);

  struct Case {
    const char* block;
    const char* key;
    int line;
  } cases[] = {
      {"  widht: 640\n", "camera.widht", 4},                           // unknown key
      {"  width: 2000\n", "camera.width", 4},                          // out of range
      {"  hfov_rad: wide\n", "camera.hfov_rad", 4},                    // wrong type
      {"  max_range_m: 0.3\n", "camera.max_range_m", 4},               // below min_range_m
      {"  mount_offset_m: [0.3, 0.1]\n", "camera.mount_offset_m", 4},  // wrong length
      {"  depth_noise_coeff: .nan\n", "camera.depth_noise_coeff", 4},
  };
  for (const auto& c : cases) {
    const std::string yaml =
        std::string("robot: {name: x, mass_kg: 6.0}\n# camera\ncamera:\n") + c.block;
    try {
      robot::loadRobotProfile(core::ConfigNode::loadString(yaml, "bad_camera.yaml"));
      ADD_FAILURE() << "accepted " << c.block;
    } catch (const core::ConfigError& e) {
      EXPECT_EQ(e.keyPath(), c.key) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.file(), "bad_camera.yaml");
    }
  }
}
