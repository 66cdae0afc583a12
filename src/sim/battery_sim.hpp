#pragma once
// LiPo pack: integrates the power the simulated actuators draw (not the planner's estimate),
// with an open-circuit-voltage curve over state of charge and an internal resistance, so the
// terminal voltage sags under load and as the pack empties. Energy is accounted per mode.

#include <array>

#include "robot/base_controller.hpp"
#include "robot/robot_profile.hpp"
#include "sim/sim_params.hpp"

namespace morphnav::sim {

enum class EnergyBucket { kGround = 0, kAir = 1, kTransition = 2 };
inline constexpr int kEnergyBuckets = 3;
const char* energyBucketName(EnergyBucket bucket);  ///< "ground", "air", "transition"

/// Open-circuit voltage of one LiPo cell at state of charge `soc` in [0, 1] (typical curve).
double lipoCellOcv(double soc);

class BatterySim {
 public:
  BatterySim(const robot::Battery& battery, const BatterySimParams& params);

  /// Draws `power_w` (load side) for `dt` seconds, booked to `bucket`.
  void draw(double power_w, double dt, EnergyBucket bucket);

  double stateOfCharge() const;
  double openCircuitVoltage() const;
  /// Terminal voltage under the last load.
  double voltage() const { return voltage_; }
  double current() const { return current_; }
  double packResistance() const { return resistance_; }
  /// Energy delivered to the loads, J (= integral of the actuator power).
  double energyDrawnJ() const { return energy_total_; }
  double energyJ(EnergyBucket bucket) const { return energy_[static_cast<int>(bucket)]; }
  /// Chemical energy taken from the pack incl. internal (I^2 R) losses, J.
  double energyFromCellsJ() const { return energy_cells_; }
  double chargeDrawnAh() const { return charge_c_ / 3600.0; }
  bool depleted() const { return stateOfCharge() <= 0.0; }
  /// True when a load asked for more than the pack can deliver (V_oc^2 / 4R).
  bool browningOut() const { return brownout_; }

 private:
  const robot::Battery spec_;
  const double capacity_c_;
  const double resistance_;
  const double initial_soc_;
  double charge_c_ = 0.0;
  double voltage_;
  double current_ = 0.0;
  double energy_total_ = 0.0;
  double energy_cells_ = 0.0;
  std::array<double, kEnergyBuckets> energy_{};
  bool brownout_ = false;
};

/// Electrical power of the rotors producing `thrust_n` while climbing at `climb_rate` (m/s):
/// momentum theory, P = [T v_h / FM + T (v_c/2 + sqrt(v_c^2/4 + v_h^2) - v_h)] / eta,
/// v_h = sqrt(T / (2 rho A)). At v_c = 0 this is the profile's T^1.5/sqrt(2 rho A)/(FM eta).
double rotorPowerW(const robot::RobotProfile& profile, double thrust_n, double climb_rate);

/// Electrical power of the wheel motors: rolling resistance of each wheel at its ground speed
/// through the drivetrain efficiency, kinetic power while accelerating, and the no-load loss
/// scaled by wheel speed (the profile's per-motor loss is given at cruise speed).
double drivePowerW(const robot::RobotProfile& profile, const robot::WheelSpeeds& wheel_speeds,
                   double linear_speed, double linear_accel);

}  // namespace morphnav::sim
