#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"
#include "sim/battery_sim.hpp"
#include "sim_test_util.hpp"

using namespace morphnav;
using namespace morphnav::sim;
using sim::test_util::flatWorld;

namespace {
const robot::RobotProfile kM4 = robot::builtinM4Profile();
}

TEST(Battery, EnergyIntegralIsExactForConstantPower) {
  BatterySim b(kM4.battery, BatterySimParams{});
  for (int i = 0; i < 2000; ++i)
    b.draw(500.0, 0.005, EnergyBucket::kAir);
  for (int i = 0; i < 1000; ++i)
    b.draw(20.0, 0.01, EnergyBucket::kGround);
  EXPECT_NEAR(b.energyJ(EnergyBucket::kAir), 5000.0, 1e-9);
  EXPECT_NEAR(b.energyJ(EnergyBucket::kGround), 200.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.energyJ(EnergyBucket::kTransition), 0.0);
  EXPECT_NEAR(b.energyDrawnJ(), 5200.0, 1e-9);
  EXPECT_GT(b.energyFromCellsJ(), b.energyDrawnJ());  // I^2 R losses
}

TEST(Battery, VoltageSagsWithLoadAndStateOfCharge) {
  BatterySim b(kM4.battery, BatterySimParams{});
  const double ocv = b.openCircuitVoltage();
  EXPECT_NEAR(ocv, 6 * 4.20, 1e-12);
  b.draw(1200.0, 0.001, EnergyBucket::kAir);
  const double r = 6 * 0.006;
  // P = V I with V = V_oc - I R.
  EXPECT_NEAR(b.voltage() * b.current(), 1200.0, 1e-6);
  EXPECT_NEAR(b.voltage(), ocv - b.current() * r, 1e-9);
  EXPECT_LT(b.voltage(), 25.2 - 1.0);
  double last = b.openCircuitVoltage();
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 1000; ++i)
      b.draw(1200.0, 0.01, EnergyBucket::kAir);
    EXPECT_LT(b.openCircuitVoltage(), last);
    last = b.openCircuitVoltage();
  }
  EXPECT_LT(b.stateOfCharge(), 0.9);
  // Charge bookkeeping: SoC = 1 - Ah / capacity.
  EXPECT_NEAR(b.stateOfCharge(), 1.0 - b.chargeDrawnAh() / 4.0, 1e-12);
  // The LiPo curve is monotone.
  for (double s = 0.0; s < 1.0; s += 0.01)
    EXPECT_LT(lipoCellOcv(s), lipoCellOcv(s + 0.01));
}

TEST(Battery, HoverPowerFromThrustMatchesTheProfileDerivation) {
  const double hover = rotorPowerW(kM4, kM4.weightN(), 0.0);
  EXPECT_NEAR(hover, robot::derivePowers(kM4).hover_power_w, 1e-9);
  // Climb: momentum theory, ideal climb power T (v_c/2 + sqrt(v_c^2/4 + v_h^2)).
  const double t = kM4.weightN();
  const double vh = std::sqrt(t / (2.0 * 1.225 * kM4.rotorDiskArea()));
  const double vc = 0.75;
  const double expected =
      t * (vh / 0.7 + 0.5 * vc + std::sqrt(0.25 * vc * vc + vh * vh) - vh) / 0.85;
  EXPECT_NEAR(rotorPowerW(kM4, t, vc), expected, 1e-9);
  EXPECT_GT(rotorPowerW(kM4, t, vc), hover + t * vc * 0.5 / 0.85);
  EXPECT_DOUBLE_EQ(rotorPowerW(kM4, 0.0, 0.0), 0.0);
}

TEST(Battery, DrivePowerAtCruiseMatchesTheProfileDerivation) {
  const double r = 0.5 * kM4.wheel_diameter;
  const auto wheels =
      robot::unicycleToWheels(kM4.ground.cruise_speed, 0.0, kM4.ground.track_width, r);
  const double hold = kM4.joint_servos * kM4.power_inputs.joint_hold_power_w;
  EXPECT_NEAR(drivePowerW(kM4, wheels, kM4.ground.cruise_speed, 0.0) + hold,
              robot::derivePowers(kM4).drive_power_w, 1e-9);
}

TEST(Battery, MeasuredEnergyPerModeInTheSimulation) {
  Simulation sim(flatWorld(), kM4, core::Pose3::fromXyzYaw(0, 0, 0, 0), SimParams{});
  auto& v = sim.vehicle();
  ASSERT_TRUE(test_util::morphToAir(sim));
  // The morph: 8 servos x 8 W x 3 s, booked to transition.
  EXPECT_NEAR(v.battery().energyJ(EnergyBucket::kTransition), 8 * 8.0 * 3.0, 1e-6);
  ASSERT_TRUE(v.arm());
  ASSERT_TRUE(v.takeoff(1.5));
  sim.runFor(15.0);
  const double before = v.battery().energyJ(EnergyBucket::kAir);
  sim.runFor(10.0);  // steady hover
  const double hover_j = v.battery().energyJ(EnergyBucket::kAir) - before;
  const double predicted = 10.0 * (robot::derivePowers(kM4).hover_power_w + 8 * 0.5);
  EXPECT_NEAR(hover_j, predicted, 0.01 * predicted);
  EXPECT_DOUBLE_EQ(v.battery().energyJ(EnergyBucket::kGround), 0.0);
  EXPECT_LT(v.battery().voltage(), v.battery().openCircuitVoltage());
}
