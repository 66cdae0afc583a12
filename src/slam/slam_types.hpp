#pragma once
// Inputs and outputs shared by the SLAM modules (front end, back end, datasets, evaluation).

#include <vector>

#include <opencv2/core.hpp>

#include "core/geometry.hpp"

namespace morphnav::slam {

/// One RGB-D frame: grey image (CV_8UC1) and registered depth (CV_32FC1, metres, 0 = invalid),
/// same size, as the camera's intrinsics say.
struct RgbdInput {
  double stamp_s = 0.0;
  cv::Mat gray;
  cv::Mat depth;
};

/// One IMU sample in the IMU frame (aligned with the body FLU frame): specific force, m/s^2
/// (+g on z at rest, level), and angular rate, rad/s.
struct ImuMeasurement {
  double stamp_s = 0.0;
  core::Vec3 accel = core::Vec3::Zero();
  core::Vec3 gyro = core::Vec3::Zero();
};

struct StampedPose {
  double stamp_s = 0.0;
  core::Pose3 pose;
};

using Trajectory = std::vector<StampedPose>;

}  // namespace morphnav::slam
