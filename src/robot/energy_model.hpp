#pragma once
// Energy model of the paper (Sihite et al., Sec. III-B) with the refinements of DESIGN.md.
//
//   ground edge   C_g = P_m d / v_g + max(0, m g dz) / eta_drive      (d = 3D length, slope term)
//   flying edge   C_f = max(0, P_f d / v_f + m g dz)                  (clamped: no negative edge)
//   transition    C_t = per direction (UGV->UAS, UAS->UGV), from the profile
//   path          g   = sum C_g + sum C_f + sum C_t
//
// Heuristic. The paper's h (drive the horizontal line + fly the vertical) is not admissible in
// general: a steep air segment of horizontal length a and rise b costs P_f sqrt(a^2+b^2)/v_f,
// which can be less than c_g a + (P_f/v_f) b. heuristic() uses the tight form that follows from
// Cauchy-Schwarz, f sqrt(a^2+b^2) >= c a + sqrt(f^2 - c^2) |b| for c <= f:
//   h = max(0, c_h |dxy| + phi(dz)),  c_h = min(c_g, f),  f = P_f / v_f, c_g = P_m / v_g,
//   phi(dz) = r_up dz (dz > 0),  r_down |dz| (dz < 0),
//   r_up   = sqrt(f^2 - c_h^2) + m g          (cheapest climb: flying; with slopes also m g / eta),
//   r_down = sqrt(f^2 - c_h^2) - m g          (with slopes: min(that, 0), driving down is free).
// Every edge costs at least h of its own displacement, and h is sublinear (a norm plus a convex
// positively homogeneous term, r_up + r_down >= 0), so h is admissible and consistent.

#include <algorithm>
#include <utility>

#include "core/geometry.hpp"
#include "robot/locomotion_mode.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::robot {

class EnergyModel {
 public:
  explicit EnergyModel(const RobotProfile& profile);

  const RobotProfile& profile() const { return profile_; }
  double drivePowerW() const { return profile_.power.drive_power_w; }
  double hoverPowerW() const { return profile_.power.hover_power_w; }

  /// c_g = P_m / v_g: J per metre of level driving.
  double groundCostPerMetre() const { return ground_per_m_; }
  /// f = P_f / v_f: J per metre of level flight.
  double airCostPerMetre() const { return air_per_m_; }

  /// C_g between two points on a drivable surface (slope term when z differs).
  double groundEdgeCost(const core::Vec3& a, const core::Vec3& b) const;
  /// C_f between two points in the air, clamped at >= 0.
  double flyingEdgeCost(const core::Vec3& a, const core::Vec3& b) const;
  /// C_f before clamping (may be negative on steep descents with weak profiles).
  double flyingEdgeCostUnclamped(const core::Vec3& a, const core::Vec3& b) const;
  /// {C_f(a, b), C_f(b, a)} with one square root (the roadmap builder's inner loop); equal to
  /// two flyingEdgeCost() calls bit for bit.
  std::pair<double, double> flyingEdgeCostsBothWays(const core::Vec3& a,
                                                    const core::Vec3& b) const {
    return flyingEdgeCostsBothWays(a, b, (b - a).norm());
  }
  /// The same with the caller's `distance` == (b - a).norm().
  std::pair<double, double> flyingEdgeCostsBothWays(const core::Vec3& a, const core::Vec3& b,
                                                    double distance) const {
    const double level = air_per_m_ * distance;
    const double climb = profile_.weightN() * (b.z() - a.z());
    return {std::max(0.0, level + climb), std::max(0.0, level + (-climb))};
  }
  /// C_t for a morph from `from` to `to`; 0 when from == to. Throws for MIP (reserved).
  double transitionCost(LocomotionMode from, LocomotionMode to) const;
  /// Time of a morph, s.
  double transitionTime(LocomotionMode from, LocomotionMode to) const;

  /// Admissible, consistent lower bound on the cost from `from` to `to` (see header comment).
  /// `surfaces_may_slope`: true when drivable surfaces can change altitude (ramps).
  double heuristic(const core::Vec3& from, const core::Vec3& to,
                   bool surfaces_may_slope = false) const;
  /// The paper's heuristic as written: c_g |dxy| + max(0, f |dz| + m g dz). Not admissible in
  /// general; kept for comparison and tests.
  double paperHeuristic(const core::Vec3& from, const core::Vec3& to) const;

 private:
  RobotProfile profile_;
  double ground_per_m_;
  double air_per_m_;
};

}  // namespace morphnav::robot
