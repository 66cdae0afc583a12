#pragma once
// Shared helpers for the simulator tests: small worlds and a simulation that starts in UAS.

#include <vector>

#include "robot/robot_profile.hpp"
#include "sim/simulation.hpp"
#include "world/world.hpp"

namespace morphnav::sim::test_util {

inline world::World flatWorld(std::vector<world::Solid> solids = {}) {
  core::Aabb bounds{core::Vec3(-50, -50, -1), core::Vec3(50, 50, 30)};
  return world::World(bounds, 0.0, std::move(solids));
}

/// Morphs to UAS (waiting for completion), returns false when that failed.
inline bool morphToAir(Simulation& sim) {
  if (sim.vehicle().requestMorph(robot::LocomotionMode::kAir) != MorphResult::kStarted)
    return false;
  return sim.runUntil([&] { return !sim.vehicle().morphState().morphing; }, 10.0);
}

/// Noise-free parameters (analytic tests).
inline SimParams quietParams() {
  SimParams p;
  p.ground.slip_sigma = p.ground.yaw_slip_sigma = 0.0;
  p.imu.accel_noise_density = p.imu.gyro_noise_density = 0.0;
  p.imu.accel_bias_walk = p.imu.gyro_bias_walk = 0.0;
  p.imu.accel_bias_initial_sigma = p.imu.gyro_bias_initial_sigma = 0.0;
  p.camera.noise = false;
  return p;
}

}  // namespace morphnav::sim::test_util
