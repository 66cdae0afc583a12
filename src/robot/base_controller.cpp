#include "robot/base_controller.hpp"

namespace morphnav::robot {

WheelSpeeds unicycleToWheels(double v, double omega, double track_width, double wheel_radius) {
  const double left = (v - 0.5 * omega * track_width) / wheel_radius;
  const double right = (v + 0.5 * omega * track_width) / wheel_radius;
  return {left, right, left, right};
}

}  // namespace morphnav::robot
