#pragma once
// Hardware abstraction of the wheel/joint MCU. The Arduino Due sketch implements it on the
// motor drivers, encoders, servos and ADC; the simulator implements it on simulated wheels and
// joints (sim/mcu). Units are the wire's fixed point, so the firmware needs no floating point.
// Every call must return at once (no blocking, no allocation).

#include <stddef.h>
#include <stdint.h>

namespace morphnav::drivers::mcu {

class McuHardware {
 public:
  /// Milliseconds since boot; wraps after 49 days (the firmware uses unsigned differences).
  virtual uint32_t millis() = 0;
  /// Wheel velocity set-point, mrad/s; positive drives the robot forward.
  virtual void setWheelSpeed(int wheel, int16_t mrad_s) = 0;
  /// Cumulative encoder count (wraps), positive forward.
  virtual int32_t encoderCount(int wheel) = 0;
  /// Joint servo target, 0.1 mrad; the servo moves there at its own rate.
  virtual void setJointTarget(int joint, int16_t angle) = 0;
  /// Measured joint angle, 0.1 mrad.
  virtual int16_t jointAngle(int joint) = 0;
  virtual uint16_t batteryMillivolts() = 0;
  /// Battery current, 10 mA units, positive = discharging.
  virtual int16_t batteryCurrent() = 0;
  /// Hardware fault bits (motor driver, servo, brown-out...), reported in the status high byte.
  virtual uint8_t hardwareFaults() = 0;
  /// Queues bytes on the serial line; returns how many were accepted.
  virtual size_t serialWrite(const uint8_t* data, size_t n) = 0;

 protected:
  // Not virtual: the firmware never deletes through this interface, and a virtual destructor
  // would pull in operator delete (forbidden by the no-allocation link check).
  ~McuHardware() = default;
};

}  // namespace morphnav::drivers::mcu
