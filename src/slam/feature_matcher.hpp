#pragma once
// Descriptor matching for the front end: guided by projection (map points projected with the
// predicted pose, compared only with the corners near where they land: the common case) and
// exhaustive with a ratio test (relocalization, loop
// verification, where there is no pose to guide it).

#include <cstdint>
#include <vector>

#include "core/geometry.hpp"
#include "slam/camera_model.hpp"
#include "slam/feature_extractor.hpp"

namespace morphnav::slam {

/// A landmark offered to the matcher: position in the map frame and its descriptor.
struct MapPointView {
  core::Vec3 point_map;
  const std::uint8_t* descriptor = nullptr;
  int keyframe = -1;  ///< owner (index into the keyframe list)
  int feature = -1;   ///< index in the owner's features
};

struct MatchParams {
  double radius_px = 12.0;
  int max_distance = 64;         ///< of 256 bits
  double ratio = 0.85;           ///< best / second best (different corners) must be below this
  double max_depth_diff = 0.15;  ///< m, plus 3 sigma of the depth noise; skipped without depth
};

struct PointMatch {
  int point = -1;    ///< index into the map points
  int feature = -1;  ///< index into the frame's features
  int distance = 0;
};

/// Buckets a frame's corners for radius queries.
class FeatureGrid {
 public:
  FeatureGrid(const FrameFeatures& f, int width, int height, int cell_px = 16);
  template <typename Fn>
  void forEachNear(double u, double v, double r, Fn&& fn) const {
    const int c0 = std::max(0, static_cast<int>((u - r) / cell_));
    const int c1 = std::min(cols_ - 1, static_cast<int>((u + r) / cell_));
    const int r0 = std::max(0, static_cast<int>((v - r) / cell_));
    const int r1 = std::min(rows_ - 1, static_cast<int>((v + r) / cell_));
    for (int row = r0; row <= r1; ++row)
      for (int col = c0; col <= c1; ++col)
        for (int i : cells_[static_cast<std::size_t>(row * cols_ + col)])
          fn(i);
  }

 private:
  int cell_, cols_, rows_;
  std::vector<std::vector<int>> cells_;
};

/// One match per frame corner (the closest descriptor wins a conflict).
std::vector<PointMatch> matchByProjection(const std::vector<MapPointView>& points,
                                          const FrameFeatures& frame, const FeatureGrid& grid,
                                          const core::Pose3& camera_pose, const CameraModel& camera,
                                          const MatchParams& params);

/// Exhaustive matching of `query` against `train` with the ratio test and mutual uniqueness;
/// PointMatch::point indexes `train`. With `train_needs_depth`, train corners without depth are
/// skipped (they cannot anchor a PnP).
std::vector<PointMatch> matchExhaustive(const FrameFeatures& query, const FrameFeatures& train,
                                        const MatchParams& params, bool train_needs_depth);

}  // namespace morphnav::slam
