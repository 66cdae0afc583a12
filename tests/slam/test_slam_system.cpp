// The SLAM on sequences rendered by the simulator's camera: accuracy against the renderer's
// ground truth, losses on blank views and relocalization, loop closure on a revisit.

#include <algorithm>

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "slam/slam_system.hpp"
#include "slam/trajectory_eval.hpp"
#include "slam_sequence.hpp"

namespace morphnav::slam {
namespace {

using testing::BodyPath;

const world::World& castArena() {
  static const world::World w = world::loadBuiltinScenario("cast_arena").world;
  return w;
}

Trajectory truthOf(const std::vector<testing::SequenceFrame>& seq) {
  Trajectory t;
  for (const auto& f : seq)
    t.push_back({f.input.stamp_s, f.camera_truth});
  return t;
}

// Maximum position error without any alignment: the SLAM starts at the true pose, so its map
// frame is the world's.
double maxError(const Trajectory& est, const Trajectory& truth) {
  double worst = 0.0;
  std::size_t j = 0;
  for (const auto& e : est) {
    while (j < truth.size() && truth[j].stamp_s < e.stamp_s - 1e-9)
      ++j;
    if (j == truth.size()) break;
    worst = std::max(worst, (e.pose.position - truth[j].pose.position).norm());
  }
  return worst;
}

// Every frame through a fresh SLAM (the IMU fed up to each frame): the results and the stats.
std::pair<std::vector<FrameResult>, SlamStats> trackAll(
    const sim::CameraParams& camera, const SlamParams& params, const BodyPath& path,
    const std::vector<testing::SequenceFrame>& seq, const std::vector<ImuMeasurement>& imu) {
  SlamSystem slam(testing::cameraModelFor(camera), params, path(0.0));
  std::vector<FrameResult> out;
  std::size_t k = 0;
  for (const auto& f : seq) {
    while (k < imu.size() && imu[k].stamp_s <= f.input.stamp_s)
      slam.addImu(imu[k++]);
    out.push_back(slam.track(f.input));
  }
  return {std::move(out), slam.stats()};
}

// Straight drive then a turn on the spot, from the scenario's start.
core::Pose3 driveAndTurn(double t) {
  const double v = 0.3, t_drive = 6.0, w = 0.4;  // stops 1 m short of the crate
  const double yaw0 = 0.785;
  const double d = v * std::min(t, t_drive);
  const double yaw = yaw0 + (t > t_drive ? w * (t - t_drive) : 0.0);
  return core::Pose3::fromXyzYaw(-3.5 + d * std::cos(yaw0), -3.5 + d * std::sin(yaw0), 0.0, yaw);
}

TEST(SlamSystem, TracksADriveWithCentimetreAccuracy) {
  const auto params = testing::testCameraParams(320, 240);
  const BodyPath path = driveAndTurn;
  const auto seq = testing::renderSequence(castArena(), params, path, 12.0, 15.0);
  const auto imu = testing::imuFor(path, 12.0, 200.0);
  SlamSystem slam(testing::cameraModelFor(params), {}, path(0.0));
  std::size_t k = 0;
  for (const auto& f : seq) {
    while (k < imu.size() && imu[k].stamp_s <= f.input.stamp_s)
      slam.addImu(imu[k++]);
    const auto r = slam.track(f.input);
    ASSERT_TRUE(r.tracked()) << "lost at t = " << f.input.stamp_s << " features " << r.features;
    EXPECT_GT(r.inliers, 50);
  }
  EXPECT_EQ(slam.stats().tracking_losses, 0);
  EXPECT_GE(slam.stats().keyframes, 5);
  const auto truth = truthOf(seq);
  EXPECT_LT(maxError(slam.onlineTrajectory(), truth), 0.03);
  EXPECT_LT(computeAte(slam.trajectory(), truth).error_m.rmse, 0.015);
}

TEST(SlamSystem, BlankViewIsLostAtOnceAndRelocalizesAfterwards) {
  const auto params = testing::testCameraParams(320, 240);
  // Slow drive: during the blank stretch the robot moves 0.1 m.
  const BodyPath path = [](double t) {
    return core::Pose3::fromXyzYaw(-3.5 + 0.1 * t, -3.5 + 0.1 * t, 0.0, 0.785);
  };
  auto seq = testing::renderSequence(castArena(), params, path, 8.0, 15.0);
  const std::size_t blank0 = 45, blank1 = 60;
  for (std::size_t i = blank0; i < blank1; ++i)
    seq[i].input.gray.setTo(128);
  SlamSystem slam(testing::cameraModelFor(params), {}, path(0.0));
  int first_lost = -1, first_back = -1;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const auto r = slam.track(seq[i].input);
    if (i < blank0) {
      ASSERT_TRUE(r.tracked()) << i;
    } else if (i < blank1) {
      EXPECT_FALSE(r.tracked()) << "a blank frame got a pose: " << i;
      if (first_lost < 0 && !r.tracked()) first_lost = static_cast<int>(i);
    } else if (first_back < 0 && r.tracked()) {
      first_back = static_cast<int>(i);
      EXPECT_EQ(r.status, TrackingStatus::kRelocalized);
      EXPECT_LT((r.camera_pose.position - seq[i].camera_truth.position).norm(), 0.03);
    }
  }
  EXPECT_LT(first_lost - static_cast<int>(blank0), 3);
  ASSERT_GE(first_back, 0) << "never relocalized";
  EXPECT_LT(first_back - static_cast<int>(blank1), 3);
  EXPECT_EQ(slam.stats().tracking_losses, 1);
  EXPECT_EQ(slam.stats().relocalizations, 1);
}

// Turning on the spot at 0.6 rad/s for 5 s in cast_arena, 320 x 240 at 15 Hz, with the IMU.
struct TurnInPlace {
  sim::CameraParams params = testing::testCameraParams(320, 240);
  BodyPath path = [](double t) {
    return core::Pose3::fromXyzYaw(-3.0, -3.0, 0.0, 0.785 + 0.6 * t);
  };
  std::vector<testing::SequenceFrame> seq =
      testing::renderSequence(castArena(), params, path, 5.0, 15.0);
  std::vector<ImuMeasurement> imu = testing::imuFor(path, 5.0, 200.0);
  /// Frames [b, e) match nothing (mirrored: the corners are there, but no landmark agrees).
  void mirror(std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      cv::flip(seq[i].input.gray.clone(), seq[i].input.gray, 1);
  }
  std::pair<std::vector<FrameResult>, SlamStats> run(const SlamParams& p) const {
    return trackAll(params, p, path, seq, imu);
  }
};

TEST(SlamSystem, ShortLossWhileTurningInPlaceIsBridgedByTheGyro) {
  // Three frames whose image matches nothing cannot track or relocalize.
  TurnInPlace turn;
  const std::size_t bad0 = 30, bad1 = 33;
  turn.mirror(bad0, bad1);
  auto& seq = turn.seq;
  const auto run = [&](const SlamParams& p) { return turn.run(p); };
  const auto [with, with_stats] = run({});
  int bridged = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    ASSERT_TRUE(with[i].tracked()) << "lost at frame " << i;
    if (with[i].status != TrackingStatus::kBridged) continue;
    ++bridged;
    EXPECT_GE(i, bad0);
    EXPECT_LT(i, bad1);
    // The gyro's rotation from the anchor, the body still: close to the truth.
    const core::Pose3 err = seq[i].camera_truth.inverse() * with[i].camera_pose;
    EXPECT_LT(err.position.norm(), 0.03) << i;
    EXPECT_LT(Eigen::AngleAxisd(err.orientation).angle(), 0.02) << i;
  }
  EXPECT_GE(bridged, 1);
  EXPECT_EQ(with_stats.bridges, bridged);
  EXPECT_EQ(with_stats.tracking_losses, 0);
  // Off: the same frames are lost.
  SlamParams off;
  off.bridge_max_s = 0.0;
  const auto [without, without_stats] = run(off);
  EXPECT_GE(without_stats.tracking_losses, 1);
  EXPECT_EQ(without_stats.bridges, 0);
}

