// The front end of SlamSystem: prediction, guided tracking against the local map,
// relocalization, keyframe decisions. The back end is in slam_backend.cpp.

#include "slam/slam_system.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

#include <opencv2/calib3d.hpp>
#include <opencv2/video/tracking.hpp>

#include "slam/slam_backend.hpp"

namespace morphnav::slam {
namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* toString(TrackingStatus s) {
  switch (s) {
    case TrackingStatus::kTracking:
      return "tracking";
    case TrackingStatus::kLost:
      return "lost";
    case TrackingStatus::kRelocalized:
      return "relocalized";
    case TrackingStatus::kBridged:
      return "bridged";
  }
  return "?";
}

SlamSystem::SlamSystem(CameraModel camera, SlamParams params, core::Pose3 initial_body_pose)
    : camera_(camera),
      params_(params),
      initial_body_pose_(initial_body_pose),
      extractor_(params.features),
      backend_(std::make_unique<Backend>(params)) {}

SlamSystem::~SlamSystem() = default;
SlamSystem::SlamSystem(SlamSystem&&) noexcept = default;
SlamSystem& SlamSystem::operator=(SlamSystem&&) noexcept = default;

void SlamSystem::addImu(const ImuMeasurement& m) {
  imu_.add(m);
}

std::optional<core::Pose3> SlamSystem::predictPose(double stamp_s) const {
  const double dt = stamp_s - last_stamp_;
  core::Pose3 pred = last_pose_;
  pred.position += velocity_ * dt;
  if (params_.use_gyro) {
    if (auto rb = imu_.rotationBetween(last_stamp_, stamp_s)) {
      const core::Quat& q_bc = camera_.body_to_camera.orientation;
      pred.orientation = (last_pose_.orientation * (q_bc.conjugate() * *rb * q_bc)).normalized();
    }
  }
  return pred;
}

std::optional<core::Pose3> SlamSystem::predictFromAnchor(double stamp_s) const {
  if (!params_.use_gyro) return std::nullopt;
  const auto rb = imu_.rotationBetween(anchor_.stamp_s, stamp_s);
  if (!rb) return std::nullopt;
  const core::Pose3 cam_in_body = camera_.body_to_camera;
  core::Pose3 body = anchor_.camera_pose * cam_in_body.inverse();
  body.position += anchor_.body_velocity * (stamp_s - anchor_.stamp_s);
  body.orientation = (body.orientation * *rb).normalized();
  return body * cam_in_body;
}

bool SlamSystem::gyroAgrees(const RefineResult& r, double stamp_s) const {
  if (!params_.use_gyro || params_.weak_max_gyro_disagreement_rad <= 0.0 || !ever_tracked_ ||
      r.inliers >= params_.bridge_anchor_min_inliers ||
      stamp_s - anchor_.stamp_s > params_.bridge_max_s)
    return true;
  const auto rb = imu_.rotationBetween(anchor_.stamp_s, stamp_s);
  if (!rb) return true;
  const core::Pose3 cam_in_body = camera_.body_to_camera;
  const core::Quat predicted = (anchor_.camera_pose * cam_in_body.inverse()).orientation * *rb;
  const core::Quat tracked = (r.camera_pose * cam_in_body.inverse()).orientation;
  // Heading only: roll and pitch are held by the back end's gravity prior, and near the ground
  // (a touchdown 0.7 m from a wall) weak poses scatter by 15 mrad in pitch while their heading
  // is right; a heading error is what nothing else corrects.
  const Eigen::AngleAxisd diff(predicted.inverse() * tracked);
  const core::Vec3 in_map = predicted * (diff.axis() * diff.angle());
  return std::abs(in_map.z()) <= params_.weak_max_gyro_disagreement_rad;
}

std::vector<MapPointView> SlamSystem::localMap() const {
  std::set<int> kfs(loop_neighbours_.begin(), loop_neighbours_.end());
  const int n = static_cast<int>(keyframes_.size());
  for (int i = std::max(0, n - params_.local_keyframes); i < n; ++i)
    kfs.insert(i);
  std::vector<MapPointView> pts;
  for (int k : kfs) {
    const Keyframe& kf = keyframes_[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < kf.features.size(); ++i) {
      if (!(kf.features.depth[i] > 0.0f)) continue;
      pts.push_back({kf.pointInMap(i), kf.features.descriptor(i), k, static_cast<int>(i)});
    }
  }
  return pts;
}

std::optional<RefineResult> SlamSystem::trackGuided(const FrameFeatures& f, const cv::Mat& gray,
                                                    const cv::Mat& depth,
                                                    const core::Pose3& predicted,
                                                    std::vector<int>* votes, double radius_px) {
  const auto pts = localMap();
  struct Source {
    int keyframe, feature;
    cv::Point2f pixel;
  };
  std::vector<Correspondence> corr;
  std::vector<Source> src;
  std::set<std::pair<int, int>> used;  // landmarks already observed in this frame

  // 1. Landmarks of the previous frame, followed by optical flow from their predicted pixels.
  std::vector<cv::Mat> pyramid;
  const cv::Size win(params_.flow_window_px, params_.flow_window_px);
  if (params_.optical_flow) cv::buildOpticalFlowPyramid(gray, pyramid, win, params_.flow_levels);
  if (params_.optical_flow && !flow_tracks_.empty() && !prev_pyramid_.empty()) {
    std::set<int> local;
    for (const auto& p : pts)
      local.insert(p.keyframe);
    std::vector<cv::Point2f> prev, next;
    std::vector<const FlowTrack*> tracks;
    for (const auto& t : flow_tracks_) {
      if (!local.count(t.keyframe)) continue;
      const Keyframe& kf = keyframes_[static_cast<std::size_t>(t.keyframe)];
      const core::Vec3 pw = kf.pointInMap(static_cast<std::size_t>(t.feature));
      const auto px = camera_.intrinsics.project(predicted.inverse().transform(pw));
      if (!px || !camera_.intrinsics.inImage(*px, 2.0)) continue;
      prev.push_back(t.pixel);
      next.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
      tracks.push_back(&t);
    }
    if (!prev.empty()) {
      std::vector<unsigned char> status;
      std::vector<float> err;
      cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid, prev, next, status, err, win,
                               params_.flow_levels,
                               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                                params_.flow_iterations, 0.03),
                               cv::OPTFLOW_USE_INITIAL_FLOW);
      for (std::size_t i = 0; i < prev.size(); ++i) {
        if (!status[i] || !camera_.intrinsics.inImage({next[i].x, next[i].y}, 2.0)) continue;
        const FlowTrack& t = *tracks[i];
        const Keyframe& kf = keyframes_[static_cast<std::size_t>(t.keyframe)];
        corr.push_back({kf.pointInMap(static_cast<std::size_t>(t.feature)),
                        {next[i].x, next[i].y},
                        depthAtCorner(depth, next[i].x, next[i].y, camera_.depth,
                                      params_.features.depth_edge_fraction)});
        src.push_back({t.keyframe, t.feature, next[i]});
        used.insert({t.keyframe, t.feature});
      }
    }
  }

  // 2. The rest of the local map, matched by descriptor near where it projects.
  std::vector<MapPointView> rest;
  rest.reserve(pts.size());
  for (const auto& p : pts)
    if (!used.count({p.keyframe, p.feature})) rest.push_back(p);
  const FeatureGrid grid(f, camera_.intrinsics.width, camera_.intrinsics.height);
  MatchParams mp = params_.match;
  mp.radius_px = radius_px;
  auto matches = matchByProjection(rest, f, grid, predicted, camera_, mp);
  if (static_cast<int>(matches.size() + corr.size()) < 2 * params_.min_inliers &&
      params_.wide_radius_px > radius_px) {
    MatchParams wide = params_.match;
    wide.radius_px = params_.wide_radius_px;
    matches = matchByProjection(rest, f, grid, predicted, camera_, wide);
  }
  for (const auto& m : matches) {
    const auto fi = static_cast<std::size_t>(m.feature);
    const auto& p = rest[static_cast<std::size_t>(m.point)];
    corr.push_back({p.point_map, {f.keypoints[fi].pt.x, f.keypoints[fi].pt.y}, f.depth[fi]});
    src.push_back({p.keyframe, p.feature, f.keypoints[fi].pt});
  }
  if (static_cast<int>(corr.size()) < params_.min_inliers) return std::nullopt;
  auto r = refinePose(corr, camera_.intrinsics, camera_.depth, predicted, params_.refine);
  if (!r.ok || r.inliers < params_.min_inliers) return std::nullopt;
  prev_pyramid_ = std::move(pyramid);
  votes->assign(keyframes_.size(), 0);
  flow_tracks_.clear();
  // One flow track per 4x4-pixel cell: keyframes share landmarks, and following the same
  // corner twice costs flow time without adding information.
  const int cw = camera_.intrinsics.width / 4 + 1;
  std::vector<char> taken(static_cast<std::size_t>(cw * (camera_.intrinsics.height / 4 + 1)), 0);
  for (std::size_t i = 0; i < corr.size(); ++i) {
    if (!r.inlier[i]) continue;
    ++(*votes)[static_cast<std::size_t>(src[i].keyframe)];
    const auto cell = static_cast<std::size_t>(static_cast<int>(src[i].pixel.y / 4) * cw +
                                               static_cast<int>(src[i].pixel.x / 4));
    if (cell >= taken.size() || taken[cell]) continue;
    taken[cell] = 1;
    flow_tracks_.push_back({src[i].keyframe, src[i].feature, src[i].pixel});
  }
  return r;
}

