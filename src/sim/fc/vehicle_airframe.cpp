#include "sim/fc/vehicle_airframe.hpp"

#include <algorithm>
#include <cmath>

namespace morphnav::sim::fc {

AirframeState VehicleAirframe::state() const {
  const AirState air = vehicle_.airState();
  AirframeState s;
  s.position = vehicle_.pose().position;
  s.velocity = vehicle_.velocity();
  s.orientation = vehicle_.pose().orientation;
  s.body_rates = core::Vec3(0.0, 0.0, air.yaw_rate);  // the air model tracks yaw rate only
  s.landed = air.landed;
  s.armed = air.armed;
  return s;
}

bool VehicleAirframe::uasConfiguration() const {
  const MorphState m = vehicle_.morphState();
  return !m.morphing && m.configuration == robot::LocomotionMode::kAir;
}

AirframeBattery VehicleAirframe::battery() const {
  const BatterySim& b = vehicle_.battery();
  AirframeBattery out;
  out.voltage_v = b.voltage();
  out.current_a = b.current();
  out.consumed_mah = b.chargeDrawnAh() * 1000.0;
  out.remaining_pct = static_cast<int>(std::lround(std::clamp(b.stateOfCharge(), 0.0, 1.0) * 100));
  return out;
}

}  // namespace morphnav::sim::fc
