#pragma once
// SimBaseHardware on the simulator's vehicle (sim::Vehicle's "MCU face"): the simulated MCU
// then drives the simulated robot's wheels and joints. The caller steps the vehicle.

#include "sim/mcu/sim_base_hardware.hpp"
#include "sim/vehicle.hpp"

namespace morphnav::sim::mcu {

class VehicleBaseHardware final : public SimBaseHardware {
 public:
  explicit VehicleBaseHardware(Vehicle& vehicle) : vehicle_(vehicle) {}

  /// The vehicle ignores wheel commands outside the UGV configuration (as the real drive
  /// train cannot drive with the legs abducted); the MCU keeps them at 0 while morphing anyway.
  void setWheelSpeeds(const robot::WheelSpeeds& rad_per_s) override {
    vehicle_.setWheelSpeeds(rad_per_s);
  }
  EncoderCounts encoderCounts() const override { return vehicle_.encoderCounts(); }
  /// Refused by the vehicle while airborne or during its own timed morph.
  void setJointTarget(int joint, double rad) override { vehicle_.setJointTarget(joint, rad); }
  robot::JointAngles jointAngles() const override { return vehicle_.jointAngles(); }
  double batteryVoltage() const override { return vehicle_.battery().voltage(); }
  double batteryCurrent() const override { return vehicle_.battery().current(); }

 private:
  Vehicle& vehicle_;
};

}  // namespace morphnav::sim::mcu
