#pragma once
// Front-end features: FAST corners spread over the image by a grid (so that one textured patch
// cannot take every feature and the pose stays well conditioned), ORB (rotated BRIEF, at angle 0)
// descriptors on them, and the depth of each corner back-projected to the optical frame.
//
// A single pyramid level: the tracker matches between nearby views and the loop closer between
// revisits of about the same viewpoint. (Per-stage costs were not measured separately; the
// whole front end's are in README.md.)

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "slam/camera_model.hpp"
#include "slam/slam_types.hpp"

namespace morphnav::slam {

struct FeatureParams {
  int fast_threshold = 5;  ///< grey levels; the sim's tile edges give 10-120, its noise +-2
  int cell_px = 32;        ///< grid cell edge
  int per_cell = 6;        ///< strongest corners kept per cell
  int max_features = 900;
  /// A corner whose inverse depth bends by more than this fraction across its 3x3 neighbourhood
  /// (beyond the depth noise) sits on a silhouette, where foreground and background mix: its
  /// depth is not used.
  double depth_edge_fraction = 0.03;
};

/// 256-bit ORB descriptor distance.
inline int hammingDistance(const std::uint8_t* a, const std::uint8_t* b) {
  const auto* x = reinterpret_cast<const std::uint64_t*>(a);
  const auto* y = reinterpret_cast<const std::uint64_t*>(b);
  return __builtin_popcountll(x[0] ^ y[0]) + __builtin_popcountll(x[1] ^ y[1]) +
         __builtin_popcountll(x[2] ^ y[2]) + __builtin_popcountll(x[3] ^ y[3]);
}

/// The features of one frame. Index i refers to the same feature in every vector.
struct FrameFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;             ///< N x 32, CV_8UC1 (rows are 8-byte aligned)
  std::vector<float> depth;        ///< metres, 0 when the depth is missing or unreliable
  std::vector<core::Vec3> points;  ///< optical frame; valid where depth > 0
  std::size_t size() const { return keypoints.size(); }
  std::size_t withDepth() const;
  const std::uint8_t* descriptor(std::size_t i) const {
    return descriptors.ptr<std::uint8_t>(static_cast<int>(i));
  }
};

/// Depth at pixel (u, v) (rounded), or 0 when missing, out of range or on a silhouette (see
/// FeatureParams::depth_edge_fraction). The 1-pixel border has no depth.
float depthAtCorner(const cv::Mat& depth, double u, double v, const DepthModel& model,
                    double edge_fraction);

class FeatureExtractor {
 public:
  explicit FeatureExtractor(FeatureParams params = {});
  /// Throws std::invalid_argument when the images are empty, of the wrong type or size.
  FrameFeatures extract(const RgbdInput& frame, const CameraModel& camera) const;
  const FeatureParams& params() const { return params_; }

 private:
  FeatureParams params_;
  cv::Ptr<cv::ORB> orb_;
};

}  // namespace morphnav::slam
