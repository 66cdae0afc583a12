#pragma once
// A keyframe: a tracked frame kept for the map. Its landmarks are its own corners with depth,
// stored in its optical frame, so that correcting the keyframe's pose (pose graph after a
// loop closure) moves its landmarks and its point cloud with it: the map re-anchors itself.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/geometry.hpp"
#include "slam/feature_extractor.hpp"

namespace morphnav::slam {

struct Keyframe {
  int id = 0;
  double stamp_s = 0.0;
  core::Pose3 pose;  ///< optical frame in map (corrected by the pose graph)
  FrameFeatures features;
  std::vector<Eigen::Vector3f> cloud;      ///< sub-sampled depth image, optical frame
  std::optional<core::Vec3> up_in_camera;  ///< measured "up" (gravity reaction), optical frame
  int bow_entry = -1;                      ///< entry in the place-recognition database

  /// Landmark i in the map frame (valid where features.depth[i] > 0).
  core::Vec3 pointInMap(std::size_t i) const { return pose.transform(features.points[i]); }
  std::size_t memoryBytes() const {
    return features.keypoints.capacity() * sizeof(cv::KeyPoint) +
           features.descriptors.total() * features.descriptors.elemSize() +
           features.depth.capacity() * sizeof(float) +
           features.points.capacity() * sizeof(core::Vec3) +
           cloud.capacity() * sizeof(Eigen::Vector3f) + sizeof(Keyframe);
  }
};

}  // namespace morphnav::slam
