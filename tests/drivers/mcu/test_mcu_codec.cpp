// Codec: CRC, COBS, every message's payload round trip, the golden frames of
// docs/mcu-protocol.md (also produced by golden_frames.py, an independent implementation) and
// the streaming decoder's handling of bad input.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/mcu/firmware/cobs.hpp"
#include "drivers/mcu/firmware/crc16.hpp"
#include "drivers/mcu/firmware/frame.hpp"

using namespace morphnav::drivers::mcu;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes hex(const std::string& s) {
  Bytes out;
  for (std::size_t i = 0; i + 1 < s.size();) {
    if (s[i] == ' ') {
      ++i;
      continue;
    }
    out.push_back(static_cast<std::uint8_t>(std::stoi(s.substr(i, 2), nullptr, 16)));
    i += 2;
  }
  return out;
}

template <class Msg>
Bytes frameOf(const Msg& m, std::uint8_t seq) {
  Bytes out(kMaxFrame);
  out.resize(encodeFrame(m, seq, out.data(), out.size()));
  return out;
}

struct Decoded {
  std::vector<Packet> packets;
  std::vector<Bytes> payloads;
};

Decoded decodeAll(FrameDecoder& d, const Bytes& bytes) {
  Decoded r;
  for (std::uint8_t b : bytes) {
    if (d.push(b) == FrameDecoder::Result::kPacket) {
      r.packets.push_back(d.packet());
      r.payloads.emplace_back(d.packet().payload, d.packet().payload + d.packet().payload_size);
    }
  }
  return r;
}

StatusMsg exampleStatus() {
  StatusMsg s{};
  s.time_ms = 123456;
  const std::int16_t uas[kJoints] = {15708, 0, -15708, 0, 15708, 0, -15708, 0};
  for (int j = 0; j < kJoints; ++j)
    s.joint_angle[j] = uas[j];
  s.encoder[0] = 4096;
  s.encoder[1] = -4096;
  s.encoder[2] = 100000;
  s.encoder[3] = -1;
  s.battery_mv = 22200;
  s.battery_current = 150;
  s.faults = fault::kWheelWatchdog;
  s.configuration = Configuration::kUas;
  s.morph_state = MorphState::kIdle;
  s.morph_command_id = 1;
  s.rx_errors = 0;
  return s;
}

}  // namespace

TEST(McuCrc, CheckValueOfCcittFalse) {
  const std::string check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t*>(check.data()), check.size()), 0x29B1);
  EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
  // Incremental = one shot.
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(crc16Update(crc16(p, 4), p + 4, 5), 0x29B1);
}

TEST(McuCobs, PaperExamples) {
  // Cheshire & Baker's examples (as on Wikipedia's COBS page).
  const std::vector<std::pair<Bytes, Bytes>> cases = {
      {hex("00"), hex("01 01")},
      {hex("00 00"), hex("01 01 01")},
      {hex("00 11 00"), hex("01 02 11 01")},
      {hex("11 22 00 33"), hex("03 11 22 02 33")},
      {hex("11 22 33 44"), hex("05 11 22 33 44")},
      {hex("11 00 00 00"), hex("02 11 01 01 01")},
  };
  for (const auto& [raw, enc] : cases) {
    Bytes out(cobsMaxEncodedSize(raw.size()));
    ASSERT_EQ(cobsEncode(raw.data(), raw.size(), out.data(), out.size()), enc.size());
    out.resize(enc.size());
    EXPECT_EQ(out, enc);
    Bytes back(raw.size() + 4);
    ASSERT_EQ(cobsDecode(enc.data(), enc.size(), back.data(), back.size()), raw.size());
    back.resize(raw.size());
    EXPECT_EQ(back, raw);
  }
}

TEST(McuCobs, LongRunsAndErrors) {
  for (std::size_t n : {253u, 254u, 255u, 600u}) {
    Bytes raw(n);
    for (std::size_t i = 0; i < n; ++i)
      raw[i] = static_cast<std::uint8_t>(1 + i % 255);
    Bytes enc(cobsMaxEncodedSize(n));
    enc.resize(cobsEncode(raw.data(), n, enc.data(), enc.size()));
    for (auto b : enc)
      ASSERT_NE(b, 0);
    Bytes back(n);
    ASSERT_EQ(cobsDecode(enc.data(), enc.size(), back.data(), back.size()), n) << n;
    EXPECT_EQ(back, raw);
  }
  Bytes out(16);
  EXPECT_EQ(cobsDecode(hex("05 11 22").data(), 3, out.data(), out.size()), 0u);  // runs past end
  EXPECT_EQ(cobsDecode(hex("03 11 00").data(), 3, out.data(), out.size()), 0u);  // zero inside
  EXPECT_EQ(cobsEncode(hex("11 22").data(), 2, out.data(), 2), 0u);              // no room
}