TEST(SlamSystem, TurningInPlaceThroughViewsWithoutDepthKeepsAGyroPose) {
  // As in a 1.2 m aisle: 1.5 s of frames that match nothing and have no depth (a shelf face
  // closer than the minimum range). The turn bridge carries the pose.
  TurnInPlace turn;
  const std::size_t bad0 = 30, bad1 = 52;
  turn.mirror(bad0, bad1);
  for (std::size_t i = bad0; i < bad1; ++i)
    turn.seq[i].input.depth.setTo(0.0f);
  const auto& seq = turn.seq;
  const auto run = [&](const SlamParams& p) { return turn.run(p); };
  SlamParams on;
  on.turn_bridge_max_s = 2.5;
  const auto [with, with_stats] = run(on);
  int bridged = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    ASSERT_TRUE(with[i].tracked()) << "lost at frame " << i;
    const core::Pose3 err = seq[i].camera_truth.inverse() * with[i].camera_pose;
    EXPECT_LT(err.position.norm(), 0.03) << i;
    EXPECT_LT(Eigen::AngleAxisd(err.orientation).angle(), 0.02) << i;
    if (with[i].status == TrackingStatus::kBridged) ++bridged;
  }
  EXPECT_GE(bridged, static_cast<int>(bad1 - bad0));
  EXPECT_EQ(with_stats.tracking_losses, 0);
  // Off (the default): without depth the short bridge does not apply, and the frames are lost.
  const auto [without, without_stats] = run({});
  EXPECT_GE(without_stats.tracking_losses, 1);
  for (std::size_t i = bad0; i < bad1; ++i)
    EXPECT_FALSE(without[i].tracked()) << i;
}

