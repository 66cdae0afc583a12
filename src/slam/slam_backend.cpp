#include "slam/slam_backend.hpp"

#include <algorithm>
#include <cmath>

#include "core/logging.hpp"

namespace morphnav::slam {
namespace {

// Edge information from a pose covariance: the diagonal only (the off-diagonal terms of a
// Gauss-Newton covariance are optimistic), with floors so that no edge is infinitely stiff.
Matrix6d informationFrom(const Matrix6d& cov) {
  Matrix6d info = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const double floor = i < 3 ? 1e-6 : 2.5e-7;  // (1 mm)^2, (0.5 mrad)^2
    info(i, i) = 1.0 / std::max(cov(i, i), floor);
  }
  return info;
}

constexpr int kCovisibleVotes = 30;  ///< shared landmarks for a covisibility edge

}  // namespace

bool SlamSystem::Backend::confirmedByNeighbour(const SlamSystem& s, const Keyframe& kf,
                                               std::size_t c, const RefineResult& r) const {
  if (params.loop_confirm_m <= 0.0) return true;
  const auto& kfs = s.keyframes_;
  for (const std::size_t n : {c + 1, c - 1}) {
    if (n >= kfs.size() || kfs[n].stamp_s > kf.stamp_s - params.loop_min_age_s) continue;
    const auto rn = s.poseFromKeyframe(kf.features, n, params.loop_min_inliers);
    if (!rn) continue;
    const core::Pose3 diff = r.camera_pose.inverse() * rn->camera_pose;
    if (diff.position.norm() <= params.loop_confirm_m &&
        rotationAngle(diff.orientation) <= params.loop_confirm_rad)
      return true;
  }
  return false;
}

std::vector<std::size_t> SlamSystem::Backend::placeCandidates(const FrameFeatures& f) const {
  std::vector<std::size_t> out;
  if (!vocabulary || database.size() == 0 || f.descriptors.empty()) return out;
  const BowVector v = vocabulary->transform(f.descriptors);
  for (const auto& m : database.query(v, params.loop_candidates + 2))
    out.push_back(static_cast<std::size_t>(entry_keyframe[static_cast<std::size_t>(m.entry)]));
  return out;
}

