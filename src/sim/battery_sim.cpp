#include "sim/battery_sim.hpp"

#include <algorithm>
#include <cmath>

namespace morphnav::sim {

const char* energyBucketName(EnergyBucket bucket) {
  switch (bucket) {
    case EnergyBucket::kGround:
      return "ground";
    case EnergyBucket::kAir:
      return "air";
    case EnergyBucket::kTransition:
      return "transition";
  }
  return "?";
}

double lipoCellOcv(double soc) {
  // Resting voltage of a LiPo cell at 0, 5, 10, 20, ..., 100 % charge (common discharge data).
  static constexpr std::array<double, 12> kSoc = {0.0, 0.05, 0.1, 0.2, 0.3, 0.4,
                                                  0.5, 0.6,  0.7, 0.8, 0.9, 1.0};
  static constexpr std::array<double, 12> kVolt = {3.27, 3.61, 3.69, 3.73, 3.77, 3.79,
                                                   3.82, 3.87, 3.92, 3.98, 4.06, 4.20};
  soc = std::clamp(soc, 0.0, 1.0);
  std::size_t i = 1;
  while (i + 1 < kSoc.size() && soc > kSoc[i])
    ++i;
  const double t = (soc - kSoc[i - 1]) / (kSoc[i] - kSoc[i - 1]);
  return kVolt[i - 1] + t * (kVolt[i] - kVolt[i - 1]);
}

BatterySim::BatterySim(const robot::Battery& battery, const BatterySimParams& params)
    : spec_(battery),
      capacity_c_(battery.capacity_mah * 3.6),
      resistance_(battery.cells * params.internal_resistance_per_cell_ohm),
      initial_soc_(std::clamp(params.initial_soc, 0.0, 1.0)),
      voltage_(battery.cells * lipoCellOcv(initial_soc_)) {}

double BatterySim::stateOfCharge() const {
  return std::max(0.0, initial_soc_ - charge_c_ / capacity_c_);
}

double BatterySim::openCircuitVoltage() const {
  return spec_.cells * lipoCellOcv(stateOfCharge());
}

void BatterySim::draw(double power_w, double dt, EnergyBucket bucket) {
  power_w = std::max(0.0, power_w);
  const double ocv = openCircuitVoltage();
  // P = (V_oc - I R) I  ->  the smaller root; beyond V_oc^2/4R the pack cannot deliver.
  const double disc = ocv * ocv - 4.0 * resistance_ * power_w;
  brownout_ = disc < 0.0;
  current_ = resistance_ > 0.0 ? (ocv - std::sqrt(std::max(0.0, disc))) / (2.0 * resistance_)
                               : power_w / ocv;
  voltage_ = ocv - current_ * resistance_;
  charge_c_ += current_ * dt;
  energy_total_ += power_w * dt;
  energy_cells_ += ocv * current_ * dt;
  energy_[static_cast<int>(bucket)] += power_w * dt;
}

double rotorPowerW(const robot::RobotProfile& profile, double thrust_n, double climb_rate) {
  if (!(thrust_n > 0.0)) return 0.0;
  const auto& in = profile.power_inputs;
  const double v_h = std::sqrt(thrust_n / (2.0 * in.air_density * profile.rotorDiskArea()));
  const double v_c = std::max(0.0, climb_rate);  // descent: hover-like (no windmill credit)
  const double climb_extra = 0.5 * v_c + std::sqrt(0.25 * v_c * v_c + v_h * v_h) - v_h;
  return thrust_n * (v_h / in.figure_of_merit + climb_extra) / in.electrical_efficiency;
}

double drivePowerW(const robot::RobotProfile& profile, const robot::WheelSpeeds& wheel_speeds,
                   double linear_speed, double linear_accel) {
  const auto& in = profile.power_inputs;
  const double r = 0.5 * profile.wheel_diameter;
  const double cruise_w = profile.ground.cruise_speed / r;
  const double wheel_load = profile.weightN() / robot::kWheelCount;
  double p = 0.0;
  for (double w : wheel_speeds) {
    p += in.rolling_resistance * wheel_load * std::abs(w) * r / in.drivetrain_efficiency;
    p += in.wheel_motor_loss_w * std::abs(w) / cruise_w * profile.wheel_motors / robot::kWheelCount;
  }
  p += std::max(0.0, profile.mass * linear_speed * linear_accel) / in.drivetrain_efficiency;
  return p;
}

}  // namespace morphnav::sim
