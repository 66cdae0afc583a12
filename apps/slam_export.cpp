// runSlamExport (slam_export.hpp): renders a simulated RGB-D + IMU sequence with the real
// simulator along a scripted route (drive, fly, revisit the start) and writes it in the TUM
// RGB-D format with ground truth, so that any SLAM system can run on it. Shared by
// `morphnav slam-export` and `morphnav-bench slam`.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_common.hpp"
#include "sim/scripted_mission.hpp"
#include "sim/simulation.hpp"
#include "slam/tum_dataset.hpp"
#include "slam_export.hpp"
#include "stack/slam_camera.hpp"

namespace morphnav::cli {

namespace {

using robot::LocomotionMode;
using S = sim::ScriptStep;

// Each route starts and ends at the scenario's start pose, heading as at the start, so that
// the last seconds revisit the first view (a loop closure more than 30 s later).
std::vector<S> castArenaRoute() {
  return {S::drive(-2.0, -2.5),  // towards the crate, then north past it
          S::drive(-1.0, -0.5),
          S::drive(-2.5, 2.0),  // wp1 of the paper's experiment
          S::morph(LocomotionMode::kAir),
          S::arm(),
          S::takeoff(1.5),
          S::fly({-2.5, 2.0, 1.5}),
          S::fly({1.5, 1.0, 1.5}),    // over the 1 m enclosure wall
          S::fly({2.5, -1.0, 1.5}),   // across the enclosure
          S::fly({-1.5, -2.5, 1.5}),  // back out over the south-west corner
          S::land(),
          S::morph(LocomotionMode::kGround),
          S::drive(-4.0, -4.0),  // behind the start, then back onto it facing north-east
          S::drive(-3.5, -3.5)};
}

std::vector<S> warehouseRoute() {
  return {S::drive(5.5, -6.0),  // along the south wall, west
          S::drive(2.5, -6.0),
          S::drive(2.5, -2.0),  // north past the aisle ends
          S::morph(LocomotionMode::kAir),
          S::arm(),
          S::takeoff(1.5),
          S::fly({2.5, -2.0, 1.5}),
          S::fly({2.5, 3.5, 1.5}),
          S::fly({6.5, 3.5, 1.5}),   // under the conveyor (base 2.2 m)
          S::fly({6.5, -4.5, 1.5}),  // over the barrels
          S::land(),
          S::morph(LocomotionMode::kGround),
          S::drive(9.0, -6.5),  // east of the start, then back onto it facing west
          S::drive(8.0, -6.5)};
}

// Any other scenario: a 1.5 m square ahead-left of the start, back onto the start heading.
std::vector<S> genericRoute(const core::Pose3& start) {
  const double c = std::cos(start.yaw()), s = std::sin(start.yaw());
  auto at = [&](double f, double l) {
    return S::drive(start.position.x() + c * f - s * l, start.position.y() + s * f + c * l);
  };
  return {at(1.5, 0.0), at(1.5, 1.5), at(0.0, 1.5), at(-0.6, 0.0), at(0.0, 0.0)};
}

std::pair<int, int> parseBlank(const std::string& text) {
  const auto colon = text.find(':');
  int a = -1, b = -1;
  try {
    if (colon != std::string::npos) {
      std::size_t ua = 0, ub = 0;
      a = std::stoi(text.substr(0, colon), &ua);
      b = std::stoi(text.substr(colon + 1), &ub);
      if (ua != colon || ub != text.size() - colon - 1) a = -1;
    }
  } catch (const std::exception&) {
    a = -1;
  }
  if (a < 0 || b <= a)
    throw InputError("--blank-frames: expected A:B with 0 <= A < B (frames A..B-1), got '" + text +
                     "'");
  return {a, b};
}

}  // namespace

int runSlamExport(const SlamExportOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  world::Scenario sc = loadScenarioArg(opt.scenario);
  robot::RobotProfile& profile = sc.robot;
  // Realistic rates for a camera that must overlap frame to frame (15 Hz): <= 0.3 m/s and
  // <= 0.45 rad/s on the ground, <= 0.8 m/s in the air.
  profile.ground.cruise_speed = std::min(profile.ground.cruise_speed, 0.3);
  profile.ground.max_yaw_rate = std::min(profile.ground.max_yaw_rate, 0.45);
  profile.air.max_speed = std::min(profile.air.max_speed, 0.8);
  profile.air.cruise_speed = std::min(profile.air.cruise_speed, profile.air.max_speed);
  profile.air.max_yaw_rate = std::min(profile.air.max_yaw_rate, 0.45);
  if (opt.width) profile.camera.width = opt.width;
  if (opt.height) profile.camera.height = opt.height;
  if (opt.rate_hz > 0.0) profile.camera.rate_hz = opt.rate_hz;
  const auto& cam = profile.camera;
  if (cam.width < 160 || cam.width > 848 || cam.height < 120 || cam.height > 480)
    throw InputError("--width/--height: " + std::to_string(cam.width) + "x" +
                     std::to_string(cam.height) + " is outside 160x120 .. 848x480");
  if (!(cam.rate_hz >= 0.1 && cam.rate_hz <= 90.0))
    throw InputError("--rate: expected 0.1 .. 90 Hz, got " + fmt(cam.rate_hz, 3));
  std::optional<std::pair<int, int>> blank;
  if (!opt.blank.empty()) blank = parseBlank(opt.blank);

  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(opt.out, ec) && !(fs::is_directory(opt.out, ec) && fs::is_empty(opt.out, ec)))
    throw InputError("--out: " + opt.out + " exists and is not an empty directory");

