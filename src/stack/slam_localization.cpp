#include "stack/slam_localization.hpp"

#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace morphnav::stack {

SlamLocalization::SlamLocalization(sim::Simulation& sim, const slam::CameraModel& camera,
                                   slam::SlamParams params)
    : sim_(sim), slam_(camera, params, sim.groundTruthPose()) {}

void SlamLocalization::update() {
  for (const auto& s : sim_.takeImuSamples())
    slam_.addImu({1e-9 * static_cast<double>(s.stamp_ns), s.accel, s.gyro});
  auto frame = sim_.takeFrame();
  if (!frame) return;
  const auto& k = frame->intrinsics;
  slam::RgbdInput in;
  in.stamp_s = 1e-9 * static_cast<double>(frame->stamp_ns);
  const cv::Mat rgb(k.height, k.width, CV_8UC3, frame->rgb.data());
  cv::cvtColor(rgb, in.gray, cv::COLOR_RGB2GRAY);
  in.depth = cv::Mat(k.height, k.width, CV_32FC1, frame->depth.data());
  const slam::FrameResult r = slam_.track(in);
  ms_total_ += r.frontend_ms + r.backend_ms;
  const core::Pose3 truth = sim_.groundTruthPose();
  appendTrace(r, truth);
  if (!r.tracked()) return;  // the estimate ages; the executive's failsafes see it
  robot::PoseEstimate e;
  e.stamp_s = r.stamp_s;
  e.pose = r.body_pose;
  if (latest_ && r.stamp_s > latest_->stamp_s) {
    // Velocity from successive poses, lightly smoothed (SLAM poses carry mm-level noise).
    const core::Vec3 v =
        (e.pose.position - latest_->pose.position) / (r.stamp_s - latest_->stamp_s);
    e.velocity = 0.5 * (v + latest_->velocity);
  }
  e.position_sigma = std::sqrt(std::max(0.0, r.covariance.topLeftCorner<3, 3>().trace()));
  if (r.status == slam::TrackingStatus::kRelocalized || r.loop_closed) ++resets_;
  e.reset_counter = resets_;
  latest_ = e;
  tracked_ = TrackedFrame{std::move(*frame), r.camera_pose};
  errors_.push_back((e.pose.position - truth.position).norm());
}

void SlamLocalization::appendTrace(const slam::FrameResult& r, const core::Pose3& truth) {
  char row[320];
  const core::Vec3& p = r.body_pose.position;
  const core::Vec3& q = truth.position;
  const bool ok = r.tracked();
  std::snprintf(
      row, sizeof row, "%.3f,%s,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
      r.stamp_s, slam::toString(r.status), r.features, r.inliers, r.keyframe_added ? 1 : 0,
      r.loop_closed ? 1 : 0, ok ? p.x() : NAN, ok ? p.y() : NAN, ok ? p.z() : NAN,
      ok ? r.body_pose.yaw() : NAN, q.x(), q.y(), q.z(), truth.yaw(), ok ? (p - q).norm() : NAN);
  trace_ += row;
}

SlamAccuracy SlamLocalization::accuracy() const {
  SlamAccuracy a;
  a.frames = static_cast<int>(errors_.size());
  double sq = 0.0;
  for (double e : errors_) {
    sq += e * e;
    a.max_m = std::max(a.max_m, e);
  }
  if (a.frames > 0) a.rmse_m = std::sqrt(sq / a.frames);
  const int n = slam_.stats().frames;
  if (n > 0) a.mean_ms = ms_total_ / n;
  return a;
}

}  // namespace morphnav::stack
