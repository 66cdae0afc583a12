#pragma once
// The executive's pose source: SLAM, wheel odometry fused with SLAM, or ground truth in tests.

#include <optional>

#include "core/geometry.hpp"

namespace morphnav::robot {

struct PoseEstimate {
  double stamp_s = 0.0;
  core::Pose3 pose;                          ///< base_link in `map` (ENU)
  core::Vec3 velocity = core::Vec3::Zero();  ///< in `map`
  double position_sigma = 0.0;               ///< 1-sigma position uncertainty, m
  unsigned reset_counter = 0;                ///< increments on every discontinuity
};

class Localization {
 public:
  virtual ~Localization() = default;
  virtual void update() = 0;
  /// The newest estimate, or nullopt while not (yet) localized.
  virtual std::optional<PoseEstimate> latest() const = 0;
};

}  // namespace morphnav::robot
