// `morphnav bench slam`: our SLAM against OpenCV contrib's RGB-D odometries
// (cv::rgbd::RgbdOdometry, photometric + geometric; cv::rgbd::ICPOdometry, geometric) on the same
// frames in the same process: CPU ms per frame and ATE against the simulator's ground truth.
// The sequences are rendered with `slam-export`'s routes into a temporary directory first, and
// every method reads the same decoded frames from memory (decoding is not timed).

#include <chrono>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include <opencv2/rgbd.hpp>

#include "bench/bench_result.hpp"
#include "bench/slam_bench.hpp"
#include "core/clock.hpp"
#include "slam/slam_system.hpp"
#include "slam/trajectory_eval.hpp"
#include "slam/tum_dataset.hpp"
#include "slam_export.hpp"

namespace morphnav::bench {
namespace {

struct LoadedSequence {
  slam::TumSequence seq;
  slam::CameraModel camera;
  std::vector<slam::RgbdInput> frames;
};

LoadedSequence load(const std::filesystem::path& dir, std::size_t max_frames) {
  LoadedSequence s;
  s.seq = slam::loadTumSequence(dir);
  s.camera = s.seq.camera->model;
  const std::size_t n = std::min(max_frames, s.seq.frames.size());
  for (std::size_t i = 0; i < n; ++i)
    s.frames.push_back(slam::loadFrame(s.seq, i));
  return s;
}

struct RunResult {
  double ms_per_frame = 0.0;
  double ate_m = 0.0;
  int tracked = 0;
  nlohmann::json extra = nlohmann::json::object();
};

RunResult runOurs(const LoadedSequence& s) {
  const auto& gt = s.seq.ground_truth;
  const core::Pose3 body0 = gt.front().pose * s.camera.body_to_camera.inverse();
  slam::SlamSystem slam(s.camera, {}, body0);
  std::size_t k = 0;
  const double t0 = core::threadCpuMs();
  for (const auto& f : s.frames) {
    while (k < s.seq.imu.size() && s.seq.imu[k].stamp_s <= f.stamp_s)
      slam.addImu(s.seq.imu[k++]);
    slam.track(f);
  }
  const double cpu = core::threadCpuMs() - t0;
  RunResult r;
  r.ms_per_frame = cpu / static_cast<double>(s.frames.size());
  r.ate_m = slam::computeAte(slam.trajectory(), gt).error_m.rmse;
  r.tracked = slam.stats().tracked_frames;
  std::size_t bytes = 0;
  for (const auto& kf : slam.keyframes())
    bytes += kf.memoryBytes();
  const auto& st = slam.stats();
  r.extra = {{"frontend_ms_per_frame", st.frontend_ms_total / st.frames},
             {"backend_ms_per_frame", st.backend_ms_total / st.frames},
             {"keyframes", st.keyframes},
             {"loop_closures", st.loop_closures},
             {"tracking_losses", st.tracking_losses},
             {"bytes_per_keyframe", st.keyframes ? bytes / st.keyframes : 0},
             {"online_ate_m", slam::computeAte(slam.onlineTrajectory(), gt).error_m.rmse}};
  return r;
}

// Frame-to-frame odometry chained from the true first pose. OpenCV's Rt maps points of the
// source frame into the destination frame (p_dst = Rt p_src).
RunResult runOpenCv(const LoadedSequence& s, cv::rgbd::Odometry& odom) {
  const auto& gt = s.seq.ground_truth;
  core::Pose3 pose = gt.front().pose;
  slam::Trajectory traj{{s.frames.front().stamp_s, pose}};
  int tracked = 1;
  double cpu = 0.0;
  for (std::size_t i = 1; i < s.frames.size(); ++i) {
    const auto& a = s.frames[i - 1];
    const auto& b = s.frames[i];
    cv::Mat rt;
    const double t0 = core::threadCpuMs();
    const bool ok = odom.compute(a.gray, a.depth, cv::Mat(), b.gray, b.depth, cv::Mat(), rt);
    cpu += core::threadCpuMs() - t0;
    if (ok) {
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          m(r, c) = rt.at<double>(r, c);
      Eigen::Isometry3d dst_from_src(m);
      pose = pose * core::Pose3::fromIsometry(dst_from_src.inverse());
      ++tracked;
    }
    traj.push_back({b.stamp_s, pose});  // a failed frame keeps the last pose (no motion)
  }
  RunResult r;
  r.ms_per_frame = cpu / static_cast<double>(s.frames.size() - 1);
  r.ate_m = slam::computeAte(traj, gt).error_m.rmse;
  r.tracked = tracked;
  return r;
}

}  // namespace

std::vector<BenchResult> runSlamBenchOn(const std::vector<SlamBenchInput>& inputs) {
  std::vector<BenchResult> out;
  for (const auto& in : inputs) {
    const LoadedSequence s = load(in.dir, in.max_frames);
    const auto& k = s.camera.intrinsics;
    const cv::Mat kmat = (cv::Mat_<float>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
    const float min_d = static_cast<float>(s.camera.depth.min_m);
    const float max_d = static_cast<float>(s.camera.depth.max_m);
    cv::rgbd::RgbdOdometry rgbd(kmat, min_d, max_d);
    cv::rgbd::ICPOdometry icp(kmat, min_d, max_d);
    const RunResult ours = runOurs(s);
    const RunResult peer_rgbd = runOpenCv(s, rgbd);
    const RunResult peer_icp = runOpenCv(s, icp);
    for (const auto& [peer_name, peer] : {std::pair{"opencv RgbdOdometry", &peer_rgbd},
                                          std::pair{"opencv ICPOdometry", &peer_icp}}) {
      BenchResult b;
      b.name = "slam_" + in.name + (peer == &peer_rgbd ? "_rgbd" : "_icp");
      b.ours_ms = ours.ms_per_frame;
      b.peer = peer_name;
      b.peer_ms = peer->ms_per_frame;
      b.extra = ours.extra;
      b.extra["frames"] = s.frames.size();
      b.extra["ours_ate_m"] = ours.ate_m;
      b.extra["peer_ate_m"] = peer->ate_m;
      b.extra["ours_tracked"] = ours.tracked;
      b.extra["peer_tracked"] = peer->tracked;
      out.push_back(std::move(b));
    }
  }
  return out;
}

std::vector<BenchResult> runSlamBench() {
  namespace fs = std::filesystem;
  const fs::path root =
      fs::temp_directory_path() / ("morphnav_bench_slam_" + std::to_string(::getpid()));
  std::vector<SlamBenchInput> inputs;
  for (const char* scenario : {"cast_arena", "warehouse"}) {
    cli::SlamExportOptions opt;
    opt.scenario = scenario;
    opt.out = (root / scenario).string();
    opt.quiet = true;
    std::cerr << "bench slam: rendering " << scenario << " (slam-export's route, 640x480)\n";
    if (cli::runSlamExport(opt) != 0)
      throw std::runtime_error(std::string("slam-export failed on ") + scenario);
    inputs.push_back({scenario, opt.out});
  }
  auto out = runSlamBenchOn(inputs);
  std::error_code ec;
  fs::remove_all(root, ec);
  return out;
}

}  // namespace morphnav::bench
