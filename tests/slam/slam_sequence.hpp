#pragma once
// Test sequences for the SLAM: the simulator's RGB-D camera rendered along an analytic body
// trajectory in a built-in world, with the matching noise-free IMU (gyro and specific force
// from the trajectory's derivatives), and the camera model the SLAM should use for it.

#include <cmath>
#include <functional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sim/rgbd_camera.hpp"
#include "slam/camera_model.hpp"
#include "slam/slam_types.hpp"
#include "world/scenario.hpp"

namespace morphnav::slam::testing {

struct SequenceFrame {
  RgbdInput input;
  core::Pose3 camera_truth;  ///< optical frame in map
};

/// Body pose (FLU in map) at time t.
using BodyPath = std::function<core::Pose3(double)>;

inline sim::CameraParams testCameraParams(int width, int height) {
  sim::CameraParams c;
  c.width = width;
  c.height = height;
  c.threads = 2;
  return c;
}

inline CameraModel cameraModelFor(const sim::CameraParams& c) {
  CameraModel m;
  m.intrinsics = intrinsicsFromFov(c.width, c.height, c.hfov_rad, c.vfov_rad);
  m.depth = {c.min_range_m, c.max_range_m, c.depth_noise_coeff};
  m.body_to_camera = {c.mount_offset, opticalInBody(c.mount_pitch_rad)};
  return m;
}

/// Renders frames at `rate_hz` for `duration_s`.
inline std::vector<SequenceFrame> renderSequence(const world::World& world,
                                                 const sim::CameraParams& params,
                                                 const BodyPath& path, double duration_s,
                                                 double rate_hz, std::uint64_t seed = 3) {
  sim::RgbdCamera cam(params, seed);
  std::vector<SequenceFrame> out;
  const int n = static_cast<int>(duration_s * rate_hz);
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    const auto f = cam.render(world, path(t), static_cast<std::int64_t>(t * 1e9));
    SequenceFrame s;
    s.camera_truth = f.camera_pose;
    s.input.stamp_s = t;
    cv::Mat rgb(params.height, params.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
    cv::cvtColor(rgb, s.input.gray, cv::COLOR_RGB2GRAY);
    s.input.depth =
        cv::Mat(params.height, params.width, CV_32FC1, const_cast<float*>(f.depth.data())).clone();
    out.push_back(std::move(s));
  }
  return out;
}

/// Noise-free IMU at `rate_hz` from the path's derivatives (central differences).
inline std::vector<ImuMeasurement> imuFor(const BodyPath& path, double duration_s, double rate_hz,
                                          double gravity = 9.80665) {
  std::vector<ImuMeasurement> out;
  const double h = 1e-3;
  for (int i = 1; i <= static_cast<int>(duration_s * rate_hz); ++i) {
    const double t = i / rate_hz;
    const core::Pose3 p0 = path(t - h), p1 = path(t), p2 = path(t + h);
    const core::Vec3 acc = (p2.position - 2.0 * p1.position + p0.position) / (h * h);
    ImuMeasurement m;
    m.stamp_s = t;
    m.accel = p1.orientation.conjugate() * (acc + core::Vec3(0, 0, gravity));
    // Mean rate over the sample interval ending at t (what the SLAM's integration assumes).
    const core::Pose3 pa = path(t - 1.0 / rate_hz);
    const Eigen::AngleAxisd aa(pa.orientation.conjugate() * p1.orientation);
    m.gyro = aa.axis() * aa.angle() * rate_hz;
    out.push_back(m);
  }
  return out;
}

}  // namespace morphnav::slam::testing
