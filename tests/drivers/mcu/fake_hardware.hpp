#pragma once
// Test double of the firmware's McuHardware: time is set by the test, joints move only when
// the test says so, serial output is captured and decoded.

#include <array>
#include <cstdint>
#include <vector>

#include "drivers/mcu/firmware/frame.hpp"
#include "drivers/mcu/firmware/mcu_hardware.hpp"

namespace morphnav::drivers::mcu::testing {

struct Received {
  MsgType type;
  std::uint8_t seq;
  std::vector<std::uint8_t> payload;
};

class FakeHardware final : public McuHardware {
 public:
  std::uint32_t now_ms = 0;
  std::array<std::int16_t, kWheels> wheel{};
  std::array<int, kWheels> wheel_writes{};
  std::array<std::int32_t, kWheels> encoder{};
  std::array<std::int16_t, kJoints> target{};
  std::array<std::int16_t, kJoints> angle{};
  int joint_writes = 0;
  std::uint16_t mv = 22200;
  std::int16_t current = 120;
  std::uint8_t hw_faults = 0;
  std::vector<std::uint8_t> tx;

  std::uint32_t millis() override { return now_ms; }
  void setWheelSpeed(int w, std::int16_t v) override {
    wheel[w] = v;
    ++wheel_writes[w];
  }
  std::int32_t encoderCount(int w) override { return encoder[w]; }
  void setJointTarget(int j, std::int16_t a) override {
    target[j] = a;
    ++joint_writes;
  }
  std::int16_t jointAngle(int j) override { return angle[j]; }
  std::uint16_t batteryMillivolts() override { return mv; }
  std::int16_t batteryCurrent() override { return current; }
  std::uint8_t hardwareFaults() override { return hw_faults; }
  std::size_t serialWrite(const std::uint8_t* d, std::size_t n) override {
    tx.insert(tx.end(), d, d + n);
    return n;
  }

  /// Joints jump to their targets (an instant servo).
  void settleJoints() { angle = target; }

  /// Decodes and clears what the firmware sent.
  std::vector<Received> takeSent() {
    std::vector<Received> out;
    for (std::uint8_t b : tx) {
      if (decoder_.push(b) == FrameDecoder::Result::kPacket) {
        const Packet& p = decoder_.packet();
        out.push_back({p.type, p.seq, {p.payload, p.payload + p.payload_size}});
      }
    }
    tx.clear();
    return out;
  }

 private:
  FrameDecoder decoder_;
};

template <class Msg>
std::vector<std::uint8_t> frameOf(const Msg& m, std::uint8_t seq) {
  std::vector<std::uint8_t> out(kMaxFrame);
  out.resize(encodeFrame(m, seq, out.data(), out.size()));
  return out;
}

}  // namespace morphnav::drivers::mcu::testing
