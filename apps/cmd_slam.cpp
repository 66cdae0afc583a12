// `morphnav slam DIR [--out DIR] [--json] [--no-loop-closure] [--no-imu] [--frames N]`:
// runs our RGB-D + IMU SLAM on a TUM-format sequence and writes its trajectory in TUM format.

#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "slam/slam_system.hpp"
#include "slam/trajectory_eval.hpp"
#include "slam/tum_dataset.hpp"

namespace morphnav::cli {
namespace {

struct SlamArgs {
  std::string dir;
  std::string out;
  std::string camera;
  bool json = false;
  bool no_loop_closure = false;
  bool no_imu = false;
  std::size_t frames = 0;
};

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  if (!f) throw InputError("cannot write '" + p.string() + "'");
}

// The body pose at the first frame: the ground truth's camera pose there when the sequence
// has one (so that the estimate is in the ground truth's frame), else the origin.
core::Pose3 initialBodyPose(const slam::TumSequence& seq, const slam::CameraModel& cam) {
  if (seq.ground_truth.empty() || seq.frames.empty()) return {};
  const double t0 = seq.frames.front().rgb_stamp_s;
  const auto& gt = seq.ground_truth;
  const auto it = std::min_element(gt.begin(), gt.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.stamp_s - t0) < std::abs(b.stamp_s - t0);
  });
  if (std::abs(it->stamp_s - t0) > 0.02) return {};
  return it->pose * cam.body_to_camera.inverse();
}

int runSlam(const SlamArgs& args) {
  const slam::TumSequence seq = slam::loadTumSequence(args.dir);
  slam::TumCameraInfo info;
  if (!args.camera.empty()) {
    std::ifstream f(args.camera);
    if (!f) throw InputError("--camera: cannot read '" + args.camera + "'");
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    info = slam::parseCameraYaml(text, args.camera);
  } else if (seq.camera) {
    info = *seq.camera;
  } else {
    throw InputError(args.dir + ": no camera.yaml; give the intrinsics with --camera FILE");
  }
  if (seq.frames.empty()) throw InputError(args.dir + ": no associated rgb/depth frames");

  slam::SlamParams params;
  params.loop_closure = !args.no_loop_closure;
  const bool use_imu = !args.no_imu && seq.imu_has_gyro && !seq.imu.empty();
  params.use_gyro = use_imu;
  params.gravity_prior = !args.no_imu && !seq.imu.empty();
  slam::SlamSystem slam(info.model, params, initialBodyPose(seq, info.model));

  const std::size_t n =
      args.frames > 0 ? std::min(args.frames, seq.frames.size()) : seq.frames.size();
  std::size_t imu_next = 0;
  std::vector<std::pair<std::size_t, std::size_t>> lost_ranges;
  for (std::size_t i = 0; i < n; ++i) {
    slam::RgbdInput frame = slam::loadFrame(seq, i);
    if (!args.no_imu) {
      while (imu_next < seq.imu.size() && seq.imu[imu_next].stamp_s <= frame.stamp_s)
        slam.addImu(seq.imu[imu_next++]);
    }
    const slam::FrameResult r = slam.track(frame);
    if (!r.tracked()) {
      if (!lost_ranges.empty() && lost_ranges.back().second == i)
        lost_ranges.back().second = i + 1;
      else
        lost_ranges.emplace_back(i, i + 1);
    }
  }
  const slam::SlamStats& st = slam.stats();
  const slam::Trajectory traj = slam.trajectory();

  nlohmann::json summary = {
      {"frames", st.frames},
      {"tracked_frames", st.tracked_frames},
      {"tracking_losses", st.tracking_losses},
      {"relocalizations", st.relocalizations},
      {"loop_closures", st.loop_closures},
      {"keyframes", st.keyframes},
      {"ms_per_frame", st.frames ? st.frontend_ms_total / st.frames : 0.0},
      {"backend_ms_per_frame", st.frames ? st.backend_ms_total / st.frames : 0.0},
  };
  nlohmann::json lost = nlohmann::json::array();
  for (const auto& [a, b] : lost_ranges)
    lost.push_back({a, b});
  summary["lost_frames"] = lost;
  if (!seq.ground_truth.empty() && traj.size() >= 3) {
    const auto ate = slam::computeAte(traj, seq.ground_truth);
    const auto ate_online = slam::computeAte(slam.onlineTrajectory(), seq.ground_truth);
    summary["ate_rmse_m"] = ate.error_m.rmse;
    summary["ate_online_rmse_m"] = ate_online.error_m.rmse;
  }
  if (!args.out.empty()) {
    std::filesystem::create_directories(args.out);
    const std::filesystem::path out(args.out);
    writeText(out / "trajectory.txt", slam::formatTumTrajectory(traj));
    writeText(out / "trajectory_online.txt", slam::formatTumTrajectory(slam.onlineTrajectory()));
    slam::Trajectory kfs;
    for (const auto& k : slam.keyframes())
      kfs.push_back({k.stamp_s, k.pose});
    writeText(out / "keyframes.txt", slam::formatTumTrajectory(kfs));
    writeText(out / "slam_summary.json", summary.dump(2) + "\n");
  }
  if (args.json) {
    printJson(summary);
  } else {
    Table t({"frames", "tracked", "losses", "reloc", "loops", "keyframes", "ms/frame", "ATE m"});
    t.row({std::to_string(st.frames), std::to_string(st.tracked_frames),
           std::to_string(st.tracking_losses), std::to_string(st.relocalizations),
           std::to_string(st.loop_closures), std::to_string(st.keyframes),
           fmt(summary["ms_per_frame"].get<double>(), 2),
           summary.contains("ate_rmse_m") ? fmt(summary["ate_rmse_m"].get<double>(), 4) : "-"});
    t.print(std::cout);
  }
  return st.tracked_frames > 0 ? kExitOk : kExitFailed;
}

}  // namespace

void registerSlamCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SlamArgs>();
  auto* cmd = app.add_subcommand("slam", "run the RGB-D + IMU SLAM on a TUM-format sequence");
  cmd->add_option("dir", args->dir, "sequence directory (rgb.txt, depth.txt, camera.yaml, ...)")
      ->required();
  cmd->add_option("--out", args->out,
                  "write trajectory.txt (TUM), trajectory_online.txt, keyframes.txt, "
                  "slam_summary.json here");
  cmd->add_option("--camera", args->camera, "camera.yaml to use instead of the sequence's");
  cmd->add_option("--frames", args->frames, "stop after N frames (0 = all)");
  cmd->add_flag("--no-loop-closure", args->no_loop_closure, "front end and pose graph only");
  cmd->add_flag("--no-imu", args->no_imu, "ignore imu.txt / accelerometer.txt");
  cmd->add_flag("--json", args->json, "one JSON document on stdout");
  cmd->callback([args, &exit_code] { exit_code = runGuarded([&] { return runSlam(*args); }); });
}

}  // namespace morphnav::cli