TEST(McuMessages, EveryMessageRoundTrips) {
  std::uint8_t buf[kMaxPayload];
  {
    const WheelSpeedsMsg m{{1000, -1000, 32767, -32768}};
    WheelSpeedsMsg r{};
    ASSERT_EQ(encode(m, buf, sizeof buf), kWheelSpeedsSize);
    ASSERT_TRUE(decode(buf, kWheelSpeedsSize, r));
    for (int i = 0; i < kWheels; ++i)
      EXPECT_EQ(r.mrad_s[i], m.mrad_s[i]);
    EXPECT_FALSE(decode(buf, kWheelSpeedsSize - 1, r));
  }
  {
    const JointTargetsMsg m{{1, -2, 3, -4, 31416, -31416, 0, 7}};
    JointTargetsMsg r{};
    ASSERT_EQ(encode(m, buf, sizeof buf), kJointTargetsSize);
    ASSERT_TRUE(decode(buf, kJointTargetsSize, r));
    for (int i = 0; i < kJoints; ++i)
      EXPECT_EQ(r.angle[i], m.angle[i]);
    EXPECT_FALSE(decode(buf, kJointTargetsSize - 1, r));
  }
  {
    const MorphCommandMsg m{200, Configuration::kUas};
    MorphCommandMsg r{};
    ASSERT_EQ(encode(m, buf, sizeof buf), kMorphCommandSize);
    ASSERT_TRUE(decode(buf, kMorphCommandSize, r));
    EXPECT_EQ(r.command_id, 200);
    EXPECT_EQ(r.target, Configuration::kUas);
    EXPECT_FALSE(decode(buf, 1, r));
  }
  {
    HeartbeatMsg r{};
    ASSERT_EQ(encode(HeartbeatMsg{0xDEADBEEF}, buf, sizeof buf), kHeartbeatSize);
    EXPECT_EQ(buf[0], 0xEF);  // little-endian
    ASSERT_TRUE(decode(buf, kHeartbeatSize, r));
    EXPECT_EQ(r.time_ms, 0xDEADBEEFu);
  }
  {
    MorphAckMsg r{};
    ASSERT_EQ(encode(MorphAckMsg{7, MorphResult::kBusy}, buf, sizeof buf), kMorphAckSize);
    ASSERT_TRUE(decode(buf, kMorphAckSize, r));
    EXPECT_EQ(r.command_id, 7);
    EXPECT_EQ(r.result, MorphResult::kBusy);
  }
  {
    MorphDoneMsg r{};
    ASSERT_EQ(
        encode(MorphDoneMsg{9, MorphResult::kFault, Configuration::kUnknown}, buf, sizeof buf),
        kMorphDoneSize);
    ASSERT_TRUE(decode(buf, kMorphDoneSize, r));
    EXPECT_EQ(r.command_id, 9);
    EXPECT_EQ(r.result, MorphResult::kFault);
    EXPECT_EQ(r.configuration, Configuration::kUnknown);
  }
  {
    const StatusMsg m = exampleStatus();
    StatusMsg r{};
    ASSERT_EQ(encode(m, buf, sizeof buf), kStatusSize);
    ASSERT_TRUE(decode(buf, kStatusSize, r));
    EXPECT_EQ(r.time_ms, m.time_ms);
    for (int j = 0; j < kJoints; ++j)
      EXPECT_EQ(r.joint_angle[j], m.joint_angle[j]);
    for (int w = 0; w < kWheels; ++w)
      EXPECT_EQ(r.encoder[w], m.encoder[w]);
    EXPECT_EQ(r.battery_mv, 22200);
    EXPECT_EQ(r.battery_current, 150);
    EXPECT_EQ(r.faults, fault::kWheelWatchdog);
    EXPECT_EQ(r.configuration, Configuration::kUas);
    EXPECT_EQ(r.morph_state, MorphState::kIdle);
    EXPECT_EQ(r.morph_command_id, 1);
    EXPECT_FALSE(decode(buf, kStatusSize - 1, r));
  }
  EXPECT_EQ(encode(exampleStatus(), buf, kStatusSize - 1), 0u);
}

