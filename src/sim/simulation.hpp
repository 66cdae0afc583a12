#pragma once
// Fixed-step simulation of the M4 in a world: the vehicle, its collisions with the world, the
// IMU and the RGB-D camera, on a core::SimClock (integer nanoseconds). Deterministic for a
// seed: two runs with the same seed, world and command sequence produce byte-identical
// trajectory logs. Runs as fast as possible, or paced to the wall clock through a core::Clock
// (a RealClock by default) when SimParams::real_time is set.
//
//   auto scenario = world::loadBuiltinScenario("cast_arena");
//   sim::Simulation sim = sim::Simulation::fromScenario(scenario);
//   sim.vehicle().setWheelSpeeds(robot::unicycleToWheels(0.3, 0.0, 0.30, 0.125));
//   sim.runFor(2.0);
//   for (const auto& e : sim.takeEvents()) ...   // collisions are failures
//   sim.vehicle().requestMorph(robot::LocomotionMode::kAir);

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/clock.hpp"
#include "robot/robot_profile.hpp"
#include "sim/imu_sim.hpp"
#include "sim/rgbd_camera.hpp"
#include "sim/sim_events.hpp"
#include "sim/sim_params.hpp"
#include "sim/vehicle.hpp"
#include "world/scenario.hpp"
#include "world/world.hpp"

namespace morphnav::sim {

class Simulation {
 public:
  /// The robot starts at rest in the UGV configuration at (start.x, start.y, yaw) on the
  /// surface below. Throws std::invalid_argument for a bad step or a start inside a solid.
  Simulation(world::World world, const robot::RobotProfile& profile, const core::Pose3& start,
             SimParams params = {});
  /// With the scenario robot's camera (simParamsForProfile(scenario.robot)).
  static Simulation fromScenario(const world::Scenario& scenario);
  static Simulation fromScenario(const world::Scenario& scenario, SimParams params);

  // --- time ---
  core::SimClock& clock() { return clock_; }
  double time() const { return clock_.now(); }
  std::int64_t stepNs() const { return step_ns_; }
  /// One fixed step (paced when real_time).
  void step();
  /// Steps until `seconds` more simulated time has passed (rounded up to whole steps).
  void runFor(double seconds);
  /// Steps until `done()` holds or `timeout_s` passes; returns whether done() held.
  template <typename Pred>
  bool runUntil(Pred&& done, double timeout_s) {
    const std::int64_t end = clock_.nowNs() + core::secondsToNs(timeout_s);
    while (!done()) {
      if (clock_.nowNs() >= end) return false;
      step();
    }
    return true;
  }
  /// Wall clock used for pacing (nullptr: an owned RealClock). Not owned.
  void setPacingClock(core::Clock* wall) { pacing_clock_ = wall; }

  // --- the robot and its world ---
  Vehicle& vehicle() { return *vehicle_; }
  const Vehicle& vehicle() const { return *vehicle_; }
  const world::World& world() const { return world_; }
  /// Places a new solid in the world now (a world that changes during a mission: collisions,
  /// the camera and the ground contact see it from the next step). It must not intersect the
  /// vehicle; throws std::invalid_argument if it does.
  void addSolid(const world::Solid& solid);
  const SimParams& params() const { return params_; }
  core::Pose3 groundTruthPose() const { return vehicle_->pose(); }

  // --- events ---
  /// Events since the last call.
  std::vector<SimEvent> takeEvents();
  /// Every event of the run.
  const std::vector<SimEvent>& eventLog() const { return log_events_; }
  int collisionCount() const { return collisions_; }
  /// A failure event (collision, fall, hard landing, empty battery) happened.
  bool failed() const { return failed_; }

  // --- sensors ---
  /// IMU samples since the last call (rate ImuParams::rate_hz).
  std::vector<ImuSample> takeImuSamples();
  /// The newest frame rendered during step() (camera.enabled), once.
  std::optional<RgbdFrame> takeFrame();
  /// Renders a frame now, at the current ground-truth pose.
  RgbdFrame renderFrame();
  RgbdCamera& camera() { return *camera_; }

  // --- trajectory log (CSV, one row per 1 / log_rate_hz) ---
  const std::string& trajectoryCsv() const { return trajectory_; }
  static const char* trajectoryHeader();

 private:
  void checkCollision(const core::Pose3& before);
  void record(const SimEvent& e);
  void logRow();
  void pace();

  world::World world_;
  SimParams params_;
  core::SimClock clock_;
  std::int64_t step_ns_;
  std::unique_ptr<Vehicle> vehicle_;
  ImuSim imu_;
  std::unique_ptr<RgbdCamera> camera_;
  std::int64_t next_imu_ns_ = 0, imu_period_ns_, last_imu_ns_ = 0;
  std::int64_t next_frame_ns_ = 0, frame_period_ns_;
  std::int64_t next_log_ns_ = 0, log_period_ns_;
  std::vector<ImuSample> imu_samples_;
  std::optional<RgbdFrame> frame_;
  std::vector<SimEvent> pending_events_, log_events_;
  bool in_contact_ = false;
  bool failed_ = false;
  int collisions_ = 0;
  std::string trajectory_;
  core::RealClock own_wall_;
  core::Clock* pacing_clock_ = nullptr;  // null: own_wall_ (stays valid across moves)
  std::int64_t pace_sim_origin_ = -1, pace_wall_origin_ = 0;
};

}  // namespace morphnav::sim