  sim::SimParams sp = sim::simParamsForProfile(profile);
  sp.seed = opt.seed;
  sp.camera.enabled = true;
  sim::Simulation sim = sim::Simulation::fromScenario(sc, sp);
  slam::TumWriter writer(opt.out, stack::tumCameraInfo(cam));

  std::vector<S> route = sc.name == "cast_arena"  ? castArenaRoute()
                         : sc.name == "warehouse" ? warehouseRoute()
                                                  : genericRoute(sc.start);
  sim::ScriptedMission mission(route);
  const bool progress = ::isatty(STDERR_FILENO) && !opt.json;
  std::size_t imu_samples = 0;
  double driven_m = 0.0, flown_m = 0.0;
  core::Vec3 last = sim.groundTruthPose().position;
  const int w = cam.width, h = cam.height;
  auto record = [&]() -> bool {
    for (const auto& s : sim.takeImuSamples()) {
      slam::ImuMeasurement m;
      m.stamp_s = 1e-9 * static_cast<double>(s.stamp_ns);
      m.accel = s.accel;
      m.gyro = s.gyro;
      writer.writeImu(m);
      ++imu_samples;
    }
    const core::Vec3 p = sim.groundTruthPose().position;
    const double step = (p - last).norm();
    const bool airborne = sim.vehicle().air().phase() != sim::FlightPhase::kDisarmed &&
                          p.z() > sim.world().surfaceHeightAt(p.x(), p.y()) + 0.02;
    (airborne ? flown_m : driven_m) += step;
    last = p;
    if (auto f = sim.takeFrame()) {
      const int index = static_cast<int>(writer.framesWritten());
      cv::Mat rgb(h, w, CV_8UC3, f->rgb.data());
      cv::Mat depth(h, w, CV_32FC1, f->depth.data());
      if (blank && index >= blank->first && index < blank->second)
        rgb = cv::Mat(h, w, CV_8UC3, cv::Scalar(128, 128, 128));  // textureless view
      const double t = 1e-9 * static_cast<double>(f->stamp_ns);
      writer.writeFrame(t, rgb, depth);
      writer.writeGroundTruth({t, f->camera_pose});
      if (progress && index % 15 == 0)
        std::cerr << "\rslam-export: frame " << index << " (t = " << fmt(t, 1) << " s)"
                  << std::flush;
      if (opt.frames > 0 && static_cast<int>(writer.framesWritten()) >= opt.frames) return false;
    }
    return true;
  };
  record();  // the frame rendered at t = 0 is taken on the first step
  const bool done = mission.run(sim, 900.0, record);
  if (progress) std::cerr << "\n";
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const bool ok = done || mission.stopped();
  const std::string outcome = done ? "complete" : mission.stopped() ? "stopped" : mission.error();
  const double duration = writer.framesWritten() > 1 ? sim.time() : 0.0;

  if (opt.quiet) {
  } else if (opt.json) {
    nlohmann::json j = {{"scenario", sc.name},
                        {"out", opt.out},
                        {"frames", writer.framesWritten()},
                        {"imu_samples", imu_samples},
                        {"width", w},
                        {"height", h},
                        {"rate_hz", cam.rate_hz},
                        {"duration_s", duration},
                        {"driven_m", driven_m},
                        {"flown_m", flown_m},
                        {"script", outcome},
                        {"steps_completed", mission.completedSteps()},
                        {"steps", route.size()},
                        {"wall_time_s", wall_s}};
    if (blank) j["blank_frames"] = {blank->first, blank->second};
    printJson(j);
  } else {
    Table t({"slam-export", sc.name});
    t.row({"frames", std::to_string(writer.framesWritten()) + " (" + std::to_string(w) + "x" +
                         std::to_string(h) + " @ " + fmt(cam.rate_hz, 1) + " Hz)"});
    t.row({"imu samples", std::to_string(imu_samples)});
    t.row({"duration", fmt(duration, 2) + " s"});
    t.row({"driven", fmt(driven_m, 2) + " m"});
    t.row({"flown", fmt(flown_m, 2) + " m"});
    if (blank)
      t.row({"blank frames",
             std::to_string(blank->first) + " .. " + std::to_string(blank->second - 1)});
    t.row({"script", outcome + " (" + std::to_string(mission.completedSteps()) + "/" +
                         std::to_string(route.size()) + " steps)"});
    t.row({"output", opt.out});
    t.row({"wall time", fmt(wall_s, 1) + " s"});
    t.print(std::cout);
  }
  if (!ok) {
    std::cerr << "error: the scripted route failed: " << outcome
              << " (the frames so far are written)\n";
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace morphnav::cli