// The worked examples of docs/mcu-protocol.md, byte for byte.
TEST(McuGolden, FramesMatchTheSpecification) {
  EXPECT_EQ(frameOf(HeartbeatMsg{1000}, 0), hex("03 01 04 03 e8 03 01 03 77 17 00"));
  EXPECT_EQ(frameOf(WheelSpeedsMsg{{1000, -1000, 1000, -1000}}, 1),
            hex("0e 01 01 01 e8 03 18 fc e8 03 18 fc ca 61 00"));
  EXPECT_EQ(frameOf(JointTargetsMsg{{15708, 0, -15708, 0, 15708, 0, -15708, 0}}, 2),
            hex("06 01 02 02 5c 3d 01 03 a4 c2 01 03 5c 3d 01 03 a4 c2 01 03 44 e6 00"));
  EXPECT_EQ(frameOf(MorphCommandMsg{1, Configuration::kUas}, 3), hex("08 01 03 03 01 01 c1 5a 00"));
  EXPECT_EQ(frameOf(MorphAckMsg{1, MorphResult::kAccepted}, 10), hex("05 01 81 0a 01 03 21 e4 00"));
  EXPECT_EQ(frameOf(MorphDoneMsg{1, MorphResult::kAccepted, Configuration::kUas}, 11),
            hex("05 01 82 0b 01 04 01 ed 14 00"));
  EXPECT_EQ(frameOf(exampleStatus(), 12),
            hex("07 01 83 0c 40 e2 01 03 5c 3d 01 03 a4 c2 01 03 5c 3d 01 03 a4 c2 01 01 02 10 "
                "01 01 07 f0 ff ff a0 86 01 08 ff ff ff ff b8 56 96 02 01 02 01 02 01 01 03 f1 "
                "76 00"));
}

TEST(McuGolden, SpecFramesDecode) {
  FrameDecoder d;
  const auto r = decodeAll(d, hex("08 01 03 03 01 01 c1 5a 00"));
  ASSERT_EQ(r.packets.size(), 1u);
  EXPECT_EQ(r.packets[0].version, 1);
  EXPECT_EQ(r.packets[0].type, MsgType::kMorphCommand);
  EXPECT_EQ(r.packets[0].seq, 3);
  EXPECT_EQ(r.payloads[0], hex("01 01"));
}

TEST(McuDecoder, EveryMessageThroughFrames) {
  FrameDecoder d;
  Bytes stream;
  auto add = [&](const Bytes& f) { stream.insert(stream.end(), f.begin(), f.end()); };
  add(frameOf(WheelSpeedsMsg{{1, 2, 3, 4}}, 0));
  add(frameOf(JointTargetsMsg{{1, 2, 3, 4, 5, 6, 7, 8}}, 1));
  add(frameOf(MorphCommandMsg{5, Configuration::kUgv}, 2));
  add(frameOf(HeartbeatMsg{77}, 3));
  add(frameOf(MorphAckMsg{5, MorphResult::kAccepted}, 4));
  add(frameOf(MorphDoneMsg{5, MorphResult::kAccepted, Configuration::kUgv}, 5));
  add(frameOf(exampleStatus(), 6));
  const auto r = decodeAll(d, stream);
  ASSERT_EQ(r.packets.size(), 7u);
  const MsgType types[] = {MsgType::kWheelSpeeds, MsgType::kJointTargets, MsgType::kMorphCommand,
                           MsgType::kHeartbeat,   MsgType::kMorphAck,     MsgType::kMorphDone,
                           MsgType::kStatus};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(r.packets[i].type, types[i]);
    EXPECT_EQ(r.packets[i].seq, i);
  }
  StatusMsg s{};
  ASSERT_TRUE(decode(r.payloads[6].data(), r.payloads[6].size(), s));
  EXPECT_EQ(s.encoder[2], 100000);
  EXPECT_EQ(d.stats().frames_ok, 7u);
  EXPECT_EQ(d.stats().rejected(), 0u);
}

TEST(McuDecoder, CorruptedFrameIsCountedAndStreamResyncs) {
  const Bytes good = frameOf(MorphCommandMsg{1, Configuration::kUas}, 3);
  for (std::size_t i = 0; i + 1 < good.size(); ++i) {  // every byte but the delimiter
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = good;
      bad[i] ^= static_cast<std::uint8_t>(1u << bit);
      FrameDecoder d;
      Bytes stream = bad;
      stream.insert(stream.end(), good.begin(), good.end());
      const auto r = decodeAll(d, stream);
      // A flipped bit may turn into a delimiter and split the frame; the good frame after it
      // must always come through, and nothing corrupt may be delivered.
      ASSERT_GE(r.packets.size(), 1u) << i << ":" << bit;
      EXPECT_EQ(r.payloads.back(), hex("01 01"));
      EXPECT_EQ(r.packets.size(), 1u) << "a corrupted frame was accepted at " << i << ":" << bit;
      EXPECT_GE(d.stats().rejected(), 1u);
      EXPECT_EQ(d.stats().resyncs, 1u);
    }
  }
}

