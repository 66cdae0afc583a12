#include "robot/energy_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace morphnav::robot {

EnergyModel::EnergyModel(const RobotProfile& profile)
    : profile_(profile),
      ground_per_m_(profile.power.drive_power_w / profile.ground.cruise_speed),
      air_per_m_(profile.power.hover_power_w / profile.air.cruise_speed) {}

double EnergyModel::groundEdgeCost(const core::Vec3& a, const core::Vec3& b) const {
  const double d = (b - a).norm();
  const double climb = std::max(0.0, b.z() - a.z());
  return ground_per_m_ * d +
         profile_.weightN() * climb / profile_.power_inputs.drivetrain_efficiency;
}

double EnergyModel::flyingEdgeCostUnclamped(const core::Vec3& a, const core::Vec3& b) const {
  return air_per_m_ * (b - a).norm() + profile_.weightN() * (b.z() - a.z());
}

double EnergyModel::flyingEdgeCost(const core::Vec3& a, const core::Vec3& b) const {
  return std::max(0.0, flyingEdgeCostUnclamped(a, b));
}

double EnergyModel::transitionCost(LocomotionMode from, LocomotionMode to) const {
  if (from == to) return 0.0;
  if (from == LocomotionMode::kGround && to == LocomotionMode::kAir) {
    return profile_.power.morph_to_uas_j;
  }
  if (from == LocomotionMode::kAir && to == LocomotionMode::kGround) {
    return profile_.power.morph_to_ugv_j;
  }
  throw std::invalid_argument("transitions involving the MIP configuration are not modelled");
}

double EnergyModel::transitionTime(LocomotionMode from, LocomotionMode to) const {
  if (from == to) return 0.0;
  if (from == LocomotionMode::kGround && to == LocomotionMode::kAir) {
    return profile_.power_inputs.morph_time_to_uas_s;
  }
  if (from == LocomotionMode::kAir && to == LocomotionMode::kGround) {
    return profile_.power_inputs.morph_time_to_ugv_s;
  }
  throw std::invalid_argument("transitions involving the MIP configuration are not modelled");
}

double EnergyModel::heuristic(const core::Vec3& from, const core::Vec3& to,
                              bool surfaces_may_slope) const {
  const double dxy = std::hypot(to.x() - from.x(), to.y() - from.y());
  const double dz = to.z() - from.z();
  const double f = air_per_m_;
  const double c_h = std::min(ground_per_m_, f);
  const double r_air = std::sqrt(std::max(0.0, f * f - c_h * c_h));
  const double mg = profile_.weightN();
  double r_up = r_air + mg;
  double r_down = r_air - mg;
  if (surfaces_may_slope) {
    r_up = std::min(r_up, mg / profile_.power_inputs.drivetrain_efficiency);
    r_down = std::min(r_down, 0.0);
  }
  const double vertical = dz >= 0.0 ? r_up * dz : r_down * -dz;
  return std::max(0.0, c_h * dxy + vertical);
}

double EnergyModel::paperHeuristic(const core::Vec3& from, const core::Vec3& to) const {
  const double dxy = std::hypot(to.x() - from.x(), to.y() - from.y());
  const double dz = to.z() - from.z();
  return ground_per_m_ * dxy + std::max(0.0, air_per_m_ * std::abs(dz) + profile_.weightN() * dz);
}

}  // namespace morphnav::robot