std::optional<LoopClosure> SlamSystem::Backend::addKeyframe(SlamSystem& s, std::size_t k,
                                                            const std::vector<int>& votes,
                                                            const Matrix6d& covariance) {
  auto& kfs = s.keyframes_;
  Keyframe& kf = kfs[k];
  const int node = graph.addNode(kf.pose);
  if (node == 0) graph.setFixed(0);
  const Matrix6d info = informationFrom(covariance);
  if (k > 0) {
    graph.addEdge(node - 1, node, kfs[k - 1].pose.inverse() * kf.pose, info, false);
    for (std::size_t j = 0; j + 1 < k && j < votes.size(); ++j) {
      if (votes[j] < kCovisibleVotes) continue;
      graph.addEdge(static_cast<int>(j), node, kfs[j].pose.inverse() * kf.pose, info, false);
    }
  }
  if (params.gravity_prior && kf.up_in_camera) {
    graph.addGravityPrior(node, *kf.up_in_camera, params.gravity_sigma_rad);
  }
  if (!params.loop_closure) return std::nullopt;

  // Place database: the vocabulary is trained once from the first keyframes' descriptors.
  if (!vocabulary) {
    if (static_cast<int>(kfs.size()) < params.vocabulary_keyframes) return std::nullopt;
    std::vector<cv::Mat> all;
    for (const auto& f : kfs)
      if (!f.features.descriptors.empty()) all.push_back(f.features.descriptors);
    cv::Mat stacked;
    cv::vconcat(all, stacked);
    vocabulary = BowVocabulary::train(stacked);
    database = BowDatabase(vocabulary->numWords());
    for (std::size_t i = 0; i < k; ++i) {
      bows.push_back(vocabulary->transform(kfs[i].features.descriptors));
      kfs[i].bow_entry = database.add(bows.back());
      entry_keyframe.push_back(static_cast<int>(i));
    }
  }
  const BowVector bow = vocabulary->transform(kf.features.descriptors);

  // Candidates: keyframes at least loop_min_age_s older, not already in the local map.
  int max_entry = 0;
  while (
      max_entry < database.size() &&
      kfs[static_cast<std::size_t>(entry_keyframe[static_cast<std::size_t>(max_entry)])].stamp_s <=
          kf.stamp_s - params.loop_min_age_s) {
    ++max_entry;
  }
  std::optional<LoopClosure> closure;
  if (max_entry > 0) {
    std::vector<std::size_t> candidates;
    for (const auto& m : database.query(bow, params.loop_candidates, max_entry))
      candidates.push_back(
          static_cast<std::size_t>(entry_keyframe[static_cast<std::size_t>(m.entry)]));
    // Proximity candidates (as RTAB-Map's proximity detection): old keyframes whose estimated
    // pose is near this one's, nearest first. Drift is centimetres, and on a repetitive floor the
    // bag of words alone may not rank the revisited place first.
    std::vector<std::pair<double, std::size_t>> near;
    for (int e = 0; e < max_entry; ++e) {
      const auto c = static_cast<std::size_t>(entry_keyframe[static_cast<std::size_t>(e)]);
      const core::Pose3 rel = kfs[c].pose.inverse() * kf.pose;
      const double angle = rotationAngle(rel.orientation);
      const double d = rel.position.norm();
      if (d < params.loop_proximity_m && angle < params.loop_proximity_rad) near.emplace_back(d, c);
    }
    std::sort(near.begin(), near.end());
    for (std::size_t i = 0; i < near.size() && i < 3; ++i)
      if (std::find(candidates.begin(), candidates.end(), near[i].second) == candidates.end())
        candidates.push_back(near[i].second);
    for (const std::size_t c : candidates) {
      const bool in_local_map = (c < votes.size() && votes[c] > 0) ||
                                std::find(s.loop_neighbours_.begin(), s.loop_neighbours_.end(),
                                          static_cast<int>(c)) != s.loop_neighbours_.end();
      if (in_local_map) break;  // the tracker already uses that place: nothing to close
      const auto r = s.poseFromKeyframe(kf.features, c, params.loop_min_inliers);
      if (!r) continue;
      const double offset = (kf.pose.position - r->camera_pose.position).norm();
      if (offset > params.loop_confirm_above_m && !confirmedByNeighbour(s, kf, c, *r)) {
        core::logger()->debug(
            "slam: loop candidate keyframe {} to {} (offset {:.3f} m) not confirmed by a neighbour",
            k, c, offset);
        continue;
      }
      // r->camera_pose is where the old keyframe says the new one is.
      const core::Pose3 relative = kfs[c].pose.inverse() * r->camera_pose;
      graph.addEdge(static_cast<int>(c), node, relative, informationFrom(r->covariance), true);
      const core::Pose3 before = kf.pose;
      graph.optimize();
      for (std::size_t i = 0; i < kfs.size(); ++i)
        kfs[i].pose = graph.pose(static_cast<int>(i));
      closure = LoopClosure{};
      closure->correction = kf.pose * before.inverse();
      core::logger()->debug(
          "slam: loop closure keyframe {} (t {:.2f}) to {} (t {:.2f}), {} inliers, measured "
          "offset {:.3f} m, correction {:.3f} m",
          k, kf.stamp_s, c, kfs[c].stamp_s, r->inliers, offset,
          closure->correction.position.norm());
      for (int d = -2; d <= 2; ++d) {
        const int n = static_cast<int>(c) + d;
        if (n >= 0 && n < static_cast<int>(k)) closure->neighbours.push_back(n);
      }
      break;
    }
  }
  bows.push_back(bow);
  kf.bow_entry = database.add(bow);
  entry_keyframe.push_back(static_cast<int>(k));
  return closure;
}

}  // namespace morphnav::slam