TEST(McuDecoder, CountsEachErrorKind) {
  FrameDecoder d;
  Bytes good = frameOf(HeartbeatMsg{5}, 0);
  Bytes crc_bad = good;
  crc_bad[4] ^= 0x01;  // payload byte: COBS still valid, CRC wrong
  decodeAll(d, crc_bad);
  EXPECT_EQ(d.stats().crc_errors, 1u);
  decodeAll(d, hex("05 11 22 00"));  // COBS code runs past the end
  EXPECT_EQ(d.stats().cobs_errors, 1u);
  decodeAll(d, hex("03 01 04 00"));  // valid COBS, too short for a header + CRC
  EXPECT_EQ(d.stats().length_errors, 1u);
  decodeAll(d, Bytes(kMaxFrame + 10, 0x42));  // no delimiter for too long, then one
  decodeAll(d, hex("00"));
  EXPECT_EQ(d.stats().length_errors, 2u);
  // A valid frame of protocol version 2 is dropped and counted.
  std::uint8_t packet[] = {2, 0x04, 0, 1, 2, 3, 4, 0, 0};
  const std::uint16_t c = crc16(packet, 7);
  packet[7] = static_cast<std::uint8_t>(c);
  packet[8] = static_cast<std::uint8_t>(c >> 8);
  Bytes v2(16);
  v2.resize(cobsEncode(packet, sizeof packet, v2.data(), v2.size()));
  v2.push_back(0);
  EXPECT_TRUE(decodeAll(d, v2).packets.empty());
  EXPECT_EQ(d.stats().version_errors, 1u);
  EXPECT_EQ(decodeAll(d, good).packets.size(), 1u);
  EXPECT_EQ(d.stats().resyncs, 1u);
  EXPECT_EQ(d.stats().frames_ok, 1u);
}

TEST(McuDecoder, TruncatedAndInterleavedFrames) {
  FrameDecoder d;
  const Bytes a = frameOf(WheelSpeedsMsg{{10, 20, 30, 40}}, 1);
  const Bytes b = frameOf(exampleStatus(), 2);
  Bytes stream;
  // a truncated (its tail lost), then b intact: the two run together into one bad frame.
  stream.insert(stream.end(), a.begin(), a.begin() + 5);
  stream.insert(stream.end(), b.begin(), b.end());
  // b's bytes interleaved with a's (two writers on one line), then both intact.
  for (std::size_t i = 0; i + 1 < std::max(a.size(), b.size()); ++i) {
    if (i + 1 < a.size()) stream.push_back(a[i]);
    if (i + 1 < b.size()) stream.push_back(b[i]);
  }
  stream.push_back(0);
  stream.insert(stream.end(), a.begin(), a.end());
  stream.insert(stream.end(), b.begin(), b.end());
  const auto r = decodeAll(d, stream);
  ASSERT_EQ(r.packets.size(), 2u);
  EXPECT_EQ(r.packets[0].seq, 1);
  EXPECT_EQ(r.packets[1].seq, 2);
  EXPECT_EQ(d.stats().rejected(), 2u);
  EXPECT_EQ(d.stats().resyncs, 1u);
  EXPECT_EQ(d.stats().bytes_discarded, 5u + b.size() - 1 + a.size() - 1 + b.size() - 1);
}

TEST(McuDecoder, EmptyFramesAndLongerPayloadsAreAccepted) {
  FrameDecoder d;
  // Leading delimiters (a sender flushing the line) are not errors.
  Bytes stream = hex("00 00 00");
  // A future minor revision appends a field: the receiver still gets the packet.
  const std::uint8_t longer[] = {0xE8, 0x03, 0x00, 0x00, 0x99};
  Bytes f(kMaxFrame);
  f.resize(encodeFrame(MsgType::kHeartbeat, 0, longer, sizeof longer, f.data(), f.size()));
  stream.insert(stream.end(), f.begin(), f.end());
  const auto r = decodeAll(d, stream);
  ASSERT_EQ(r.packets.size(), 1u);
  HeartbeatMsg h{};
  ASSERT_TRUE(decode(r.payloads[0].data(), r.payloads[0].size(), h));
  EXPECT_EQ(h.time_ms, 1000u);
  EXPECT_EQ(d.stats().rejected(), 0u);
  Bytes too_big(kMaxFrame);
  std::uint8_t payload[kMaxPayload + 1] = {};
  EXPECT_EQ(
      encodeFrame(MsgType::kHeartbeat, 0, payload, sizeof payload, too_big.data(), too_big.size()),
      0u);
}

TEST(McuSequence, GapsAndWrapAround) {
  SequenceTracker t;
  EXPECT_EQ(t.observe(250), 0);
  EXPECT_EQ(t.observe(251), 0);
  EXPECT_EQ(t.observe(255), 3);  // 252, 253, 254 missing
  EXPECT_EQ(t.observe(0), 0);    // wraps without a gap
  EXPECT_EQ(t.observe(2), 1);
  EXPECT_EQ(t.gaps(), 2u);
  EXPECT_EQ(t.lost(), 4u);
}
