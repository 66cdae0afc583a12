#pragma once
// RGB-D + IMU visual SLAM.
//
// Front end (every frame): FAST/ORB corners with depth; the pose predicted from the gyro's
// rotation and a constant velocity; the local map (the landmarks of the newest keyframes and of
// keyframes joined to them by loop closures) projected with that prediction and matched near
// where it lands; robust Gauss-Newton on the reprojection and depth errors; a keyframe when the
// view has moved on. Without a usable prediction (after a loss, or too few guided matches):
// exhaustive matching against keyframes and PnP RANSAC (OpenCV), then the same refinement.
//
// Back end (every keyframe): a bag-of-words database over the keyframes' descriptors (TF-IDF,
// vocabulary trained once from the first keyframes); candidates older than `loop.min_age_s` are
// verified by PnP RANSAC; a verified loop adds a robust edge to the keyframe pose graph, which
// Ceres optimises with the IMU's gravity as roll/pitch priors; the corrected keyframe poses move
// their landmarks and clouds, and the tracker continues from the corrected pose.
//
// Single-threaded and deterministic: the same frames give the same poses.

#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "slam/camera_model.hpp"
#include "slam/feature_extractor.hpp"
#include "slam/feature_matcher.hpp"
#include "slam/imu_buffer.hpp"
#include "slam/keyframe.hpp"
#include "slam/pose_refiner.hpp"
#include "slam/slam_types.hpp"

namespace morphnav::slam {

struct SlamParams {
  FeatureParams features;
  RefineParams refine;
  MatchParams match;
  double wide_radius_px = 40.0;  ///< guided search radius when the first pass finds too little
  /// Landmarks matched in the previous frame are followed into this one by pyramidal
  /// Lucas-Kanade flow from their predicted pixels (sub-pixel, and robust to the perspective
  /// change that alters descriptors of the floor seen at a grazing angle).
  bool optical_flow = true;
  /// Window and pyramid levels above the image (the prediction leaves a few pixels of flow).
  /// The flow dominated the front end: 21 px / 3 levels / 20 iterations, every inlier
  /// followed gave 19 ms per 640x480 frame on cast_arena; 15 px / 1 / 10 gave 11-12 ms, and one
  /// track per 4x4 px cell 6.7-6.9 ms (ATE 9.8, 11.3, 8.0 mm).
  int flow_window_px = 15;
  int flow_levels = 1;
  int flow_iterations = 10;
  int min_features = 20;        ///< fewer corners: the view has no texture -> lost
  int min_depth_features = 25;  ///< fewer corners with depth: the frame makes no keyframe
  int min_inliers = 15;         ///< fewer pose inliers -> lost

  // Keyframes
  double keyframe_translation_m = 0.25;
  double keyframe_rotation_rad = 0.20;
  double keyframe_inlier_fraction = 0.5;  ///< of the newest keyframe's inlier count
  int local_keyframes = 6;                ///< newest keyframes in the local map
  int cloud_stride_px = 8;                ///< keyframe cloud: every n-th pixel in u and v

