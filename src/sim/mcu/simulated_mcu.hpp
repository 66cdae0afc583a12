#pragma once
// The simulated wheel/joint MCU: the real firmware core (drivers/mcu/firmware) running on the
// host, its McuHardware implemented on a SimBaseHardware (the simulated robot) and its serial
// line on a ByteStream (the master side of a PtyPair, so the host driver reads a real tty).
// update() moves bytes and runs the firmware loop once; the caller steps the physics.

#include <cstdint>

#include "core/clock.hpp"
#include "drivers/mcu/firmware/mcu_core.hpp"
#include "drivers/transport/byte_stream.hpp"
#include "robot/robot_profile.hpp"
#include "sim/mcu/sim_base_hardware.hpp"

namespace morphnav::sim::mcu {

/// McuHardware over a SimBaseHardware: SI <-> the wire's fixed point, time from a core::Clock.
class SimMcuHardware final : public drivers::mcu::McuHardware {
 public:
  SimMcuHardware(SimBaseHardware& base, const core::Clock& clock, drivers::ByteStream& serial);

  std::uint32_t millis() override;
  void setWheelSpeed(int wheel, std::int16_t mrad_s) override;
  std::int32_t encoderCount(int wheel) override;
  void setJointTarget(int joint, std::int16_t angle) override;
  std::int16_t jointAngle(int joint) override;
  std::uint16_t batteryMillivolts() override;
  std::int16_t batteryCurrent() override;
  std::uint8_t hardwareFaults() override { return 0; }
  std::size_t serialWrite(const std::uint8_t* data, std::size_t n) override;

  std::uint64_t bytesTx() const { return bytes_tx_; }

 private:
  SimBaseHardware& base_;
  const core::Clock& clock_;
  drivers::ByteStream& serial_;
  robot::WheelSpeeds wheel_cmd_{};  // the sim takes all four at once
  std::uint64_t bytes_tx_ = 0;
};

/// The firmware configuration of the robot: the morph sequencer ramps the joints over the
/// profile's morph times (so a morph draws what the energy model's C_t assumes).
drivers::mcu::McuConfig firmwareConfigFor(const robot::RobotProfile& profile);

class SimulatedMcu {
 public:
  SimulatedMcu(SimBaseHardware& base, const core::Clock& clock, drivers::ByteStream& serial,
               const drivers::mcu::McuConfig& config = drivers::mcu::McuConfig{});

  /// Reads what the host sent, feeds the firmware, runs its loop once (watchdog, morph, status).
  void update();

  const drivers::mcu::McuCore& firmware() const { return core_; }
  std::uint64_t bytesRx() const { return bytes_rx_; }
  std::uint64_t bytesTx() const { return hw_.bytesTx(); }

 private:
  SimMcuHardware hw_;
  drivers::mcu::McuCore core_;
  drivers::ByteStream& serial_;
  std::uint64_t bytes_rx_ = 0;
};

}  // namespace morphnav::sim::mcu
