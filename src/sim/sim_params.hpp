#pragma once
// Simulator parameters. Vehicle limits, masses, sizes and power inputs come from the
// robot::RobotProfile; what is here is what the profile does not say (noise, controller gains,
// latency, sensor models). Defaults and their reasons are listed in src/sim/README.md.

#include <cstdint>

#include "core/config.hpp"
#include "core/geometry.hpp"
#include "robot/robot_profile.hpp"

namespace morphnav::sim {

struct GroundSimParams {
  /// Longitudinal / yaw slip: the body moves by the wheel motion times (1 - |s|), s ~ N(0, sigma)
  /// as a first-order Gauss-Markov process, |s| clamped to max_slip.
  double slip_sigma = 0.03;
  double yaw_slip_sigma = 0.06;
  double slip_time_constant_s = 0.5;
  double max_slip = 0.3;
  /// Skid-steer ICR expansion: omega = r (w_R - w_L) / (track * factor). 1 = ideal kinematics.
  double track_scrub_factor = 1.0;
  int encoder_counts_per_rev = 4096;
  /// Collision box bottom sits this far above the contact surface (the wheels touch it).
  double contact_margin_m = 0.03;
  /// A surface drop under the body larger than this is a fall (drove off an edge).
  double max_step_drop_m = 0.05;
};

struct AirSimParams {
  double command_latency_s = 1.0;          ///< command-to-motion delay (the paper measured ~1 s)
  double feedback_delay_s = 0.3;           ///< age of the position/yaw estimate the controller uses
  double velocity_delay_s = 0.1;           ///< age of the velocity estimate (IMU-propagated EKF)
  double pos_p_xy = 1.0;                   ///< ArduCopter PSC_POSXY_P
  double pos_p_z = 1.0;                    ///< PSC_POSZ_P
  double vel_p_xy = 2.0;                   ///< PSC_VELXY_P
  double vel_i_xy = 0.5;                   ///< PSC_VELXY_I
  double vel_p_z = 3.0;                    ///< PSC_VELZ_P (velocity -> acceleration)
  double max_jerk = 5.0;                   ///< m/s^3, PSC_JERK_XY
  double max_accel_z = 2.5;                ///< m/s^2 (PILOT_ACCEL_Z)
  double attitude_time_constant_s = 0.15;  ///< first-order lag of the lean angle (ATC_INPUT_TC)
  double thrust_time_constant_s = 0.08;
  double yaw_p = 2.0;          ///< rad/s per rad
  double yaw_accel_max = 3.0;  ///< rad/s^2
  double yaw_time_constant_s = 0.2;
  double max_lean_rad = 0.5236;   ///< 30 deg (ANGLE_MAX 3000)
  double land_speed_mps = 0.3;    ///< final descent (LAND_SPEED)
  double guided_timeout_s = 3.0;  ///< GUID_TIMEOUT: a moving target stops this long after the last
  double land_slow_height_m = 1.0;      ///< below this height above the surface, land_speed
  double land_detect_s = 0.5;           ///< on the surface and still for this long -> landed
  double hard_landing_speed_mps = 1.5;  ///< touchdown faster than this is an event
  double drag_coefficient = 0.12;       ///< 0.5 rho Cd A, kg/m
  double armed_idle_power_w = 20.0;     ///< props spinning at idle on the ground
  // Wind (off by default): mean + Ornstein-Uhlenbeck gusts per axis.
  bool wind_enabled = false;
  core::Vec3 wind_mean_mps = core::Vec3::Zero();
  double gust_sigma_mps = 0.5;
  double gust_time_constant_s = 2.0;
};

struct JointSimParams {
  double servo_rate_limit_rps = 1.5;       ///< max joint speed, rad/s
  double servo_move_threshold_rps = 1e-3;  ///< slower than this counts as holding (power)
};

struct BatterySimParams {
  double internal_resistance_per_cell_ohm = 0.006;
  double initial_soc = 1.0;
  double avionics_power_w = 0.0;  ///< Jetson + FC base load; 0 keeps measured ~ model terms
};

struct ImuParams {
  double rate_hz = 200.0;
  double accel_noise_density = 1.5e-3;     ///< m/s^2/sqrt(Hz) (BMI055 ~150 ug/sqrt(Hz))
  double gyro_noise_density = 2.4e-4;      ///< rad/s/sqrt(Hz) (0.014 deg/s/sqrt(Hz))
  double accel_bias_walk = 1e-4;           ///< m/s^2/sqrt(s)
  double gyro_bias_walk = 1e-5;            ///< rad/s/sqrt(s)
  double accel_bias_initial_sigma = 0.05;  ///< m/s^2, turn-on bias
  double gyro_bias_initial_sigma = 2e-3;   ///< rad/s
  /// IMU position in the body frame (at the camera, as the D455's IMU).
  core::Vec3 mount_offset = core::Vec3(0.35, 0.0, 0.25);
};

/// Geometry defaults to the hand-built SimParams{} of unit tests (320x240, cheap); a simulation of
/// a robot takes resolution, rate, FOV, range, noise and mount from its profile's `camera:`
/// block instead (simParamsForProfile(), Simulation::fromScenario(scenario)).
struct CameraParams {
  bool enabled = false;  ///< render frames at rate_hz during step(); off: on demand only
  int width = 320;
  int height = 240;
  double rate_hz = 15.0;
  double hfov_rad = 1.5184;  ///< 87 deg
  double vfov_rad = 1.0123;  ///< 58 deg
  double min_range_m = 0.4;
  double max_range_m = 6.0;
  double depth_noise_coeff = 0.002;  ///< sigma(z) = coeff * z^2 (1/m); 3.2 cm at 4 m
  bool noise = true;
  int threads = 0;                                        ///< 0: hardware concurrency
  core::Vec3 mount_offset = core::Vec3(0.35, 0.0, 0.25);  ///< FLU, front of the body
  double mount_pitch_rad = 0.0;                           ///< positive looks down
};

struct SimParams {
  double step_s = 0.005;  ///< 200 Hz: the IMU rate, and stable for every sub-model
  std::uint64_t seed = 1;
  bool real_time = false;         ///< pace to the wall clock (through a core::RealClock)
  double real_time_factor = 1.0;  ///< when paced: sim seconds per wall second
  double log_rate_hz = 50.0;      ///< trajectory log rows
  GroundSimParams ground;
  AirSimParams air;
  JointSimParams joints;
  BatterySimParams battery;
  ImuParams imu;
  CameraParams camera;
};

/// The profile's camera geometry (resolution, rate, FOV, range, depth noise, mount) on top of
/// `base`, whose simulator-only settings (enabled, noise, threads) are kept.
CameraParams cameraParamsFromProfile(const robot::CameraProfile& camera, CameraParams base = {});

/// SimParams{} with the camera of `profile`: what a simulation of that robot renders. Pass it
/// as loadSimParams()'s defaults so that a `sim: camera:` block overrides single keys.
SimParams simParamsForProfile(const robot::RobotProfile& profile);

/// Reads a `sim:` block (keys and defaults: src/sim/README.md); absent keys keep `defaults`.
/// Throws core::ConfigError for unknown keys, wrong types and out-of-range values.
SimParams loadSimParams(const core::ConfigNode& node, SimParams defaults = {});

}  // namespace morphnav::sim
