#pragma once
// SlamSystem's back end: the keyframe pose graph (Ceres), the bag-of-words place database and
// loop closure. Private to the SLAM (included by slam_system.cpp and slam_backend.cpp only).

#include <cmath>
#include <optional>
#include <vector>

#include "slam/bow_database.hpp"
#include "slam/bow_vocabulary.hpp"
#include "slam/pose_graph.hpp"
#include "slam/slam_system.hpp"

namespace morphnav::slam {

/// Angle (rad) of the rotation `q`, in [0, pi].
inline double rotationAngle(const core::Quat& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

struct LoopClosure {
  core::Pose3 correction;       ///< corrected newest keyframe pose * old pose^-1
  std::vector<int> neighbours;  ///< keyframes around the loop, for the tracker's local map
};

struct SlamSystem::Backend {
  explicit Backend(const SlamParams& params) : params(params) {}

  /// Keyframes that look like `f` (best first); empty until the vocabulary exists.
  std::vector<std::size_t> placeCandidates(const FrameFeatures& f) const;
  /// A loop measurement `r` of keyframe `kf` against old keyframe `c` holds only if `kf` also
  /// matches a neighbour of `c` (c +/- 1, as old) at the same pose within loop_confirm_m /
  /// loop_confirm_rad: a single match can alias on repetitive texture.
  bool confirmedByNeighbour(const SlamSystem& s, const Keyframe& kf, std::size_t c,
                            const RefineResult& r) const;
  /// Adds keyframe `k` (already in s.keyframes_) to the graph and the database, looks for a
  /// loop; on a verified loop optimises the graph, writes the corrected poses back.
  std::optional<LoopClosure> addKeyframe(SlamSystem& s, std::size_t k,
                                         const std::vector<int>& votes, const Matrix6d& covariance);

  SlamParams params;
  PoseGraph graph;
  std::optional<BowVocabulary> vocabulary;
  BowDatabase database;
  std::vector<BowVector> bows;      ///< per keyframe, once the vocabulary exists
  std::vector<int> entry_keyframe;  ///< database entry -> keyframe index
};

}  // namespace morphnav::slam
