#pragma once
// A minimal waypoint script driven from ground truth: drive (pure pursuit), morph, arm, take
// off, fly, land. Not the mission executive (src/mission does planning, policies and failsafes);
// this exercises the simulator in tests and benchmarks with a mission of realistic length.

#include <functional>
#include <string>
#include <vector>

#include "core/geometry.hpp"
#include "robot/locomotion_mode.hpp"
#include "sim/simulation.hpp"

namespace morphnav::sim {

struct ScriptStep {
  enum class Kind { kDrive, kMorph, kArm, kTakeoff, kFly, kLand, kWait } kind;
  core::Vec3 target = core::Vec3::Zero();  ///< drive: x, y; fly: x, y, z
  robot::LocomotionMode mode = robot::LocomotionMode::kGround;
  double value = 0.0;  ///< take-off altitude / wait seconds

  static ScriptStep make(Kind k, const core::Vec3& target = core::Vec3::Zero(),
                         robot::LocomotionMode m = robot::LocomotionMode::kGround, double v = 0) {
    ScriptStep s{k, core::Vec3::Zero()};
    s.target = target;
    s.mode = m;
    s.value = v;
    return s;
  }
  static ScriptStep drive(double x, double y) { return make(Kind::kDrive, {x, y, 0.0}); }
  static ScriptStep morph(robot::LocomotionMode m) {
    return make(Kind::kMorph, core::Vec3::Zero(), m);
  }
  static ScriptStep arm() { return make(Kind::kArm); }
  static ScriptStep takeoff(double alt) {
    return make(Kind::kTakeoff, core::Vec3::Zero(), robot::LocomotionMode::kAir, alt);
  }
  static ScriptStep fly(const core::Vec3& p) { return make(Kind::kFly, p); }
  static ScriptStep land() { return make(Kind::kLand); }
  static ScriptStep wait(double s) {
    return make(Kind::kWait, core::Vec3::Zero(), robot::LocomotionMode::kGround, s);
  }
};

class ScriptedMission {
 public:
  explicit ScriptedMission(std::vector<ScriptStep> steps) : steps_(std::move(steps)) {}

  /// Runs until the script ends, a failure event happens, or `timeout_s` of sim time passes.
  /// Returns true when every step completed without a failure.
  bool run(Simulation& sim, double timeout_s);
  /// The same, calling `after_step` after every simulation step (e.g. to record sensor data);
  /// when it returns false the run stops there, stopped() holds and run returns false.
  bool run(Simulation& sim, double timeout_s, const std::function<bool()>& after_step);
  bool stopped() const { return stopped_; }
  std::size_t completedSteps() const { return index_; }
  const std::string& error() const { return error_; }

 private:
  bool advance(Simulation& sim);  // true: current step done

  std::vector<ScriptStep> steps_;
  std::size_t index_ = 0;
  bool started_ = false;
  bool stopped_ = false;
  double step_start_s_ = 0.0;
  std::string error_;
};

/// The paper's experiment in `cast_arena`: drive to wp1, morph, fly over the enclosure wall
/// to wp2, land, morph back, drive to wp3.
std::vector<ScriptStep> castArenaScript();

}  // namespace morphnav::sim
