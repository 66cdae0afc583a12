#pragma once
// Typed MAVLink messages (common.xml / minimal.xml). Each struct lists its fields once, in XML
// order, in describe(); field_layout.hpp derives wire order, lengths and CRC_EXTRA from it.
// Field names are the XML names because CRC_EXTRA hashes them.

#include <array>
#include <cstdint>

namespace morphnav::drivers::mavlink {

using Cov21 = std::array<float, 21>;

struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr const char* kName = "HEARTBEAT";
  std::uint8_t type = 0;
  std::uint8_t autopilot = 0;
  std::uint8_t base_mode = 0;
  std::uint32_t custom_mode = 0;
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = 3;  // XML type uint8_t_mavlink_version hashes as uint8_t
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("type", m.type), v("autopilot", m.autopilot), v("base_mode", m.base_mode);
    v("custom_mode", m.custom_mode), v("system_status", m.system_status);
    v("mavlink_version", m.mavlink_version);
  }
};

struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr const char* kName = "SYS_STATUS";
  std::uint32_t onboard_control_sensors_present = 0, onboard_control_sensors_enabled = 0,
                onboard_control_sensors_health = 0;
  std::uint16_t load = 0, voltage_battery = 0;
  std::int16_t current_battery = -1;
  std::int8_t battery_remaining = -1;
  std::uint16_t drop_rate_comm = 0, errors_comm = 0, errors_count1 = 0, errors_count2 = 0,
                errors_count3 = 0, errors_count4 = 0;
  std::uint32_t onboard_control_sensors_present_extended = 0,
                onboard_control_sensors_enabled_extended = 0,
                onboard_control_sensors_health_extended = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("onboard_control_sensors_present", m.onboard_control_sensors_present);
    v("onboard_control_sensors_enabled", m.onboard_control_sensors_enabled);
    v("onboard_control_sensors_health", m.onboard_control_sensors_health);
    v("load", m.load), v("voltage_battery", m.voltage_battery);
    v("current_battery", m.current_battery), v("battery_remaining", m.battery_remaining);
    v("drop_rate_comm", m.drop_rate_comm), v("errors_comm", m.errors_comm);
    v("errors_count1", m.errors_count1), v("errors_count2", m.errors_count2);
    v("errors_count3", m.errors_count3), v("errors_count4", m.errors_count4);
    v.extensions();
    v("onboard_control_sensors_present_extended", m.onboard_control_sensors_present_extended);
    v("onboard_control_sensors_enabled_extended", m.onboard_control_sensors_enabled_extended);
    v("onboard_control_sensors_health_extended", m.onboard_control_sensors_health_extended);
  }
};

struct SetMode {
  static constexpr std::uint32_t kId = 11;
  static constexpr const char* kName = "SET_MODE";
  std::uint8_t target_system = 0, base_mode = 0;
  std::uint32_t custom_mode = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("target_system", m.target_system), v("base_mode", m.base_mode);
    v("custom_mode", m.custom_mode);
  }
};

struct Attitude {
  static constexpr std::uint32_t kId = 30;
  static constexpr const char* kName = "ATTITUDE";
  std::uint32_t time_boot_ms = 0;
  float roll = 0, pitch = 0, yaw = 0, rollspeed = 0, pitchspeed = 0, yawspeed = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("time_boot_ms", m.time_boot_ms), v("roll", m.roll), v("pitch", m.pitch), v("yaw", m.yaw);
    v("rollspeed", m.rollspeed), v("pitchspeed", m.pitchspeed), v("yawspeed", m.yawspeed);
  }
};

struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr const char* kName = "LOCAL_POSITION_NED";
  std::uint32_t time_boot_ms = 0;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("time_boot_ms", m.time_boot_ms), v("x", m.x), v("y", m.y), v("z", m.z);
    v("vx", m.vx), v("vy", m.vy), v("vz", m.vz);
  }
};

struct GlobalPositionInt {
  static constexpr std::uint32_t kId = 33;
  static constexpr const char* kName = "GLOBAL_POSITION_INT";
  std::uint32_t time_boot_ms = 0;
  std::int32_t lat = 0, lon = 0, alt = 0, relative_alt = 0;
  std::int16_t vx = 0, vy = 0, vz = 0;
  std::uint16_t hdg = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("time_boot_ms", m.time_boot_ms), v("lat", m.lat), v("lon", m.lon), v("alt", m.alt);
    v("relative_alt", m.relative_alt), v("vx", m.vx), v("vy", m.vy), v("vz", m.vz);
    v("hdg", m.hdg);
  }
};

struct SetGpsGlobalOrigin {
  static constexpr std::uint32_t kId = 48;
  static constexpr const char* kName = "SET_GPS_GLOBAL_ORIGIN";
  std::uint8_t target_system = 0;
  std::int32_t latitude = 0, longitude = 0, altitude = 0;
  std::uint64_t time_usec = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("target_system", m.target_system), v("latitude", m.latitude);
    v("longitude", m.longitude), v("altitude", m.altitude);
    v.extensions();
    v("time_usec", m.time_usec);
  }
};

