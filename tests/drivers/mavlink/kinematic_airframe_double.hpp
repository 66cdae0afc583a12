#pragma once
// TEST DOUBLE, not the simulator: a kinematic airframe that moves straight to its target at a
// fixed speed. Used where a test needs exact, fast motion; the guided-sequence test also flies
// the real simulator (sim::Vehicle through sim::fc::VehicleAirframe).

#include <algorithm>

#include "sim/fc/airframe.hpp"

namespace morphnav::testing {

class KinematicAirframeDouble final : public sim::fc::Airframe {
 public:
  bool uas = true;
  double speed = 1.0;  // m/s

  sim::fc::AirframeState state() const override { return s_; }
  bool uasConfiguration() const override { return uas; }
  bool armMotors() override {
    if (!s_.landed) return false;
    s_.armed = true;
    return true;
  }
  bool disarmMotors() override {
    s_.armed = false;
    return true;
  }
  bool takeoff(double altitude_m) override {
    if (!s_.armed || !s_.landed) return false;
    target_ = s_.position + core::Vec3(0, 0, altitude_m);
    s_.landed = false;
    return true;
  }
  bool land() override {
    if (s_.landed) return false;
    target_ = {s_.position.x(), s_.position.y(), 0.0};
    return true;
  }
  void setPositionTarget(const core::Vec3& p, std::optional<double>) override { target_ = p; }
  sim::fc::AirframeBattery battery() const override { return {24.0, 2.0, 10.0, 87}; }

  void step(double dt) {
    if (!s_.armed || s_.landed) {
      s_.velocity.setZero();
      return;
    }
    const core::Vec3 d = target_ - s_.position;
    const double n = d.norm();
    const double k = std::min(n, speed * dt);
    s_.velocity = n > 1e-9 ? core::Vec3(d / n * speed) : core::Vec3::Zero();
    if (n > 1e-9) s_.position += d / n * k;
    if (s_.position.z() <= 1e-6 && target_.z() <= 0.0) {
      s_.position.z() = 0.0;
      s_.landed = true;
    }
  }

 private:
  sim::fc::AirframeState s_;
  core::Vec3 target_ = core::Vec3::Zero();
};

}  // namespace morphnav::testing
