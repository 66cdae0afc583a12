#pragma once
// Localization for simulated missions. SLAM is not part of the mission loop yet, so the pose
// comes from the simulator's ground truth, optionally with Gaussian noise; the name says so.
// FaultyLocalization wraps any Localization to drop or jump the estimate (failsafe tests).

#include <cstdint>
#include <optional>

#include "robot/localization.hpp"
#include "sim/simulation.hpp"

namespace morphnav::stack {

class SimPoseLocalization final : public robot::Localization {
 public:
  /// `sigma_m`: per-axis position noise (0: exact ground truth); `rate_hz`: estimate rate.
  SimPoseLocalization(const sim::Simulation& sim, double sigma_m = 0.0, std::uint64_t seed = 1,
                      double rate_hz = 30.0);
  void update() override;
  std::optional<robot::PoseEstimate> latest() const override { return latest_; }

 private:
  const sim::Simulation& sim_;
  double sigma_;
  std::uint64_t seed_;
  double period_;
  double next_s_ = 0.0;
  std::uint64_t count_ = 0;
  std::optional<robot::PoseEstimate> latest_;
};

struct LocalizationFaults {
  std::optional<double> drop_after_s;  ///< from this time on, no new estimates (lost)
  std::optional<double> jump_at_s;     ///< at this time, the estimate jumps by jump_m (x)
  double jump_m = 1.0;
  /// At this time the estimate is corrected by reset_m (x) with its reset counter incremented,
  /// as a SLAM loop closure does.
  std::optional<double> reset_at_s;
  double reset_m = 0.05;
};

class FaultyLocalization final : public robot::Localization {
 public:
  FaultyLocalization(robot::Localization& inner, const core::Clock& clock, LocalizationFaults f)
      : inner_(inner), clock_(clock), faults_(f) {}
  void update() override;
  std::optional<robot::PoseEstimate> latest() const override { return latest_; }
  LocalizationFaults& faults() { return faults_; }

 private:
  robot::Localization& inner_;
  const core::Clock& clock_;
  LocalizationFaults faults_;
  std::optional<robot::PoseEstimate> latest_;
};

}  // namespace morphnav::stack