struct GpsGlobalOrigin {
  static constexpr std::uint32_t kId = 49;
  static constexpr const char* kName = "GPS_GLOBAL_ORIGIN";
  std::int32_t latitude = 0, longitude = 0, altitude = 0;
  std::uint64_t time_usec = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("latitude", m.latitude), v("longitude", m.longitude), v("altitude", m.altitude);
    v.extensions();
    v("time_usec", m.time_usec);
  }
};

struct CommandInt {
  static constexpr std::uint32_t kId = 75;
  static constexpr const char* kName = "COMMAND_INT";
  std::uint8_t target_system = 0, target_component = 0, frame = 0;
  std::uint16_t command = 0;
  std::uint8_t current = 0, autocontinue = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  std::int32_t x = 0, y = 0;
  float z = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("target_system", m.target_system), v("target_component", m.target_component);
    v("frame", m.frame), v("command", m.command), v("current", m.current);
    v("autocontinue", m.autocontinue), v("param1", m.param1), v("param2", m.param2);
    v("param3", m.param3), v("param4", m.param4), v("x", m.x), v("y", m.y), v("z", m.z);
  }
};

struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr const char* kName = "COMMAND_LONG";
  std::uint8_t target_system = 0, target_component = 0;
  std::uint16_t command = 0;
  std::uint8_t confirmation = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("target_system", m.target_system), v("target_component", m.target_component);
    v("command", m.command), v("confirmation", m.confirmation);
    v("param1", m.param1), v("param2", m.param2), v("param3", m.param3), v("param4", m.param4);
    v("param5", m.param5), v("param6", m.param6), v("param7", m.param7);
  }
};

struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr const char* kName = "COMMAND_ACK";
  std::uint16_t command = 0;
  std::uint8_t result = 0, progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0, target_component = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("command", m.command), v("result", m.result);
    v.extensions();
    v("progress", m.progress), v("result_param2", m.result_param2);
    v("target_system", m.target_system), v("target_component", m.target_component);
  }
};

// SET_POSITION_TARGET_LOCAL_NED (84) and POSITION_TARGET_LOCAL_NED (85) share the set-point.
struct LocalTarget {
  std::uint32_t time_boot_ms = 0;
  std::uint16_t type_mask = 0;
  std::uint8_t coordinate_frame = 1;
  float x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0, afx = 0, afy = 0, afz = 0, yaw = 0,
        yaw_rate = 0;
  template <class S, class V>
  static void describeSetpoint(S& m, V& v) {
    v("type_mask", m.type_mask), v("x", m.x), v("y", m.y), v("z", m.z), v("vx", m.vx);
    v("vy", m.vy), v("vz", m.vz), v("afx", m.afx), v("afy", m.afy), v("afz", m.afz);
    v("yaw", m.yaw), v("yaw_rate", m.yaw_rate);
  }
};

struct SetPositionTargetLocalNed : LocalTarget {
  static constexpr std::uint32_t kId = 84;
  static constexpr const char* kName = "SET_POSITION_TARGET_LOCAL_NED";
  std::uint8_t target_system = 0, target_component = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("time_boot_ms", m.time_boot_ms), v("target_system", m.target_system);
    v("target_component", m.target_component), v("coordinate_frame", m.coordinate_frame);
    describeSetpoint(m, v);
  }
};

struct PositionTargetLocalNed : LocalTarget {
  static constexpr std::uint32_t kId = 85;
  static constexpr const char* kName = "POSITION_TARGET_LOCAL_NED";
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("time_boot_ms", m.time_boot_ms), v("coordinate_frame", m.coordinate_frame);
    describeSetpoint(m, v);
  }
};

struct VisionPositionEstimate {
  static constexpr std::uint32_t kId = 102;
  static constexpr const char* kName = "VISION_POSITION_ESTIMATE";
  std::uint64_t usec = 0;
  float x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  Cov21 covariance{};
  std::uint8_t reset_counter = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("usec", m.usec), v("x", m.x), v("y", m.y), v("z", m.z), v("roll", m.roll);
    v("pitch", m.pitch), v("yaw", m.yaw);
    v.extensions();
    v("covariance", m.covariance), v("reset_counter", m.reset_counter);
  }
};

