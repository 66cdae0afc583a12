#pragma once
// Little-endian payload codecs of every v1 message. encode*() write exactly k*Size bytes and
// return that count (0 if `cap` is too small); decode*() return false on a short payload.

#include "drivers/mcu/firmware/protocol.hpp"

namespace morphnav::drivers::mcu {

size_t encode(const WheelSpeedsMsg& m, uint8_t* out, size_t cap);
size_t encode(const JointTargetsMsg& m, uint8_t* out, size_t cap);
size_t encode(const MorphCommandMsg& m, uint8_t* out, size_t cap);
size_t encode(const HeartbeatMsg& m, uint8_t* out, size_t cap);
size_t encode(const MorphAckMsg& m, uint8_t* out, size_t cap);
size_t encode(const MorphDoneMsg& m, uint8_t* out, size_t cap);
size_t encode(const StatusMsg& m, uint8_t* out, size_t cap);

bool decode(const uint8_t* in, size_t n, WheelSpeedsMsg& m);
bool decode(const uint8_t* in, size_t n, JointTargetsMsg& m);
bool decode(const uint8_t* in, size_t n, MorphCommandMsg& m);
bool decode(const uint8_t* in, size_t n, HeartbeatMsg& m);
bool decode(const uint8_t* in, size_t n, MorphAckMsg& m);
bool decode(const uint8_t* in, size_t n, MorphDoneMsg& m);
bool decode(const uint8_t* in, size_t n, StatusMsg& m);

/// The message type each payload struct travels as.
constexpr MsgType msgTypeOf(const WheelSpeedsMsg&) {
  return MsgType::kWheelSpeeds;
}
constexpr MsgType msgTypeOf(const JointTargetsMsg&) {
  return MsgType::kJointTargets;
}
constexpr MsgType msgTypeOf(const MorphCommandMsg&) {
  return MsgType::kMorphCommand;
}
constexpr MsgType msgTypeOf(const HeartbeatMsg&) {
  return MsgType::kHeartbeat;
}
constexpr MsgType msgTypeOf(const MorphAckMsg&) {
  return MsgType::kMorphAck;
}
constexpr MsgType msgTypeOf(const MorphDoneMsg&) {
  return MsgType::kMorphDone;
}
constexpr MsgType msgTypeOf(const StatusMsg&) {
  return MsgType::kStatus;
}

}  // namespace morphnav::drivers::mcu
