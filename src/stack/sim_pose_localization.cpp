#include "stack/sim_pose_localization.hpp"

#include "sim/rng.hpp"

namespace morphnav::stack {

SimPoseLocalization::SimPoseLocalization(const sim::Simulation& sim, double sigma_m,
                                         std::uint64_t seed, double rate_hz)
    : sim_(sim), sigma_(sigma_m), seed_(seed), period_(1.0 / rate_hz) {}

void SimPoseLocalization::update() {
  const double t = sim_.time();
  if (t + 1e-9 < next_s_) return;
  next_s_ = t + period_;
  robot::PoseEstimate e;
  e.stamp_s = t;
  e.pose = sim_.groundTruthPose();
  e.velocity = sim_.vehicle().velocity();
  if (sigma_ > 0.0) {
    for (int axis = 0; axis < 3; ++axis) {
      const double n = sim::gaussianFromHashes(sim::hashOf(seed_, count_, axis, 1),
                                               sim::hashOf(seed_, count_, axis, 2));
      e.pose.position[axis] += sigma_ * n;
    }
    e.position_sigma = sigma_;
  }
  ++count_;
  latest_ = e;
}

void FaultyLocalization::update() {
  inner_.update();
  const double t = clock_.now();
  if (faults_.drop_after_s && t >= *faults_.drop_after_s) return;  // keep the stale one
  latest_ = inner_.latest();
  if (latest_ && faults_.jump_at_s && t >= *faults_.jump_at_s)
    latest_->pose.position.x() += faults_.jump_m;
  if (latest_ && faults_.reset_at_s && t >= *faults_.reset_at_s) {
    latest_->pose.position.x() += faults_.reset_m;
    ++latest_->reset_counter;
  }
}

}  // namespace morphnav::stack
