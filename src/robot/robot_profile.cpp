#include "robot/robot_profile.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"

namespace morphnav::embedded {
std::string_view m4_profile_yaml();
}

namespace morphnav::robot {

using core::ConfigNode;
using core::Range;

double BoxSize::inscribedRadius() const {
  return 0.5 * std::min(length, width);
}
double BoxSize::circumscribedRadius() const {
  return 0.5 * std::hypot(length, width);
}
double BoxSize::boundingSphereRadius() const {
  return 0.5 * std::sqrt(length * length + width * width + height * height);
}

double Battery::capacityJ() const {
  return capacity_mah / 1000.0 * nominalVoltage() * core::kJoulesPerWattHour;
}

const BoxSize& RobotProfile::size(LocomotionMode mode) const {
  switch (mode) {
    case LocomotionMode::kGround:
      return ugv;
    case LocomotionMode::kAir:
      return uas;
    case LocomotionMode::kMip:
      return mip;
  }
  return ugv;
}

double RobotProfile::thrustToWeight() const {
  return rotor_motors * max_thrust_per_rotor_kgf * core::kGravity / weightN();
}

double RobotProfile::rotorDiskArea() const {
  const double r = 0.5 * power_inputs.rotor_diameter;
  return rotor_motors * core::kPi * r * r;
}

double RobotProfile::idealHoverPowerW() const {
  const double thrust = weightN();
  return std::pow(thrust, 1.5) / std::sqrt(2.0 * power_inputs.air_density * rotorDiskArea());
}

PowerFigures derivePowers(const RobotProfile& p) {
  const PowerModelInputs& in = p.power_inputs;
  PowerFigures f;
  f.hover_power_w = p.idealHoverPowerW() / (in.figure_of_merit * in.electrical_efficiency);
  f.drive_power_w =
      in.rolling_resistance * p.weightN() * p.ground.cruise_speed / in.drivetrain_efficiency +
      p.wheel_motors * in.wheel_motor_loss_w + p.joint_servos * in.joint_hold_power_w;
  f.morph_to_uas_j = p.joint_servos * in.servo_power_to_uas_w * in.morph_time_to_uas_s;
  f.morph_to_ugv_j = p.joint_servos * in.servo_power_to_ugv_w * in.morph_time_to_ugv_s;
  f.hover_source = f.drive_source = f.morph_to_uas_source = f.morph_to_ugv_source = "derived";
  return f;
}

namespace {

BoxSize readBox(const ConfigNode& node, const std::string& key) {
  const auto v = node.numbers(key, 3, Range::positive());
  return {v[0], v[1], v[2]};
}

void readRobot(const ConfigNode& n, RobotProfile& p) {
  // A profile must at least say which robot it is and what it weighs.
  p.name = n.string("name");
  p.mass = n.number("mass_kg", Range::positive());
  p.gravity = n.number("gravity_mps2", p.gravity, Range::positive());
  if (n.has("ugv_size_m")) p.ugv = readBox(n, "ugv_size_m");
  if (n.has("uas_size_m")) p.uas = readBox(n, "uas_size_m");
  if (n.has("mip_size_m")) p.mip = readBox(n, "mip_size_m");
  p.wheel_diameter = n.number("wheel_diameter_m", p.wheel_diameter, Range::positive());
  p.wheel_motors = static_cast<int>(n.integer("wheel_motors", p.wheel_motors, 2, 16));
  p.rotor_motors = static_cast<int>(n.integer("rotor_motors", p.rotor_motors, 1, 16));
  p.joint_servos = static_cast<int>(n.integer("joint_servos", p.joint_servos, 0, 64));
  p.max_thrust_per_rotor_kgf =
      n.number("max_thrust_per_rotor_kgf", p.max_thrust_per_rotor_kgf, Range::positive());
  if (p.thrustToWeight() <= 1.0) {
    n.fail("max_thrust_per_rotor_kgf",
           "total thrust must exceed the weight to fly (thrust/weight = " +
               std::to_string(p.thrustToWeight()) + ")");
  }
  n.finish();
}

void readGround(const ConfigNode& n, GroundLimits& g) {
  g.cruise_speed = n.number("cruise_speed_mps", g.cruise_speed, Range::positive());
  g.max_speed = n.number("max_speed_mps", g.max_speed, Range::positive());
  g.max_reverse_speed =
      n.number("max_reverse_speed_mps", g.max_reverse_speed, Range::nonNegative());
  g.max_yaw_rate = n.number("max_yaw_rate_rps", g.max_yaw_rate, Range::positive());
  g.max_accel = n.number("max_accel_mps2", g.max_accel, Range::positive());
  g.max_yaw_accel = n.number("max_yaw_accel_rps2", g.max_yaw_accel, Range::positive());
  g.track_width = n.number("track_width_m", g.track_width, Range::positive());
  if (g.cruise_speed > g.max_speed) {
    n.fail("cruise_speed_mps",
           "must not exceed max_speed_mps (" + std::to_string(g.max_speed) + ")");
  }
  n.finish();
}

void readAir(const ConfigNode& n, AirLimits& a) {
  a.cruise_speed = n.number("cruise_speed_mps", a.cruise_speed, Range::positive());
  a.max_speed = n.number("max_speed_mps", a.max_speed, Range::positive());
  a.climb_rate = n.number("climb_rate_mps", a.climb_rate, Range::positive());
  a.descent_rate = n.number("descent_rate_mps", a.descent_rate, Range::positive());
  a.max_accel = n.number("max_accel_mps2", a.max_accel, Range::positive());
  a.max_yaw_rate = n.number("max_yaw_rate_rps", a.max_yaw_rate, Range::positive());
  a.takeoff_altitude = n.number("takeoff_altitude_m", a.takeoff_altitude, Range::positive());
  a.max_altitude = n.number("max_altitude_m", a.max_altitude, Range::positive());
  if (a.cruise_speed > a.max_speed) {
    n.fail("cruise_speed_mps",
           "must not exceed max_speed_mps (" + std::to_string(a.max_speed) + ")");
  }
  if (a.takeoff_altitude > a.max_altitude) {
    n.fail("takeoff_altitude_m",
           "must not exceed max_altitude_m (" + std::to_string(a.max_altitude) + ")");
  }
  n.finish();
}

void readBattery(const ConfigNode& n, Battery& b) {
  b.cells = static_cast<int>(n.integer("cells", b.cells, 1, 24));
  b.capacity_mah = n.number("capacity_mah", b.capacity_mah, Range::positive());
  b.nominal_cell_voltage =
      n.number("nominal_cell_voltage_v", b.nominal_cell_voltage, Range::between(1.0, 5.0));
  b.usable_fraction = n.number("usable_fraction", b.usable_fraction, Range::unitInterval());
  b.reserve_fraction = n.number("reserve_fraction", b.reserve_fraction, Range::between(0.0, 1.0));
  if (b.reserve_fraction >= b.usable_fraction) {
    n.fail("reserve_fraction",
           "must be below usable_fraction (" + std::to_string(b.usable_fraction) + ")");
  }
  n.finish();
}

void readCamera(const ConfigNode& n, CameraProfile& c) {
  c.width = static_cast<int>(n.integer("width", c.width, 160, 848));
  c.height = static_cast<int>(n.integer("height", c.height, 120, 480));
  c.rate_hz = n.number("rate_hz", c.rate_hz, Range::between(0.1, 90.0));
  c.hfov_rad = n.number("hfov_rad", c.hfov_rad, Range::between(0.1, 3.0));
  c.vfov_rad = n.number("vfov_rad", c.vfov_rad, Range::between(0.1, 3.0));
  c.min_range_m = n.number("min_range_m", c.min_range_m, Range::positive());
  c.max_range_m = n.number("max_range_m", c.max_range_m, Range::positive());
  if (c.max_range_m <= c.min_range_m) {
    n.fail("max_range_m", "must exceed min_range_m (" + std::to_string(c.min_range_m) + ")");
  }
  c.depth_noise_coeff = n.number("depth_noise_coeff", c.depth_noise_coeff, Range::nonNegative());
  if (n.has("mount_offset_m")) {
    const auto v = n.numbers("mount_offset_m", 3, Range::between(-5.0, 5.0));
    c.mount_offset = core::Vec3(v[0], v[1], v[2]);
  }
  c.mount_pitch_rad = n.number("mount_pitch_rad", c.mount_pitch_rad, Range::between(-1.5, 1.5));
  n.finish();
}

// Reads the optional override `key`; returns true when it was given.
bool readOverride(const ConfigNode& n, const std::string& key, double& value) {
  if (!n.has(key)) return false;
  value = n.number(key, Range::nonNegative());
  return true;
}

void readEnergy(const ConfigNode& n, RobotProfile& p) {
  PowerModelInputs& in = p.power_inputs;
  double hover_override = 0, drive_override = 0, to_uas_override = 0, to_ugv_override = 0;
  bool has_hover = false, has_drive = false, has_to_uas = false, has_to_ugv = false;
  if (auto h = n.optionalChild("hover")) {
    in.rotor_diameter = h->number("rotor_diameter_m", in.rotor_diameter, Range::positive());
    in.figure_of_merit = h->number("figure_of_merit", in.figure_of_merit, Range::unitInterval());
    in.electrical_efficiency =
        h->number("electrical_efficiency", in.electrical_efficiency, Range::unitInterval());
    in.air_density = h->number("air_density_kgpm3", in.air_density, Range::positive());
    has_hover = readOverride(*h, "power_w", hover_override);
    h->finish();
  }
  if (auto d = n.optionalChild("drive")) {
    in.rolling_resistance =
        d->number("rolling_resistance", in.rolling_resistance, Range::between(0.0, 1.0));
    in.drivetrain_efficiency =
        d->number("drivetrain_efficiency", in.drivetrain_efficiency, Range::unitInterval());
    in.wheel_motor_loss_w =
        d->number("wheel_motor_loss_w", in.wheel_motor_loss_w, Range::nonNegative());
    in.joint_hold_power_w =
        d->number("joint_hold_power_w", in.joint_hold_power_w, Range::nonNegative());
    has_drive = readOverride(*d, "power_w", drive_override);
    d->finish();
  }
  if (auto m = n.optionalChild("morph")) {
    if (auto u = m->optionalChild("to_uas")) {
      in.servo_power_to_uas_w =
          u->number("servo_power_w", in.servo_power_to_uas_w, Range::nonNegative());
      in.morph_time_to_uas_s = u->number("time_s", in.morph_time_to_uas_s, Range::positive());
      has_to_uas = readOverride(*u, "energy_j", to_uas_override);
      u->finish();
    }
    if (auto g = m->optionalChild("to_ugv")) {
      in.servo_power_to_ugv_w =
          g->number("servo_power_w", in.servo_power_to_ugv_w, Range::nonNegative());
      in.morph_time_to_ugv_s = g->number("time_s", in.morph_time_to_ugv_s, Range::positive());
      has_to_ugv = readOverride(*g, "energy_j", to_ugv_override);
      g->finish();
    }
    m->finish();
  }
  n.finish();

  p.power = derivePowers(p);
  if (has_hover) p.power.hover_power_w = hover_override, p.power.hover_source = "override";
  if (has_drive) p.power.drive_power_w = drive_override, p.power.drive_source = "override";
  if (has_to_uas)
    p.power.morph_to_uas_j = to_uas_override, p.power.morph_to_uas_source = "override";
  if (has_to_ugv)
    p.power.morph_to_ugv_j = to_ugv_override, p.power.morph_to_ugv_source = "override";
}

}  // namespace

RobotProfile loadRobotProfile(const ConfigNode& root) {
  RobotProfile p;
  readRobot(root.child("robot"), p);
  if (auto n = root.optionalChild("ground")) readGround(*n, p.ground);
  if (auto n = root.optionalChild("air")) readAir(*n, p.air);
  if (auto n = root.optionalChild("battery")) readBattery(*n, p.battery);
  if (auto n = root.optionalChild("camera")) readCamera(*n, p.camera);
  if (auto n = root.optionalChild("energy")) {
    readEnergy(*n, p);
  } else {
    p.power = derivePowers(p);
  }
  root.finish();
  return p;
}

RobotProfile loadRobotProfileFile(const std::filesystem::path& path) {
  return loadRobotProfile(ConfigNode::loadFile(path));
}

std::string_view builtinM4ProfileYaml() {
  return embedded::m4_profile_yaml();
}

RobotProfile builtinM4Profile() {
  return loadRobotProfile(ConfigNode::loadString(builtinM4ProfileYaml(), "<builtin m4.yaml>"));
}

}  // namespace morphnav::robot
