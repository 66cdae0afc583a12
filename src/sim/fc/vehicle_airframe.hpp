#pragma once
// Adapter: the simulator's sim::Vehicle (multirotor dynamics, joints, battery) as the Airframe
// the simulated ArduCopter flies. Stepping the vehicle stays with sim::Simulation.

#include "sim/fc/airframe.hpp"
#include "sim/vehicle.hpp"

namespace morphnav::sim::fc {

class VehicleAirframe final : public Airframe {
 public:
  explicit VehicleAirframe(Vehicle& vehicle) : vehicle_(vehicle) {}

  AirframeState state() const override;
  bool uasConfiguration() const override;
  bool armMotors() override { return vehicle_.arm(); }
  bool disarmMotors() override { return vehicle_.disarm(); }
  bool takeoff(double altitude_m) override { return vehicle_.takeoff(altitude_m); }
  bool land() override { return vehicle_.land(); }
  void setPositionTarget(const core::Vec3& position, std::optional<double> yaw) override {
    vehicle_.setPositionTarget(position, yaw);
  }
  void setTrajectoryTarget(const core::Vec3& position, const core::Vec3& velocity,
                           const core::Vec3& acceleration, std::optional<double> yaw) override {
    vehicle_.setTrajectoryTarget(position, velocity, acceleration, yaw);
  }
  AirframeBattery battery() const override;

 private:
  Vehicle& vehicle_;
};

}  // namespace morphnav::sim::fc