  // Loop closure and relocalization
  bool loop_closure = true;
  int vocabulary_keyframes = 8;  ///< the vocabulary is trained once this many keyframes exist
  double loop_min_age_s = 20.0;  ///< a loop candidate is at least this much older
  int loop_candidates = 3;       ///< best database matches verified per keyframe
  /// Also verified: the (up to 3) nearest old keyframes within this distance and view angle
  /// of the new keyframe's estimated pose.
  double loop_proximity_m = 1.0;
  double loop_proximity_rad = 0.5;
  int loop_min_inliers = 40;
  /// A loop that would move the pose more than loop_confirm_above_m is closed only when a
  /// neighbour of the old keyframe measures the same pose within loop_confirm_m /
  /// loop_confirm_rad (a second witness). Found on cast_arena: a 98-inlier match put the robot
  /// 12.9 cm from where it was (its error was 2.5 cm) and the closure made it 13 cm. Small
  /// corrections need no witness: requiring one for all cut gap_detour's closures from 37 to 3
  /// (222 false lethal cells from the drift, and the run failed stuck). 0 m: off.
  double loop_confirm_m = 0.03;
  double loop_confirm_rad = 0.02;
  double loop_confirm_above_m = 0.05;
  int relocalization_min_inliers = 30;
  /// Dead-reckoning bridge: a frame that neither tracks nor relocalizes, within bridge_max_s of
  /// the last tracked frame, while the camera moved slower than bridge_max_speed_mps, gets the
  /// predicted pose and founds a keyframe (it needs depth): a robot turning in place towards
  /// a close, plain wall — or into a view never mapped, which no relocalization can find —
  /// keeps a pose. The gyro makes the rotation good; the translation error is at most
  /// speed x time (0.1 m at the defaults). 0 s: off.
  double bridge_max_s = 1.0;
  double bridge_max_speed_mps = 0.1;
  double bridge_sigma_m = 0.05;  ///< position sigma given to a bridged pose
  /// Turn in place: while the camera was nearly still (anchor speed at most
  /// turn_bridge_max_speed_mps), the bridge lasts turn_bridge_max_s, and frames without depth
  /// or texture get the predicted pose too (they found no keyframe). Found in warehouse's
  /// 1.2 m aisles: turning round, the shelf face stays closer than the D455's 0.4 m minimum range
  /// for 1.5-2 s, every frame has no depth, and the robot stopped lost, facing it. Translation
  /// error at most 0.03 m/s x 2.5 s; heading from the gyro. 0 s: off, the default: at 2.5 s,
  /// energy-optimal on cast_arena (the demo) aborted localization_lost at t = 51 s.
  double turn_bridge_max_s = 0.0;
  double turn_bridge_max_speed_mps = 0.03;
  /// The bridge starts from the newest frame with at least this many inliers (the last frames
  /// before a loss have few and can be off by degrees, which then turns the whole new map).
  int bridge_anchor_min_inliers = 60;
  /// A weak pose (fewer inliers than an anchor needs) whose heading (rotation about the map's
  /// z) differs from the anchor's turned by the gyro by more than this is not trusted: it is
  /// bridged if the bridge applies, else the frame is lost. Found on the online-map mission: frames
  /// of a plain wall with 19-34 inliers were 0.03 rad off in yaw, one founded a keyframe, and the
  /// whole later map and drive inherited the turn (13 cm after 4 m). The gyro's error over the 1 s
  /// window is a few mrad (bias 2 mrad/s, 1 sigma). 0: off.
  double weak_max_gyro_disagreement_rad = 0.01;
  /// Within this long after the last tracked frame, relocalization first searches around the
  /// last pose rotated by the gyro, within this radius.
  double relocalization_prior_s = 5.0;
  double relocalization_radius_px = 80.0;
  double pnp_reprojection_px = 3.0;
  int pnp_iterations = 200;

  // IMU
  bool use_gyro = true;
  bool gravity_prior = true;
  double gravity_sigma_rad = 0.01;
  double gravity_mps2 = 9.80665;
};

/// kBridged: tracking failed but the loss is short and the robot was nearly still (turning in
/// place, hovering), so the pose is the prediction (last pose, gyro rotation, last velocity)
/// and the frame founds a keyframe there (SlamParams::bridge_*).
enum class TrackingStatus { kTracking, kLost, kRelocalized, kBridged };
const char* toString(TrackingStatus s);

struct FrameResult {
  double stamp_s = 0.0;
  TrackingStatus status = TrackingStatus::kLost;
  /// The pose (valid unless status is kLost): optical frame and body frame in map.
  core::Pose3 camera_pose;
  core::Pose3 body_pose;
  /// Covariance of [translation; rotation] of the camera pose, camera frame (right perturbation).
  Matrix6d covariance = Matrix6d::Identity();
  int features = 0;
  int inliers = 0;
  bool keyframe_added = false;
  bool loop_closed = false;
  double frontend_ms = 0.0;  ///< features, matching, pose (the frame-rate part)
  double backend_ms = 0.0;   ///< keyframe insertion, place recognition, pose graph
  bool tracked() const { return status != TrackingStatus::kLost; }
};

struct SlamStats {
  int frames = 0;
  int tracked_frames = 0;
  int tracking_losses = 0;  ///< transitions from tracked to lost
  int relocalizations = 0;
  int bridges = 0;          ///< frames given the predicted pose (kBridged)
  int gyro_rejections = 0;  ///< weak poses the gyro disagreed with (weak_max_gyro_disagreement_rad)
  int loop_closures = 0;
  int keyframes = 0;
  double frontend_ms_total = 0.0;
  double backend_ms_total = 0.0;
};

class SlamSystem {
 public:
  /// The map frame is where `initial_body_pose` says the body is at the first frame.
  SlamSystem(CameraModel camera, SlamParams params = {}, core::Pose3 initial_body_pose = {});
  ~SlamSystem();
  SlamSystem(SlamSystem&&) noexcept;
  SlamSystem& operator=(SlamSystem&&) noexcept;

  /// IMU samples in time order, before the frames they precede.
  void addImu(const ImuMeasurement& m);
  /// One frame. Throws std::invalid_argument for an image of the wrong size or type; a frame
  /// without usable texture or depth is reported lost, never given a pose.
  FrameResult track(const RgbdInput& frame);

