#include "sim/sim_params.hpp"

#include <cmath>
#include <limits>

namespace morphnav::sim {

using core::ConfigNode;
using core::Range;

namespace {

// Reads `key` into `value` when present (keeps the default otherwise).
void num(const ConfigNode& n, const std::string& key, double& value, Range range) {
  value = n.number(key, value, range);
}

core::Vec3 vec3(const ConfigNode& n, const std::string& key, const core::Vec3& fallback) {
  if (!n.has(key)) return fallback;
  const auto v = n.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

void readGround(const ConfigNode& n, GroundSimParams& g) {
  num(n, "slip_sigma", g.slip_sigma, Range::between(0.0, 0.5));
  num(n, "yaw_slip_sigma", g.yaw_slip_sigma, Range::between(0.0, 0.5));
  num(n, "slip_time_constant_s", g.slip_time_constant_s, Range::positive());
  num(n, "max_slip", g.max_slip, Range::between(0.0, 0.9));
  num(n, "track_scrub_factor", g.track_scrub_factor, Range::between(1.0, 5.0));
  g.encoder_counts_per_rev =
      static_cast<int>(n.integer("encoder_counts_per_rev", g.encoder_counts_per_rev, 1, 1 << 20));
  num(n, "contact_margin_m", g.contact_margin_m, Range::between(0.0, 0.2));
  num(n, "max_step_drop_m", g.max_step_drop_m, Range::positive());
  n.finish();
}

void readAir(const ConfigNode& n, AirSimParams& a) {
  num(n, "command_latency_s", a.command_latency_s, Range::between(0.0, 5.0));
  num(n, "feedback_delay_s", a.feedback_delay_s, Range::between(0.0, 2.0));
  num(n, "velocity_delay_s", a.velocity_delay_s, Range::between(0.0, 2.0));
  num(n, "pos_p_xy", a.pos_p_xy, Range::positive());
  num(n, "pos_p_z", a.pos_p_z, Range::positive());
  num(n, "vel_p_xy", a.vel_p_xy, Range::positive());
  num(n, "vel_i_xy", a.vel_i_xy, Range::nonNegative());
  num(n, "vel_p_z", a.vel_p_z, Range::positive());
  num(n, "max_jerk_mps3", a.max_jerk, Range::positive());
  num(n, "max_accel_z_mps2", a.max_accel_z, Range::positive());
  num(n, "attitude_time_constant_s", a.attitude_time_constant_s, Range::positive());
  num(n, "thrust_time_constant_s", a.thrust_time_constant_s, Range::positive());
  num(n, "yaw_p", a.yaw_p, Range::positive());
  num(n, "yaw_accel_max_rps2", a.yaw_accel_max, Range::positive());
  num(n, "yaw_time_constant_s", a.yaw_time_constant_s, Range::positive());
  num(n, "max_lean_rad", a.max_lean_rad, Range::between(0.05, 1.2));
  num(n, "land_speed_mps", a.land_speed_mps, Range::positive());
  num(n, "land_slow_height_m", a.land_slow_height_m, Range::nonNegative());
  num(n, "guided_timeout_s", a.guided_timeout_s, Range::positive());
  num(n, "land_detect_s", a.land_detect_s, Range::positive());
  num(n, "hard_landing_speed_mps", a.hard_landing_speed_mps, Range::positive());
  num(n, "drag_coefficient_kgpm", a.drag_coefficient, Range::nonNegative());
  num(n, "armed_idle_power_w", a.armed_idle_power_w, Range::nonNegative());
  if (auto w = n.optionalChild("wind")) {
    a.wind_enabled = w->boolean("enabled", a.wind_enabled);
    a.wind_mean_mps = vec3(*w, "mean_mps", a.wind_mean_mps);
    num(*w, "gust_sigma_mps", a.gust_sigma_mps, Range::nonNegative());
    num(*w, "gust_time_constant_s", a.gust_time_constant_s, Range::positive());
    w->finish();
  }
  n.finish();
}

void readImu(const ConfigNode& n, ImuParams& i) {
  num(n, "rate_hz", i.rate_hz, Range::between(1.0, 2000.0));
  num(n, "accel_noise_density", i.accel_noise_density, Range::nonNegative());
  num(n, "gyro_noise_density", i.gyro_noise_density, Range::nonNegative());
  num(n, "accel_bias_walk", i.accel_bias_walk, Range::nonNegative());
  num(n, "gyro_bias_walk", i.gyro_bias_walk, Range::nonNegative());
  num(n, "accel_bias_initial_sigma", i.accel_bias_initial_sigma, Range::nonNegative());
  num(n, "gyro_bias_initial_sigma", i.gyro_bias_initial_sigma, Range::nonNegative());
  i.mount_offset = vec3(n, "mount_offset_m", i.mount_offset);
  n.finish();
}

void readCamera(const ConfigNode& n, CameraParams& c) {
  c.enabled = n.boolean("enabled", c.enabled);
  c.width = static_cast<int>(n.integer("width", c.width, 160, 848));
  c.height = static_cast<int>(n.integer("height", c.height, 120, 480));
  num(n, "rate_hz", c.rate_hz, Range::between(0.1, 90.0));
  num(n, "hfov_rad", c.hfov_rad, Range::between(0.1, 3.0));
  num(n, "vfov_rad", c.vfov_rad, Range::between(0.1, 3.0));
  num(n, "min_range_m", c.min_range_m, Range::positive());
  num(n, "max_range_m", c.max_range_m, Range::positive());
  if (c.max_range_m <= c.min_range_m) n.fail("max_range_m", "must exceed min_range_m");
  num(n, "depth_noise_coeff", c.depth_noise_coeff, Range::nonNegative());
  c.noise = n.boolean("noise", c.noise);
  c.threads = static_cast<int>(n.integer("threads", c.threads, 0, 256));
  c.mount_offset = vec3(n, "mount_offset_m", c.mount_offset);
  num(n, "mount_pitch_rad", c.mount_pitch_rad, Range::between(-1.5, 1.5));
  n.finish();
}

}  // namespace

CameraParams cameraParamsFromProfile(const robot::CameraProfile& c, CameraParams base) {
  base.width = c.width;
  base.height = c.height;
  base.rate_hz = c.rate_hz;
  base.hfov_rad = c.hfov_rad;
  base.vfov_rad = c.vfov_rad;
  base.min_range_m = c.min_range_m;
  base.max_range_m = c.max_range_m;
  base.depth_noise_coeff = c.depth_noise_coeff;
  base.mount_offset = c.mount_offset;
  base.mount_pitch_rad = c.mount_pitch_rad;
  return base;
}

SimParams simParamsForProfile(const robot::RobotProfile& profile) {
  SimParams p;
  p.camera = cameraParamsFromProfile(profile.camera, p.camera);
  return p;
}

SimParams loadSimParams(const ConfigNode& n, SimParams p) {
  num(n, "step_s", p.step_s, Range::between(1e-4, 0.05));
  p.seed = static_cast<std::uint64_t>(n.integer("seed", static_cast<std::int64_t>(p.seed), 0,
                                                std::numeric_limits<std::int64_t>::max()));
  p.real_time = n.boolean("real_time", p.real_time);
  num(n, "real_time_factor", p.real_time_factor, Range::positive());
  num(n, "log_rate_hz", p.log_rate_hz, Range::positive());
  if (auto c = n.optionalChild("ground")) readGround(*c, p.ground);
  if (auto c = n.optionalChild("air")) readAir(*c, p.air);
  if (auto c = n.optionalChild("joints")) {
    num(*c, "servo_rate_limit_rps", p.joints.servo_rate_limit_rps, Range::positive());
    c->finish();
  }
  if (auto c = n.optionalChild("battery")) {
    num(*c, "internal_resistance_per_cell_ohm", p.battery.internal_resistance_per_cell_ohm,
        Range::between(0.0, 1.0));
    num(*c, "initial_soc", p.battery.initial_soc, Range::between(0.0, 1.0));
    num(*c, "avionics_power_w", p.battery.avionics_power_w, Range::nonNegative());
    c->finish();
  }
  if (auto c = n.optionalChild("imu")) readImu(*c, p.imu);
  if (auto c = n.optionalChild("camera")) readCamera(*c, p.camera);
  n.finish();
  return p;
}

}  // namespace morphnav::sim
