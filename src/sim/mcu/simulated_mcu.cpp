#include "sim/mcu/simulated_mcu.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "drivers/mcu/scaling.hpp"

namespace morphnav::sim::mcu {

namespace fw = drivers::mcu;

SimMcuHardware::SimMcuHardware(SimBaseHardware& base, const core::Clock& clock,
                               drivers::ByteStream& serial)
    : base_(base), clock_(clock), serial_(serial) {}

std::uint32_t SimMcuHardware::millis() {
  return static_cast<std::uint32_t>(clock_.nowNs() / 1'000'000);  // wraps like the Due's millis()
}

void SimMcuHardware::setWheelSpeed(int wheel, std::int16_t mrad_s) {
  if (wheel < 0 || wheel >= robot::kWheelCount) return;
  wheel_cmd_[wheel] = mrad_s * fw::kWheelSpeedScale;
  base_.setWheelSpeeds(wheel_cmd_);
}

std::int32_t SimMcuHardware::encoderCount(int wheel) {
  if (wheel < 0 || wheel >= robot::kWheelCount) return 0;
  // A 32-bit hardware counter wraps; so does this (two's complement truncation).
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(base_.encoderCounts()[wheel]));
}

void SimMcuHardware::setJointTarget(int joint, std::int16_t angle) {
  if (joint < 0 || joint >= robot::kJointCount) return;
  base_.setJointTarget(joint, angle * fw::kJointAngleScale);
}

std::int16_t SimMcuHardware::jointAngle(int joint) {
  if (joint < 0 || joint >= robot::kJointCount) return 0;
  return fw::toFixed16(base_.jointAngles()[joint], fw::kJointAngleScale);
}

std::uint16_t SimMcuHardware::batteryMillivolts() {
  const double mv = std::round(base_.batteryVoltage() / fw::kVoltageScale);
  return static_cast<std::uint16_t>(std::isfinite(mv) ? std::clamp(mv, 0.0, 65535.0) : 0.0);
}

std::int16_t SimMcuHardware::batteryCurrent() {
  return fw::toFixed16(base_.batteryCurrent(), fw::kCurrentScale);
}

std::size_t SimMcuHardware::serialWrite(const std::uint8_t* data, std::size_t n) {
  const std::size_t written = serial_.write({data, n});
  bytes_tx_ += written;
  return written;
}

SimulatedMcu::SimulatedMcu(SimBaseHardware& base, const core::Clock& clock,
                           drivers::ByteStream& serial, const fw::McuConfig& config)
    : hw_(base, clock, serial), core_(hw_, config), serial_(serial) {
  core_.begin();
}

void SimulatedMcu::update() {
  std::array<std::uint8_t, 512> buf;
  for (int round = 0; round < 64; ++round) {
    const std::size_t n = serial_.read(buf);
    if (n == 0) break;
    bytes_rx_ += n;
    core_.receive(buf.data(), n);
  }
  core_.tick();
}

fw::McuConfig firmwareConfigFor(const robot::RobotProfile& profile) {
  fw::McuConfig c;
  const auto ms = [](double s) { return static_cast<std::uint32_t>(std::lround(s * 1000.0)); };
  c.morph_time_ms[static_cast<int>(fw::Configuration::kUgv)] =
      ms(profile.power_inputs.morph_time_to_ugv_s);
  c.morph_time_ms[static_cast<int>(fw::Configuration::kUas)] =
      ms(profile.power_inputs.morph_time_to_uas_s);
  return c;
}

}  // namespace morphnav::sim::mcu
