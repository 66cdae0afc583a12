#pragma once
// The robot's camera as SLAM sees it. slam must not depend on robot, so the conversion from
// the profile's `camera:` block lives in the composition layer.

#include "robot/robot_profile.hpp"
#include "slam/camera_model.hpp"
#include "slam/tum_dataset.hpp"

namespace morphnav::stack {

/// Intrinsics from the fields of view (OpenCV pixel-centre convention: cx = width/2 - 0.5,
/// where the simulator's pixel u spans [u, u+1) with cx = width/2: the same rays), depth range
/// and noise, and the optical frame in the body from the mount offset and pitch.
slam::CameraModel slamCameraModel(const robot::CameraProfile& camera);

/// camera.yaml of a sequence rendered with `camera` (TUM depth factor 5000).
slam::TumCameraInfo tumCameraInfo(const robot::CameraProfile& camera);

}  // namespace morphnav::stack
