#include "sim/scripted_mission.hpp"

#include <algorithm>
#include <cmath>

namespace morphnav::sim {

using core::Vec3;
using robot::LocomotionMode;

bool ScriptedMission::run(Simulation& sim, double timeout_s) {
  return run(sim, timeout_s, {});
}

bool ScriptedMission::run(Simulation& sim, double timeout_s,
                          const std::function<bool()>& after_step) {
  const double end = sim.time() + timeout_s;
  while (index_ < steps_.size()) {
    if (sim.failed()) {
      error_ = "failure event";
      return false;
    }
    if (sim.time() >= end) {
      error_ = "timeout in step " + std::to_string(index_);
      return false;
    }
    if (advance(sim)) {
      ++index_;
      started_ = false;
      continue;
    }
    if (!error_.empty()) return false;
    sim.step();
    if (after_step && !after_step()) {
      stopped_ = true;
      error_ = "stopped by the caller in step " + std::to_string(index_);
      return false;
    }
  }
  return !sim.failed();
}

bool ScriptedMission::advance(Simulation& sim) {
  Vehicle& v = sim.vehicle();
  const ScriptStep& s = steps_[index_];
  const bool first = !started_;
  if (first) {
    started_ = true;
    step_start_s_ = sim.time();
  }
  const Vec3& p = v.pose().position;
  switch (s.kind) {
    case ScriptStep::Kind::kDrive: {
      const double dx = s.target.x() - p.x(), dy = s.target.y() - p.y();
      const double dist = std::hypot(dx, dy);
      const auto& g = v.profile().ground;
      if (dist < 0.15) {
        v.setWheelSpeeds({});
        return !v.ground().moving(0.01);
      }
      // Pure pursuit on ground truth: turn towards the goal, slow down when off heading.
      const double err = core::angleDiff(std::atan2(dy, dx), v.pose().yaw());
      const double w = std::clamp(2.0 * err, -g.max_yaw_rate, g.max_yaw_rate);
      const double speed = std::min(g.cruise_speed, 0.8 * dist);
      const double lin = std::abs(err) < 0.6 ? speed * std::cos(err) : 0.0;
      v.setWheelSpeeds(
          robot::unicycleToWheels(lin, w, g.track_width, 0.5 * v.profile().wheel_diameter));
      return false;
    }
    case ScriptStep::Kind::kMorph:
      if (first) {
        const MorphResult r = v.requestMorph(s.mode);
        if (r != MorphResult::kStarted && r != MorphResult::kAlreadyThere) {
          error_ = std::string("morph ") + morphResultName(r);
          return false;
        }
      }
      return v.morphState().configuration == s.mode;
    case ScriptStep::Kind::kArm:
      if (!v.arm()) error_ = "arm refused";
      return error_.empty();
    case ScriptStep::Kind::kTakeoff:
      if (first && !v.takeoff(s.value)) error_ = "takeoff refused";
      return v.air().phase() == FlightPhase::kFlying;
    case ScriptStep::Kind::kFly:
      if (first) v.setPositionTarget(s.target);
      // Settled: close to the target and slow, after the command latency.
      return sim.time() - step_start_s_ > sim.params().air.command_latency_s &&
             (p - s.target).norm() < 0.15 && v.velocity().norm() < 0.1;
    case ScriptStep::Kind::kLand:
      if (first && !v.land()) error_ = "land refused";
      return v.air().phase() == FlightPhase::kDisarmed;
    case ScriptStep::Kind::kWait:
      return sim.time() - step_start_s_ >= s.value;
  }
  return true;
}

std::vector<ScriptStep> castArenaScript() {
  using S = ScriptStep;
  return {S::drive(-3.3, -1.0),
          S::drive(-2.5, 2.0),  // wp1, around the crate
          S::morph(LocomotionMode::kAir),
          S::arm(),
          S::takeoff(1.5),
          S::fly({-2.5, 2.0, 1.5}),
          S::fly({1.5, 1.0, 1.5}),  // over the 1 m enclosure wall
          S::land(),                // wp2
          S::morph(LocomotionMode::kGround),
          S::drive(3.2, -1.0)};  // wp3
}

}  // namespace morphnav::sim