struct BatteryStatus {
  static constexpr std::uint32_t kId = 147;
  static constexpr const char* kName = "BATTERY_STATUS";
  std::uint8_t id = 0, battery_function = 0, type = 0;
  std::int16_t temperature = 0;
  std::array<std::uint16_t, 10> voltages{};
  std::int16_t current_battery = -1;
  std::int32_t current_consumed = -1, energy_consumed = -1;
  std::int8_t battery_remaining = -1;
  std::int32_t time_remaining = 0;
  std::uint8_t charge_state = 0;
  std::array<std::uint16_t, 4> voltages_ext{};
  std::uint8_t mode = 0;
  std::uint32_t fault_bitmask = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("id", m.id), v("battery_function", m.battery_function), v("type", m.type);
    v("temperature", m.temperature), v("voltages", m.voltages);
    v("current_battery", m.current_battery), v("current_consumed", m.current_consumed);
    v("energy_consumed", m.energy_consumed), v("battery_remaining", m.battery_remaining);
    v.extensions();
    v("time_remaining", m.time_remaining), v("charge_state", m.charge_state);
    v("voltages_ext", m.voltages_ext), v("mode", m.mode), v("fault_bitmask", m.fault_bitmask);
  }
};

struct EkfStatusReport {  // ardupilotmega.xml
  static constexpr std::uint32_t kId = 193;
  static constexpr const char* kName = "EKF_STATUS_REPORT";
  std::uint16_t flags = 0;  ///< EKF_STATUS_FLAGS (enums.hpp ekf_flag)
  float velocity_variance = 0, pos_horiz_variance = 0, pos_vert_variance = 0, compass_variance = 0,
        terrain_alt_variance = 0, airspeed_variance = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("flags", m.flags), v("velocity_variance", m.velocity_variance);
    v("pos_horiz_variance", m.pos_horiz_variance), v("pos_vert_variance", m.pos_vert_variance);
    v("compass_variance", m.compass_variance);
    v("terrain_alt_variance", m.terrain_alt_variance);
    v.extensions();
    v("airspeed_variance", m.airspeed_variance);
  }
};

struct HomePosition {
  static constexpr std::uint32_t kId = 242;
  static constexpr const char* kName = "HOME_POSITION";
  std::int32_t latitude = 0, longitude = 0, altitude = 0;
  float x = 0, y = 0, z = 0;
  std::array<float, 4> q{1, 0, 0, 0};
  float approach_x = 0, approach_y = 0, approach_z = 0;
  std::uint64_t time_usec = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("latitude", m.latitude), v("longitude", m.longitude), v("altitude", m.altitude);
    v("x", m.x), v("y", m.y), v("z", m.z), v("q", m.q), v("approach_x", m.approach_x);
    v("approach_y", m.approach_y), v("approach_z", m.approach_z);
    v.extensions();
    v("time_usec", m.time_usec);
  }
};

struct ExtendedSysState {
  static constexpr std::uint32_t kId = 245;
  static constexpr const char* kName = "EXTENDED_SYS_STATE";
  std::uint8_t vtol_state = 0, landed_state = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("vtol_state", m.vtol_state), v("landed_state", m.landed_state);
  }
};

struct StatusText {
  static constexpr std::uint32_t kId = 253;
  static constexpr const char* kName = "STATUSTEXT";
  std::uint8_t severity = 0;
  std::array<char, 50> text{};  ///< not NUL-terminated when all 50 bytes are used
  std::uint16_t id = 0;
  std::uint8_t chunk_seq = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("severity", m.severity), v("text", m.text);
    v.extensions();
    v("id", m.id), v("chunk_seq", m.chunk_seq);
  }
};

struct Odometry {
  static constexpr std::uint32_t kId = 331;
  static constexpr const char* kName = "ODOMETRY";
  std::uint64_t time_usec = 0;
  std::uint8_t frame_id = 0, child_frame_id = 0;
  float x = 0, y = 0, z = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< w, x, y, z
  float vx = 0, vy = 0, vz = 0, rollspeed = 0, pitchspeed = 0, yawspeed = 0;
  Cov21 pose_covariance{}, velocity_covariance{};
  std::uint8_t reset_counter = 0, estimator_type = 0;
  std::int8_t quality = 0;
  template <class S, class V>
  static void describe(S& m, V& v) {
    v("time_usec", m.time_usec), v("frame_id", m.frame_id);
    v("child_frame_id", m.child_frame_id), v("x", m.x), v("y", m.y), v("z", m.z);
    v("q", m.q), v("vx", m.vx), v("vy", m.vy), v("vz", m.vz), v("rollspeed", m.rollspeed);
    v("pitchspeed", m.pitchspeed), v("yawspeed", m.yawspeed);
    v("pose_covariance", m.pose_covariance), v("velocity_covariance", m.velocity_covariance);
    v.extensions();
    v("reset_counter", m.reset_counter), v("estimator_type", m.estimator_type);
    v("quality", m.quality);
  }
};

template <class... Ms>
struct MessageList {};
using AllMessages =
    MessageList<Heartbeat, SysStatus, SetMode, Attitude, LocalPositionNed, GlobalPositionInt,
                SetGpsGlobalOrigin, GpsGlobalOrigin, CommandInt, CommandLong, CommandAck,
                SetPositionTargetLocalNed, PositionTargetLocalNed, VisionPositionEstimate,
                BatteryStatus, EkfStatusReport, HomePosition, ExtendedSysState, StatusText,
                Odometry>;

}  // namespace morphnav::drivers::mavlink