  // --- outputs ---
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  /// Keyframe `i`'s cloud in the map frame, with its current (corrected) pose.
  std::vector<Eigen::Vector3f> keyframeCloudInMap(std::size_t i) const;
  /// Every tracked frame's camera pose, re-expressed through its reference keyframe's corrected
  /// pose (the best trajectory after loop closures).
  Trajectory trajectory() const;
  /// Every tracked frame's camera pose as it was reported at frame time.
  Trajectory onlineTrajectory() const;
  const SlamStats& stats() const { return stats_; }
  /// Called after every loop closure with the corrected keyframe poses (optical frames in map).
  void setLoopClosureCallback(std::function<void(const std::vector<StampedPose>&)> cb) {
    on_loop_closure_ = std::move(cb);
  }
  const CameraModel& camera() const { return camera_; }
  const SlamParams& params() const { return params_; }

 private:
  struct Backend;  // place recognition + pose graph (slam_backend.cpp)
  struct TrackedFrame {
    double stamp_s;
    int keyframe;          ///< reference keyframe
    core::Pose3 relative;  ///< camera pose in the reference keyframe's frame
    core::Pose3 online;    ///< camera pose in map as reported
  };

  std::optional<core::Pose3> predictPose(double stamp_s) const;
  std::vector<MapPointView> localMap() const;
  std::optional<RefineResult> trackGuided(const FrameFeatures& f, const cv::Mat& gray,
                                          const cv::Mat& depth, const core::Pose3& predicted,
                                          std::vector<int>* keyframe_votes, double radius_px);
  std::optional<RefineResult> relocalize(const FrameFeatures& f);
  /// PnP RANSAC of `f` against keyframe `kf` + refinement against its landmarks.
  std::optional<RefineResult> poseFromKeyframe(const FrameFeatures& f, std::size_t kf,
                                               int min_inliers) const;
  bool needKeyframe(const core::Pose3& pose, int inliers) const;
  FrameResult lostFrame(FrameResult& out, std::chrono::steady_clock::time_point t0);
  /// Camera pose at stamp_s from the anchor's body: its position + its body velocity x time, its
  /// orientation rotated by the gyro since.
  /// nullopt without gyro samples over the interval.
  std::optional<core::Pose3> predictFromAnchor(double stamp_s) const;
  /// False when a weak pose (SlamParams::weak_max_gyro_disagreement_rad) contradicts the gyro.
  bool gyroAgrees(const RefineResult& r, double stamp_s) const;
  void addKeyframe(FrameFeatures f, const RgbdInput& frame, const RefineResult& r,
                   const std::vector<int>& votes, FrameResult& out);
  std::vector<StampedPose> keyframePoses() const;

  CameraModel camera_;
  SlamParams params_;
  core::Pose3 initial_body_pose_;
  FeatureExtractor extractor_;
  ImuBuffer imu_;
  std::vector<Keyframe> keyframes_;
  std::vector<int> loop_neighbours_;  ///< keyframes joined to the newest ones by loops
  std::unique_ptr<Backend> backend_;
  std::vector<TrackedFrame> frames_;
  SlamStats stats_;
  std::function<void(const std::vector<StampedPose>&)> on_loop_closure_;

  // Tracking state
  struct FlowTrack {
    int keyframe, feature;  ///< the landmark
    cv::Point2f pixel;      ///< where it was seen in the previous frame
  };
  std::vector<FlowTrack> flow_tracks_;  ///< the previous frame's inlier landmarks
  std::vector<cv::Mat> prev_pyramid_;   ///< the previous frame's image pyramid (flow)
  bool lost_ = true;
  bool ever_tracked_ = false;
  double last_stamp_ = 0.0;
  core::Pose3 last_pose_;
  core::Vec3 velocity_ = core::Vec3::Zero();  ///< camera, map frame, m/s
  /// Body origin, map frame, m/s: turning in place moves the camera (mounted off the body
  /// origin) but not the body, which is what the dead-reckoning bridge extrapolates.
  /// Averaged over the last ~0.5 s of tracked frames: the last pair alone is noisy exactly when
  /// tracking degrades before a loss.
  core::Vec3 body_velocity_ = core::Vec3::Zero();
  std::deque<std::pair<double, core::Vec3>> body_history_;  ///< (stamp, body position)
  struct Anchor {
    double stamp_s = -1e18;
    core::Pose3 camera_pose;
    core::Vec3 body_velocity = core::Vec3::Zero();
  } anchor_;                  ///< newest confident pose (bridge_anchor_min_inliers)
  int keyframe_inliers_ = 0;  ///< inliers when the newest keyframe was made
};

}  // namespace morphnav::slam