TEST(SlamSystem, WeakPoseThatContradictsTheGyroIsNotTrusted) {
  const auto params = testing::testCameraParams(320, 240);
  // Turning on the spot; for three frames only a patch of the image is left, shifted sideways
  // by 8 px: its few corners track to a pose turned by about 8 px / f (0.03 rad), as the plain
  // close wall of the online-map mission did. The gyro knows better.
  const BodyPath path = [](double t) {
    return core::Pose3::fromXyzYaw(-3.0, -3.0, 0.0, 0.785 + 0.4 * t);
  };
  auto seq = testing::renderSequence(castArena(), params, path, 5.0, 15.0);
  const auto imu = testing::imuFor(path, 5.0, 200.0);
  const std::size_t bad0 = 30, bad1 = 33;
  const int shift = 8;
  for (std::size_t i = bad0; i < bad1; ++i) {
    const cv::Mat g = seq[i].input.gray;
    cv::Mat out(g.size(), g.type(), cv::Scalar(128));
    const cv::Rect dst(110, 70, 100, 100);
    g(dst + cv::Point(shift, 0)).copyTo(out(dst));
    seq[i].input.gray = out;
  }
  const auto run = [&](const SlamParams& p) { return trackAll(params, p, path, seq, imu); };
  const auto maxAngleError = [&](const std::vector<FrameResult>& res, std::size_t from) {
    double worst = 0.0;
    for (std::size_t i = from; i < res.size(); ++i) {
      if (!res[i].tracked()) continue;
      const core::Pose3 err = seq[i].camera_truth.inverse() * res[i].camera_pose;
      worst = std::max(worst, Eigen::AngleAxisd(err.orientation).angle());
    }
    return worst;
  };
  const auto [with, with_stats] = run({});
  SlamParams off;
  off.weak_max_gyro_disagreement_rad = 0.0;
  const auto [without, without_stats] = run(off);
  const double err_with = maxAngleError(with, bad0), err_without = maxAngleError(without, bad0);
  std::cerr << "rotation error from the patch frames on: with the check " << err_with
            << " rad, without " << err_without << " rad\n";
  EXPECT_GE(with_stats.gyro_rejections, 1);
  EXPECT_EQ(without_stats.gyro_rejections, 0);
  EXPECT_LT(err_with, 0.01);
  EXPECT_GT(err_without, 0.02);  // the check is what keeps the turn out
}

