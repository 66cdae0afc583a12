#include "drivers/mcu/firmware/messages.hpp"

namespace morphnav::drivers::mcu {
namespace {

// Explicit shifts: independent of the CPU's byte order and alignment.
struct Writer {
  uint8_t* p;
  void u8(uint8_t v) { *p++ = v; }
  void u16(uint16_t v) {
    u8(static_cast<uint8_t>(v));
    u8(static_cast<uint8_t>(v >> 8));
  }
  void i16(int16_t v) { u16(static_cast<uint16_t>(v)); }
  void u32(uint32_t v) {
    u16(static_cast<uint16_t>(v));
    u16(static_cast<uint16_t>(v >> 16));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
};

struct Reader {
  const uint8_t* p;
  uint8_t u8() { return *p++; }
  uint16_t u16() {
    const uint16_t lo = u8();
    return static_cast<uint16_t>(lo | (static_cast<uint16_t>(u8()) << 8));
  }
  int16_t i16() { return static_cast<int16_t>(u16()); }
  uint32_t u32() {
    const uint32_t lo = u16();
    return lo | (static_cast<uint32_t>(u16()) << 16);
  }
  int32_t i32() { return static_cast<int32_t>(u32()); }
};

}  // namespace

size_t encode(const WheelSpeedsMsg& m, uint8_t* out, size_t cap) {
  if (cap < kWheelSpeedsSize) return 0;
  Writer w{out};
  for (int i = 0; i < kWheels; ++i)
    w.i16(m.mrad_s[i]);
  return kWheelSpeedsSize;
}

size_t encode(const JointTargetsMsg& m, uint8_t* out, size_t cap) {
  if (cap < kJointTargetsSize) return 0;
  Writer w{out};
  for (int i = 0; i < kJoints; ++i)
    w.i16(m.angle[i]);
  return kJointTargetsSize;
}

size_t encode(const MorphCommandMsg& m, uint8_t* out, size_t cap) {
  if (cap < kMorphCommandSize) return 0;
  Writer w{out};
  w.u8(m.command_id);
  w.u8(static_cast<uint8_t>(m.target));
  return kMorphCommandSize;
}

size_t encode(const HeartbeatMsg& m, uint8_t* out, size_t cap) {
  if (cap < kHeartbeatSize) return 0;
  Writer{out}.u32(m.time_ms);
  return kHeartbeatSize;
}

size_t encode(const MorphAckMsg& m, uint8_t* out, size_t cap) {
  if (cap < kMorphAckSize) return 0;
  Writer w{out};
  w.u8(m.command_id);
  w.u8(static_cast<uint8_t>(m.result));
  return kMorphAckSize;
}

size_t encode(const MorphDoneMsg& m, uint8_t* out, size_t cap) {
  if (cap < kMorphDoneSize) return 0;
  Writer w{out};
  w.u8(m.command_id);
  w.u8(static_cast<uint8_t>(m.result));
  w.u8(static_cast<uint8_t>(m.configuration));
  return kMorphDoneSize;
}

size_t encode(const StatusMsg& m, uint8_t* out, size_t cap) {
  if (cap < kStatusSize) return 0;
  Writer w{out};
  w.u32(m.time_ms);
  for (int i = 0; i < kJoints; ++i)
    w.i16(m.joint_angle[i]);
  for (int i = 0; i < kWheels; ++i)
    w.i32(m.encoder[i]);
  w.u16(m.battery_mv);
  w.i16(m.battery_current);
  w.u16(m.faults);
  w.u8(static_cast<uint8_t>(m.configuration));
  w.u8(static_cast<uint8_t>(m.morph_state));
  w.u8(m.morph_command_id);
  w.u16(m.rx_errors);
  return kStatusSize;
}

bool decode(const uint8_t* in, size_t n, WheelSpeedsMsg& m) {
  if (n < kWheelSpeedsSize) return false;
  Reader r{in};
  for (int i = 0; i < kWheels; ++i)
    m.mrad_s[i] = r.i16();
  return true;
}

bool decode(const uint8_t* in, size_t n, JointTargetsMsg& m) {
  if (n < kJointTargetsSize) return false;
  Reader r{in};
  for (int i = 0; i < kJoints; ++i)
    m.angle[i] = r.i16();
  return true;
}

bool decode(const uint8_t* in, size_t n, MorphCommandMsg& m) {
  if (n < kMorphCommandSize) return false;
  Reader r{in};
  m.command_id = r.u8();
  m.target = static_cast<Configuration>(r.u8());
  return true;
}

bool decode(const uint8_t* in, size_t n, HeartbeatMsg& m) {
  if (n < kHeartbeatSize) return false;
  m.time_ms = Reader{in}.u32();
  return true;
}

bool decode(const uint8_t* in, size_t n, MorphAckMsg& m) {
  if (n < kMorphAckSize) return false;
  Reader r{in};
  m.command_id = r.u8();
  m.result = static_cast<MorphResult>(r.u8());
  return true;
}

bool decode(const uint8_t* in, size_t n, MorphDoneMsg& m) {
  if (n < kMorphDoneSize) return false;
  Reader r{in};
  m.command_id = r.u8();
  m.result = static_cast<MorphResult>(r.u8());
  m.configuration = static_cast<Configuration>(r.u8());
  return true;
}

bool decode(const uint8_t* in, size_t n, StatusMsg& m) {
  if (n < kStatusSize) return false;
  Reader r{in};
  m.time_ms = r.u32();
  for (int i = 0; i < kJoints; ++i)
    m.joint_angle[i] = r.i16();
  for (int i = 0; i < kWheels; ++i)
    m.encoder[i] = r.i32();
  m.battery_mv = r.u16();
  m.battery_current = r.i16();
  m.faults = r.u16();
  m.configuration = static_cast<Configuration>(r.u8());
  m.morph_state = static_cast<MorphState>(r.u8());
  m.morph_command_id = r.u8();
  m.rx_errors = r.u16();
  return true;
}

}  // namespace morphnav::drivers::mcu
