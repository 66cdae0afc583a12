#pragma once
// Robot profile: geometry, limits, battery and the power figures of the energy model.
//
// The paper (Table I) gives mass, sizes, thrust, actuators and battery but no power figures.
// The default powers are therefore *derived* from physical parameters (see derivePowers() and
// config/m4.yaml), and every derived value can be overridden with a measured one.

#include <filesystem>
#include <string>
#include <string_view>

#include "core/config.hpp"
#include "core/geometry.hpp"
#include "robot/locomotion_mode.hpp"

namespace morphnav::robot {

/// Outer box of a configuration: length (x, forward) x width (y) x height (z), metres.
struct BoxSize {
  double length = 0.0;
  double width = 0.0;
  double height = 0.0;
  /// Radius of the circle inscribed in the footprint (costmap_2d's inscribed radius).
  double inscribedRadius() const;
  /// Radius of the circle circumscribing the footprint.
  double circumscribedRadius() const;
  /// Radius of the sphere enclosing the box (air clearance).
  double boundingSphereRadius() const;
};

struct GroundLimits {
  double cruise_speed = 0.4;       ///< v_g used by the energy model, m/s
  double max_speed = 0.5;          ///< m/s
  double max_reverse_speed = 0.2;  ///< m/s
  double max_yaw_rate = 1.0;       ///< rad/s
  double max_accel = 0.5;          ///< m/s^2
  double max_yaw_accel = 2.0;      ///< rad/s^2
  double track_width = 0.30;       ///< lateral distance between left and right wheels, m
};

struct AirLimits {
  double cruise_speed = 1.0;      ///< v_f used by the energy model, m/s
  double max_speed = 2.0;         ///< horizontal, m/s
  double climb_rate = 0.75;       ///< m/s
  double descent_rate = 0.5;      ///< m/s
  double max_accel = 1.5;         ///< m/s^2
  double max_yaw_rate = 1.0;      ///< rad/s
  double takeoff_altitude = 1.5;  ///< fixed flight height of the paper's experiment, m above ground
  double max_altitude = 3.5;      ///< m above ground
};

struct Battery {
  int cells = 6;
  double capacity_mah = 4000.0;
  double nominal_cell_voltage = 3.7;  ///< LiPo nominal
  double usable_fraction = 0.8;       ///< fraction of capacity usable without damage
  double reserve_fraction = 0.2;      ///< state of charge below which no take-off is allowed
  double nominalVoltage() const { return cells * nominal_cell_voltage; }
  /// capacity * nominal voltage, J (6S 4000 mAh: 88.8 Wh = 319.68 kJ).
  double capacityJ() const;
  double usableJ() const { return capacityJ() * usable_fraction; }
};

/// The RGB-D camera (Intel RealSense D455 on the M4): what the simulator renders and what SLAM
/// assumes. Pinhole with the principal point at the image centre; depth is z in metres.
struct CameraProfile {
  int width = 640;  ///< pixels (D455 depth modes: 160x120 .. 848x480)
  int height = 480;
  double rate_hz = 15.0;
  double hfov_rad = 1.5184;  ///< 87 deg (D455 depth FOV)
  double vfov_rad = 1.0123;  ///< 58 deg
  double min_range_m = 0.4;
  double max_range_m = 6.0;
  double depth_noise_coeff = 0.002;  ///< sigma(z) = coeff * z^2, 1/m (3.2 cm at 4 m)
  core::Vec3 mount_offset = core::Vec3(0.35, 0.0, 0.25);  ///< optical centre in body FLU, m
  double mount_pitch_rad = 0.0;                           ///< positive looks down
};

/// Physical parameters from which the default powers are derived.
struct PowerModelInputs {
  // Hover (momentum theory): P = T^1.5 / sqrt(2 rho A) / (FM * eta_electrical).
  double rotor_diameter = 0.24;  ///< propeller inside the 0.25 m shroud (= wheel), m
  double figure_of_merit = 0.7;
  double electrical_efficiency = 0.85;  ///< ESC + motor
  double air_density = 1.225;           ///< kg/m^3
  // Driving: P = C_rr m g v_g / eta_drive + wheel-motor losses + servo holding power.
  double rolling_resistance = 0.05;  ///< effective C_rr incl. skid-steer scrub indoors
  double drivetrain_efficiency = 0.6;
  double wheel_motor_loss_w = 4.0;  ///< per motor, no-load losses at cruise
  double joint_hold_power_w = 0.5;  ///< per servo, holding the UGV posture
  // Morphing: all servos moving at servo power for the morph time.
  double servo_power_to_uas_w = 8.0;  ///< per servo
  double servo_power_to_ugv_w = 6.0;  ///< per servo (gravity helps folding down)
  double morph_time_to_uas_s = 3.0;
  double morph_time_to_ugv_s = 3.0;
};

/// Powers and energies the planners and the executive use.
struct PowerFigures {
  double hover_power_w = 0.0;   ///< P_f
  double drive_power_w = 0.0;   ///< P_m (incl. joint holding power)
  double morph_to_uas_j = 0.0;  ///< C_t UGV -> UAS
  double morph_to_ugv_j = 0.0;  ///< C_t UAS -> UGV
  // Where each came from: "derived" or "override".
  std::string hover_source, drive_source, morph_to_uas_source, morph_to_ugv_source;
};

struct RobotProfile {
  std::string name = "m4";
  double mass = 6.0;  ///< kg
  double gravity = 9.80665;
  BoxSize ugv{0.70, 0.35, 0.35};
  BoxSize uas{0.70, 0.70, 0.30};
  BoxSize mip{1.00, 0.50, 0.30};
  double wheel_diameter = 0.25;
  int wheel_motors = 4;
  int rotor_motors = 4;
  int joint_servos = 8;
  double max_thrust_per_rotor_kgf = 2.2;
  GroundLimits ground;
  AirLimits air;
  Battery battery;
  PowerModelInputs power_inputs;
  PowerFigures power;
  CameraProfile camera;

  const BoxSize& size(LocomotionMode mode) const;
  double weightN() const { return mass * gravity; }
  double thrustToWeight() const;
  double rotorDiskArea() const;  ///< total of all rotors, m^2
  /// Ideal induced hover power from momentum theory (before FM and efficiency), W.
  double idealHoverPowerW() const;
};

/// Derives the default powers from `p.power_inputs` (see PowerModelInputs), filling p.power.
PowerFigures derivePowers(const RobotProfile& p);

/// Loads a profile from YAML (see config/m4.yaml for every key). Throws core::ConfigError.
RobotProfile loadRobotProfile(const core::ConfigNode& root);
RobotProfile loadRobotProfileFile(const std::filesystem::path& path);
/// The built-in M4 profile (config/m4.yaml compiled into the binary).
RobotProfile builtinM4Profile();
std::string_view builtinM4ProfileYaml();

}  // namespace morphnav::robot
