// libFuzzer target for the MCU link's receive paths: the frame decoder (with a decode ->
// re-encode -> decode property), the firmware core fed host bytes, and the host driver fed MCU
// bytes. Any crash, sanitizer report or property violation (trap) is a bug.

#include <cstdint>
#include <cstring>
#include <deque>
#include <span>
#include <string>

#include "core/clock.hpp"
#include "drivers/mcu/firmware/mcu_core.hpp"
#include "drivers/mcu/mcu_base_controller.hpp"

using namespace morphnav;
using namespace morphnav::drivers::mcu;

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

template <class Msg>
void roundTrip(const Packet& p) {
  Msg m{};
  if (!decode(p.payload, p.payload_size, m)) return;
  std::uint8_t frame[kMaxFrame];
  const std::size_t n = encodeFrame(m, p.seq, frame, sizeof frame);
  check(n > 0);
  FrameDecoder d;
  int packets = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (d.push(frame[i]) == FrameDecoder::Result::kPacket) {
      ++packets;
      check(d.packet().type == p.type && d.packet().seq == p.seq);
      // v1 fields are the payload's prefix; a longer input payload only adds an ignored tail.
      check(d.packet().payload_size <= p.payload_size);
      check(std::memcmp(d.packet().payload, p.payload, d.packet().payload_size) == 0);
    }
  }
  check(packets == 1);
}

class NullHardware final : public McuHardware {
 public:
  std::uint32_t ms = 0;
  std::uint32_t millis() override { return ms; }
  void setWheelSpeed(int w, std::int16_t) override { check(w >= 0 && w < kWheels); }
  std::int32_t encoderCount(int) override { return 0; }
  void setJointTarget(int j, std::int16_t) override { check(j >= 0 && j < kJoints); }
  std::int16_t jointAngle(int) override { return 0; }
  std::uint16_t batteryMillivolts() override { return 22200; }
  std::int16_t batteryCurrent() override { return 0; }
  std::uint8_t hardwareFaults() override { return 0; }
  std::size_t serialWrite(const std::uint8_t*, std::size_t n) override { return n; }
};

class BytesIn final : public drivers::ByteStream {
 public:
  BytesIn(const std::uint8_t* d, std::size_t n) : data_(d), left_(n) {}
  std::size_t read(std::span<std::uint8_t> buf) override {
    const std::size_t n = std::min<std::size_t>({buf.size(), left_, 97});  // odd chunks
    std::memcpy(buf.data(), data_, n);
    data_ += n;
    left_ -= n;
    return n;
  }
  std::size_t write(std::span<const std::uint8_t> d) override { return d.size() / 2; }
  std::string describe() const override { return "fuzz"; }

 private:
  const std::uint8_t* data_;
  std::size_t left_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder decoder;
  std::size_t delimiters = 0;
  for (std::size_t i = 0; i < size; ++i) {
    delimiters += data[i] == 0;
    if (decoder.push(data[i]) != FrameDecoder::Result::kPacket) continue;
    const Packet& p = decoder.packet();
    check(p.version == kProtocolVersion && p.payload_size <= kMaxPayload);
    switch (p.type) {
      case MsgType::kWheelSpeeds:
        roundTrip<WheelSpeedsMsg>(p);
        break;
      case MsgType::kJointTargets:
        roundTrip<JointTargetsMsg>(p);
        break;
      case MsgType::kMorphCommand:
        roundTrip<MorphCommandMsg>(p);
        break;
      case MsgType::kHeartbeat:
        roundTrip<HeartbeatMsg>(p);
        break;
      case MsgType::kMorphAck:
        roundTrip<MorphAckMsg>(p);
        break;
      case MsgType::kMorphDone:
        roundTrip<MorphDoneMsg>(p);
        break;
      case MsgType::kStatus:
        roundTrip<StatusMsg>(p);
        break;
      default:
        break;
    }
  }
  const DecoderStats& st = decoder.stats();
  check(st.frames_ok + st.rejected() <= delimiters);
  check(st.resyncs <= st.frames_ok && st.bytes_discarded <= size);

  // The firmware as the receiver, time advancing with the input.
  NullHardware hw;
  McuCore core(hw);
  core.begin();
  for (std::size_t i = 0; i < size; i += 16) {
    core.receive(data + i, std::min<std::size_t>(16, size - i));
    hw.ms += data[i];
    core.tick();
  }

  // The host driver as the receiver.
  core::SimClock clock;
  BytesIn in(data, size);
  McuBaseController driver(in, clock);
  if (size > 0 && (data[0] & 1)) driver.morphTo(robot::LocomotionMode::kAir);
  for (int i = 0; i < 8; ++i) {
    driver.update();
    clock.advanceNs(7'000'000);
  }
  return 0;
}