TEST(SlamSystem, RevisitIsALoopClosureThatLowersTheError) {
  const auto params = testing::testCameraParams(320, 240);
  // A circle of radius 1 m in the open north-west part of the arena, looking outwards at the
  // arena walls, the pillar and the enclosure.
  const double r = 1.0, v = 0.25, w = v / r;
  const core::Vec2 c(-2.5, 1.2);
  const BodyPath path = [=](double t) {
    const double a = M_PI + w * t;
    return core::Pose3::fromXyzYaw(c.x() + r * std::cos(a), c.y() + r * std::sin(a), 0.0, a);
  };
  const double duration = 2 * M_PI / w + 5.0;  // one lap and a bit
  const auto seq = testing::renderSequence(castArena(), params, path, duration, 15.0);
  const auto imu = testing::imuFor(path, duration, 200.0);
  SlamParams sp;
  sp.loop_min_age_s = 15.0;
  SlamSystem slam(testing::cameraModelFor(params), sp, path(0.0));
  int closures_seen = 0;
  slam.setLoopClosureCallback([&](const std::vector<StampedPose>& kfs) {
    ++closures_seen;
    EXPECT_EQ(kfs.size(), slam.keyframes().size());
  });
  std::size_t k = 0;
  for (const auto& f : seq) {
    while (k < imu.size() && imu[k].stamp_s <= f.input.stamp_s)
      slam.addImu(imu[k++]);
    ASSERT_TRUE(slam.track(f.input).tracked()) << f.input.stamp_s;
  }
  ASSERT_GE(slam.stats().loop_closures, 1);
  EXPECT_EQ(closures_seen, slam.stats().loop_closures);
  const auto truth = truthOf(seq);
  const double online = computeAte(slam.onlineTrajectory(), truth).error_m.rmse;
  const double final_ate = computeAte(slam.trajectory(), truth).error_m.rmse;
  std::cerr << "loop closures " << slam.stats().loop_closures << ", ATE online " << online
            << " m, after the pose graph " << final_ate << " m\n";
  EXPECT_LT(final_ate, online);
  EXPECT_LT(final_ate, 0.02);
  // Keyframe clouds are in the map frame at the corrected pose: on average a point lands within
  // 6 cm of where the keyframe's true camera pose puts it. Measured 5.1 cm: at 320x240 this
  // keyframe's orientation is 0.012 rad off, and at 2-4 m range that dominates.
  const std::size_t kfi = slam.keyframes().size() / 2;
  const auto& kf = slam.keyframes()[kfi];
  const auto cloud = slam.keyframeCloudInMap(kfi);
  ASSERT_FALSE(cloud.empty());
  ASSERT_EQ(cloud.size(), kf.cloud.size());
  const auto truth_kf = std::find_if(seq.begin(), seq.end(), [&](const auto& f) {
    return std::abs(f.input.stamp_s - kf.stamp_s) < 1e-9;
  });
  ASSERT_NE(truth_kf, seq.end());
  double sum = 0.0;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    sum += (cloud[i].cast<double>() - truth_kf->camera_truth.transform(kf.cloud[i].cast<double>()))
               .norm();
  EXPECT_LT(sum / static_cast<double>(cloud.size()), 0.06);
}

TEST(SlamSystem, RejectsImagesOfTheWrongSizeAndLosesFramesWithoutDepth) {
  const auto params = testing::testCameraParams(320, 240);
  SlamSystem slam(testing::cameraModelFor(params));
  RgbdInput bad;
  bad.gray = cv::Mat(100, 100, CV_8UC1, cv::Scalar(0));
  bad.depth = cv::Mat(100, 100, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(slam.track(bad), std::invalid_argument);
  auto seq = testing::renderSequence(castArena(), params, driveAndTurn, 0.2, 15.0);
  seq[0].input.depth.setTo(0.0f);
  EXPECT_FALSE(slam.track(seq[0].input).tracked());
  EXPECT_EQ(slam.stats().tracked_frames, 0);
}

}  // namespace
}  // namespace morphnav::slam
