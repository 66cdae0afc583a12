#pragma once
// The executive's pose from the SLAM on the simulated robot's own sensors: every camera frame
// the simulator renders (at the profile's rate) and every IMU sample go into a SlamSystem, and
// its body pose is the estimate. Ground truth is read only to score the SLAM (accuracy()), never
// to make the estimate.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "robot/localization.hpp"
#include "sim/simulation.hpp"
#include "slam/slam_system.hpp"

namespace morphnav::stack {

struct SlamAccuracy {
  int frames = 0;       ///< frames that got a pose
  double rmse_m = 0.0;  ///< body position error against ground truth, no alignment
  double max_m = 0.0;
  double mean_ms = 0.0;  ///< SLAM time per frame (front end + back end), wall
};

class SlamLocalization final : public robot::Localization {
 public:
  /// The SLAM's map frame starts where the simulator says the robot starts (as a real robot
  /// starts its map at its start pose); `sim` must render frames (camera.enabled).
  SlamLocalization(sim::Simulation& sim, const slam::CameraModel& camera,
                   slam::SlamParams params = {});
  void update() override;
  std::optional<robot::PoseEstimate> latest() const override { return latest_; }

  /// The newest tracked frame with the camera pose the SLAM gave it, once (for the live map:
  /// the depth goes where the robot believes the camera was, never where the simulator says).
  struct TrackedFrame {
    sim::RgbdFrame frame;
    core::Pose3 camera_pose;
  };
  std::optional<TrackedFrame> takeTrackedFrame() { return std::exchange(tracked_, std::nullopt); }

  const slam::SlamSystem& slam() const { return slam_; }
  /// Called after every SLAM loop closure (keyframe poses corrected), inside update().
  void setLoopClosureCallback(std::function<void(const slam::SlamSystem&)> cb) {
    slam_.setLoopClosureCallback([this, cb = std::move(cb)](const auto&) { cb(slam_); });
  }
  SlamAccuracy accuracy() const;
  /// One row per camera frame (lost ones too), header first: the estimate beside ground truth,
  /// to see where an error starts (slam.csv in the run directory).
  std::string traceCsv() const { return trace_; }

 private:
  void appendTrace(const slam::FrameResult& r, const core::Pose3& truth);

  sim::Simulation& sim_;
  slam::SlamSystem slam_;
  std::optional<robot::PoseEstimate> latest_;
  std::optional<TrackedFrame> tracked_;
  unsigned resets_ = 0;
  std::vector<double> errors_;
  double ms_total_ = 0.0;
  std::string trace_ =
      "t_s,status,features,inliers,keyframe,loop,x,y,z,yaw,true_x,true_y,true_z,true_yaw,"
      "error_m\n";
};

}  // namespace morphnav::stack