std::optional<RefineResult> SlamSystem::poseFromKeyframe(const FrameFeatures& f, std::size_t k,
                                                         int min_inliers) const {
  const Keyframe& kf = keyframes_[k];
  MatchParams mp = params_.match;
  mp.ratio = 0.8;
  const auto matches = matchExhaustive(f, kf.features, mp, true);
  if (static_cast<int>(matches.size()) < min_inliers) return std::nullopt;
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (const auto& m : matches) {
    const auto& p = kf.features.points[static_cast<std::size_t>(m.point)];
    obj.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                     static_cast<float>(p.z()));
    img.push_back(f.keypoints[static_cast<std::size_t>(m.feature)].pt);
  }
  const auto& ki = camera_.intrinsics;
  const cv::Matx33d kmat(ki.fx, 0, ki.cx, 0, ki.fy, ki.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inl;
  if (!cv::solvePnPRansac(obj, img, kmat, cv::noArray(), rvec, tvec, false, params_.pnp_iterations,
                          static_cast<float>(params_.pnp_reprojection_px), 0.99, inl,
                          cv::SOLVEPNP_AP3P) ||
      static_cast<int>(inl.size()) < min_inliers) {
    return std::nullopt;
  }
  cv::Mat rmat;
  cv::Rodrigues(rvec, rmat);
  Eigen::Matrix3d r_c_kf;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r_c_kf(i, j) = rmat.at<double>(i, j);
  const core::Vec3 t_c_kf(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  const core::Pose3 c_in_kf = core::Pose3{t_c_kf, core::Quat(r_c_kf)}.inverse();
  const core::Pose3 guess = kf.pose * c_in_kf;
  std::vector<Correspondence> corr;
  for (const auto& m : matches) {
    const auto fi = static_cast<std::size_t>(m.feature);
    corr.push_back({kf.pointInMap(static_cast<std::size_t>(m.point)),
                    {f.keypoints[fi].pt.x, f.keypoints[fi].pt.y},
                    f.depth[fi]});
  }
  auto r = refinePose(corr, ki, camera_.depth, guess, params_.refine);
  if (!r.ok || r.inliers < min_inliers) return std::nullopt;
  return r;
}

std::optional<RefineResult> SlamSystem::relocalize(const FrameFeatures& f) {
  std::vector<std::size_t> candidates = backend_->placeCandidates(f);
  // The newest keyframes too: most losses are brief, and the robot has not moved far.
  for (std::size_t i = keyframes_.size(); i > 0 && i + 3 > keyframes_.size(); --i)
    if (std::find(candidates.begin(), candidates.end(), i - 1) == candidates.end())
      candidates.push_back(i - 1);
  std::optional<RefineResult> best;
  for (std::size_t k : candidates) {
    auto r = poseFromKeyframe(f, k, params_.relocalization_min_inliers);
    if (r && (!best || r->inliers > best->inliers)) best = std::move(r);
  }
  return best;
}

bool SlamSystem::needKeyframe(const core::Pose3& pose, int inliers) const {
  const Keyframe& last = keyframes_.back();
  const core::Pose3 rel = last.pose.inverse() * pose;
  return rel.position.norm() > params_.keyframe_translation_m ||
         rotationAngle(rel.orientation) > params_.keyframe_rotation_rad ||
         inliers < params_.keyframe_inlier_fraction * keyframe_inliers_;
}

FrameResult SlamSystem::lostFrame(FrameResult& out, std::chrono::steady_clock::time_point t0) {
  flow_tracks_.clear();
  prev_pyramid_.clear();
  if (!lost_) ++stats_.tracking_losses;
  lost_ = true;  // velocity_ is kept: the relocalization prior extrapolates the last motion
  out.status = TrackingStatus::kLost;
  out.frontend_ms = msSince(t0);
  stats_.frontend_ms_total += out.frontend_ms;
  return out;
}

FrameResult SlamSystem::track(const RgbdInput& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  FrameResult out;
  out.stamp_s = frame.stamp_s;
  ++stats_.frames;
  FrameFeatures f = extractor_.extract(frame, camera_);
  out.features = static_cast<int>(f.size());
  // Tracking needs texture; depth only where a frame founds landmarks (the first keyframe,
  // later keyframes): a view of far walls beyond the depth range still tracks by reprojection.
  const bool textured = out.features >= params_.min_features;
  const bool has_depth = static_cast<int>(f.withDepth()) >= params_.min_depth_features;

  std::optional<RefineResult> r;
  std::vector<int> votes;
  bool relocalized = false;
  if (textured) {
    if (keyframes_.empty()) {
      if (!has_depth) return lostFrame(out, t0);
      RefineResult init;
      init.ok = true;
      init.camera_pose = initial_body_pose_ * camera_.body_to_camera;
      init.inliers = static_cast<int>(f.withDepth());
      init.covariance = Matrix6d::Identity() * 1e-8;
      r = init;
    } else if (!lost_) {
      r = trackGuided(f, frame.gray, frame.depth, *predictPose(frame.stamp_s), &votes,
                      params_.match.radius_px);
      if (!r) {
        flow_tracks_.clear();  // they and the stored pyramid belong to an older frame now
        prev_pyramid_.clear();
        r = relocalize(f);
      }
    } else {
      // Shortly after a loss the robot is still near its last pose: the gyro's rotation and a
      // wide guided search find it (the exhaustive match struggles on repetitive texture).
      if (ever_tracked_ && frame.stamp_s - last_stamp_ < params_.relocalization_prior_s) {
        r = trackGuided(f, frame.gray, frame.depth, *predictPose(frame.stamp_s), &votes,
                        params_.relocalization_radius_px);
        if (r && r->inliers < params_.relocalization_min_inliers) r.reset();
      }
      if (!r) r = relocalize(f);
      relocalized = r.has_value();
    }
  }
  if (r && !keyframes_.empty() && !gyroAgrees(*r, frame.stamp_s)) {
    r.reset();
    relocalized = false;
    ++stats_.gyro_rejections;
  }
  bool bridged = false;
  std::optional<core::Pose3> bridge_pose;
  if (!r && ever_tracked_ && params_.bridge_max_s > 0.0) {
    const double since_anchor = frame.stamp_s - anchor_.stamp_s;
    const double speed = anchor_.body_velocity.norm();
    const bool turning_in_place = params_.turn_bridge_max_s > 0.0 &&
                                  speed <= params_.turn_bridge_max_speed_mps &&
                                  since_anchor <= params_.turn_bridge_max_s;
    const bool short_still = since_anchor <= params_.bridge_max_s &&
                             speed <= params_.bridge_max_speed_mps && textured && has_depth;
    if (short_still || turning_in_place) bridge_pose = predictFromAnchor(frame.stamp_s);
  }
  if (bridge_pose) {
    RefineResult b;
    b.ok = true;
    b.camera_pose = *bridge_pose;
    b.inliers = has_depth ? static_cast<int>(f.withDepth()) : 0;
    b.covariance = Matrix6d::Identity() * (params_.bridge_sigma_m * params_.bridge_sigma_m);
    r = b;
    bridged = true;
    relocalized = false;
    ++stats_.bridges;
  }
  if (!r) return lostFrame(out, t0);
  if (relocalized) ++stats_.relocalizations;
  out.status = bridged       ? TrackingStatus::kBridged
               : relocalized ? TrackingStatus::kRelocalized
                             : TrackingStatus::kTracking;
  const double dt = frame.stamp_s - last_stamp_;
  if (!lost_ && ever_tracked_ && dt > 1e-6) {
    velocity_ = (r->camera_pose.position - last_pose_.position) / dt;
  } else {
    velocity_.setZero();
    body_history_.clear();
  }
  {
    const core::Vec3 body = (r->camera_pose * camera_.body_to_camera.inverse()).position;
    body_history_.emplace_back(frame.stamp_s, body);
    while (body_history_.size() > 2 && body_history_[1].first <= frame.stamp_s - 0.5)
      body_history_.pop_front();
    const auto& [t_old, p_old] = body_history_.front();
    body_velocity_ = frame.stamp_s - t_old > 1e-6
                         ? core::Vec3((body - p_old) / (frame.stamp_s - t_old))
                         : core::Vec3::Zero();
  }
  if (r->inliers >= params_.bridge_anchor_min_inliers && !bridged)
    anchor_ = {frame.stamp_s, r->camera_pose, body_velocity_};
  lost_ = false;
  ever_tracked_ = true;
  last_stamp_ = frame.stamp_s;
  last_pose_ = r->camera_pose;
  out.inliers = r->inliers;
  out.covariance = r->covariance;
  out.frontend_ms = msSince(t0);

  // Reference keyframe: the one the pose shares most landmarks with (the newest otherwise).
  int ref = keyframes_.empty() ? -1 : static_cast<int>(keyframes_.size()) - 1;
  if (!votes.empty()) {
    ref = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    // Loop neighbours that no longer see the view leave the local map.
    std::erase_if(loop_neighbours_, [&](int k) { return votes[static_cast<std::size_t>(k)] == 0; });
  }
  if (has_depth &&
      (keyframes_.empty() || needKeyframe(r->camera_pose, r->inliers) || relocalized || bridged)) {
    const auto tb = std::chrono::steady_clock::now();
    addKeyframe(std::move(f), frame, *r, votes, out);
    ref = static_cast<int>(keyframes_.size()) - 1;
    out.backend_ms = msSince(tb);
  }
  stats_.frontend_ms_total += out.frontend_ms;
  stats_.backend_ms_total += out.backend_ms;
  ++stats_.tracked_frames;
  out.camera_pose = last_pose_;  // a loop closure may have corrected it
  out.body_pose = last_pose_ * camera_.body_to_camera.inverse();
  const Keyframe& rk = keyframes_[static_cast<std::size_t>(ref)];
  frames_.push_back({frame.stamp_s, ref, rk.pose.inverse() * last_pose_, out.camera_pose});
  return out;
}

void SlamSystem::addKeyframe(FrameFeatures f, const RgbdInput& frame, const RefineResult& r,
                             const std::vector<int>& votes, FrameResult& out) {
  Keyframe kf;
  kf.id = static_cast<int>(keyframes_.size());
  kf.stamp_s = frame.stamp_s;
  kf.pose = r.camera_pose;
  kf.features = std::move(f);
  const int stride = std::max(1, params_.cloud_stride_px);
  for (int v = stride / 2; v < frame.depth.rows; v += stride) {
    const float* row = frame.depth.ptr<float>(v);
    for (int u = stride / 2; u < frame.depth.cols; u += stride) {
      if (!camera_.depth.valid(row[u])) continue;
      kf.cloud.push_back(camera_.intrinsics.backProject(u, v, row[u]).cast<float>());
    }
  }
  if (auto up = imu_.upDirection(frame.stamp_s, 0.1, params_.gravity_mps2)) {
    kf.up_in_camera = camera_.body_to_camera.orientation.conjugate() * *up;
  }
  keyframes_.push_back(std::move(kf));
  keyframe_inliers_ = r.inliers;
  stats_.keyframes = static_cast<int>(keyframes_.size());
  out.keyframe_added = true;

  const auto closure = backend_->addKeyframe(*this, keyframes_.size() - 1, votes, r.covariance);
  if (!closure) return;
  // The pose graph moved the keyframes: carry the tracker along with the newest one.
  const Keyframe& newest = keyframes_.back();
  last_pose_ = newest.pose;
  velocity_ = closure->correction.orientation * velocity_;
  body_velocity_ = closure->correction.orientation * body_velocity_;
  body_history_.clear();
  anchor_ = {};  // its pose is in the map before the correction
  loop_neighbours_ = closure->neighbours;
  ++stats_.loop_closures;
  out.loop_closed = true;
  if (on_loop_closure_) on_loop_closure_(keyframePoses());
}

std::vector<StampedPose> SlamSystem::keyframePoses() const {
  std::vector<StampedPose> out;
  out.reserve(keyframes_.size());
  for (const auto& k : keyframes_)
    out.push_back({k.stamp_s, k.pose});
  return out;
}

std::vector<Eigen::Vector3f> SlamSystem::keyframeCloudInMap(std::size_t i) const {
  const Keyframe& kf = keyframes_.at(i);
  const Eigen::Matrix3f r = kf.pose.orientation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f t = kf.pose.position.cast<float>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(kf.cloud.size());
  for (const auto& p : kf.cloud)
    out.push_back(r * p + t);
  return out;
}

Trajectory SlamSystem::trajectory() const {
  Trajectory out;
  out.reserve(frames_.size());
  for (const auto& f : frames_)
    out.push_back({f.stamp_s, keyframes_[static_cast<std::size_t>(f.keyframe)].pose * f.relative});
  return out;
}

Trajectory SlamSystem::onlineTrajectory() const {
  Trajectory out;
  out.reserve(frames_.size());
  for (const auto& f : frames_)
    out.push_back({f.stamp_s, f.online});
  return out;
}

}  // namespace morphnav::slam
