// Golden frames (made by the reference C library, decoded by node-mavlink; see
// shared/reference/mavlink.md), CRC_EXTRA table, lengths and zero truncation.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/mavlink/crc.hpp"
#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/parser.hpp"
#include "drivers/mavlink/registry.hpp"
#include "hex.hpp"

using namespace morphnav::drivers::mavlink;
using morphnav::testing::fromHex;
using morphnav::testing::toHex;

namespace {

Message parseOne(const std::string& hex) {
  Parser p;
  const auto bytes = fromHex(hex);
  p.feed(bytes);
  Message m;
  EXPECT_TRUE(p.next(m)) << hex;
  EXPECT_EQ(p.stats().dropped(), 0u);
  EXPECT_EQ(p.pending(), 0u);
  return m;
}

template <class M>
std::string encodeHex(const M& msg, std::uint8_t seq, std::uint8_t compid = 191) {
  FrameEncoder enc(1, compid);
  enc.setSequence(seq);
  return toHex(enc.encode(msg).view());
}

constexpr const char* kHeartbeat = "fd0900000001bf000000000000001208000403aec6";
constexpr const char* kSetMode = "fd0600000101bf0b0000040000000101130f";
constexpr const char* kArm =
    "fd2000000201bf4c00000000803f0000000000000000000000000000000000000000000000009001010158c4";
constexpr const char* kTakeoff =
    "fd2000000301bf4c00000000000000000000000000000000000000000000000000000000204016000101851a";
constexpr const char* kSetTarget =
    "fd3500000401bf540000e80300000000803f00000040000040c0000000000000000000000000000000000000000"
    "0000000000000000000000000f80d01010146d7";
constexpr const char* kVision =
    "fd2400000501c566000015cd5b07000000000000803f00000040000040c000000000000000000000003f0000c07f8"
    "b66";

}  // namespace

TEST(MavlinkCrc, X25CheckValue) {
  // CRC-16/MCRF4XX check value over "123456789" is 0x6F91.
  EXPECT_EQ(crcAccumulate(std::string_view("123456789"), kCrcInit), 0x6F91);
}

TEST(MavlinkCrc, CrcExtraTableFromFieldLists) {
  struct Row {
    std::uint32_t id;
    int len, min_len, crc_extra;
  };
  // Reference table (c_library_v2 *_LEN, *_MIN_LEN, *_CRC; EKF_STATUS_REPORT from ArduPilot's
  // generated ardupilotmega/mavlink_msg_ekf_status_report.h: 26, 22, 71).
  const Row rows[] = {
      {0, 9, 9, 50},      {1, 43, 31, 124},    {11, 6, 6, 89},     {30, 28, 28, 39},
      {32, 28, 28, 185},  {33, 28, 28, 104},   {48, 21, 13, 41},   {49, 20, 12, 39},
      {75, 35, 35, 158},  {76, 33, 33, 152},   {77, 10, 3, 143},   {84, 53, 53, 143},
      {85, 51, 51, 140},  {102, 117, 32, 158}, {147, 54, 36, 154}, {193, 26, 22, 71},
      {242, 60, 52, 104}, {245, 2, 2, 130},    {253, 54, 51, 83},  {331, 233, 230, 91}};
  EXPECT_EQ(allLayouts().size(), std::size(rows));
  for (const Row& r : rows) {
    const MessageLayout* l = findLayout(r.id);
    ASSERT_NE(l, nullptr) << r.id;
    EXPECT_EQ(l->len, r.len) << l->name;
    EXPECT_EQ(l->min_len, r.min_len) << l->name;
    EXPECT_EQ(l->crc_extra, r.crc_extra) << l->name;
  }
  EXPECT_EQ(findLayout(12345), nullptr);
}

TEST(MavlinkCrc, WireOffsetsMatchReference) {
  const auto offset = [](const MessageLayout& l, std::string_view name) {
    for (const auto& f : l.fields)
      if (f.name == name) return int(f.offset);
    return -1;
  };
  const auto& bat = layoutOf<BatteryStatus>();
  EXPECT_EQ(offset(bat, "voltages"), 10);
  EXPECT_EQ(offset(bat, "id"), 32);
  EXPECT_EQ(offset(bat, "voltages_ext"), 41);
  EXPECT_EQ(offset(bat, "fault_bitmask"), 50);
  const auto& odo = layoutOf<Odometry>();
  EXPECT_EQ(offset(odo, "q"), 20);
  EXPECT_EQ(offset(odo, "velocity_covariance"), 144);
  EXPECT_EQ(offset(odo, "child_frame_id"), 229);
  EXPECT_EQ(offset(odo, "quality"), 232);
  EXPECT_EQ(offset(layoutOf<CommandLong>(), "command"), 28);
  EXPECT_EQ(offset(layoutOf<SysStatus>(), "battery_remaining"), 30);
  EXPECT_EQ(offset(layoutOf<StatusText>(), "text"), 1);
}

TEST(MavlinkGolden, Heartbeat) {
  Heartbeat hb;
  hb.type = 18;
  hb.autopilot = 8;
  hb.system_status = 4;
  EXPECT_EQ(encodeHex(hb, 0), kHeartbeat);
  const Message m = parseOne(kHeartbeat);
  EXPECT_EQ(m.seq, 0);
  EXPECT_EQ(m.sysid, 1);
  EXPECT_EQ(m.compid, 191);
  const auto d = m.as<Heartbeat>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->type, 18);
  EXPECT_EQ(d->autopilot, 8);
  EXPECT_EQ(d->base_mode, 0);
  EXPECT_EQ(d->custom_mode, 0u);
  EXPECT_EQ(d->system_status, 4);
  EXPECT_EQ(d->mavlink_version, 3);
  EXPECT_FALSE(m.as<SetMode>());
}

TEST(MavlinkGolden, SetMode) {
  SetMode sm;
  sm.target_system = 1;
  sm.base_mode = 1;
  sm.custom_mode = 4;
  EXPECT_EQ(encodeHex(sm, 1), kSetMode);
  const auto d = parseOne(kSetMode).as<SetMode>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->target_system, 1);
  EXPECT_EQ(d->base_mode, 1);
  EXPECT_EQ(d->custom_mode, 4u);
}

TEST(MavlinkGolden, CommandLongArmTruncatedTo32) {
  CommandLong c;
  c.command = 400;
  c.param1 = 1;
  c.target_system = 1;
  c.target_component = 1;
  EXPECT_EQ(encodeHex(c, 2), kArm);
  const Message m = parseOne(kArm);
  EXPECT_EQ(m.len, 32);  // confirmation = 0 truncated
  const auto d = m.as<CommandLong>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->command, 400);
  EXPECT_EQ(d->param1, 1.0f);
  EXPECT_EQ(d->param2, 0.0f);
  EXPECT_EQ(d->target_system, 1);
  EXPECT_EQ(d->target_component, 1);
  EXPECT_EQ(d->confirmation, 0);
}

TEST(MavlinkGolden, CommandLongTakeoff) {
  CommandLong c;
  c.command = 22;
  c.param7 = 2.5f;
  c.target_system = 1;
  c.target_component = 1;
  EXPECT_EQ(encodeHex(c, 3), kTakeoff);
  const auto d = parseOne(kTakeoff).as<CommandLong>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->command, 22);
  EXPECT_EQ(d->param7, 2.5f);
  EXPECT_EQ(d->param1, 0.0f);
}

TEST(MavlinkGolden, SetPositionTargetLocalNed) {
  SetPositionTargetLocalNed t;
  t.time_boot_ms = 1000;
  t.target_system = 1;
  t.target_component = 1;
  t.coordinate_frame = 1;
  t.type_mask = 3576;
  t.x = 1;
  t.y = 2;
  t.z = -3;
  EXPECT_EQ(encodeHex(t, 4), kSetTarget);
  const Message m = parseOne(kSetTarget);
  EXPECT_EQ(m.len, 53);
  const auto d = m.as<SetPositionTargetLocalNed>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->time_boot_ms, 1000u);
  EXPECT_EQ(d->type_mask, 3576);
  EXPECT_EQ(d->coordinate_frame, 1);
  EXPECT_EQ(d->x, 1.0f);
  EXPECT_EQ(d->y, 2.0f);
  EXPECT_EQ(d->z, -3.0f);
  EXPECT_EQ(d->yaw, 0.0f);
}

TEST(MavlinkGolden, VisionPositionEstimateTruncatedTo36) {
  VisionPositionEstimate v;
  v.usec = 123456789;
  v.x = 1;
  v.y = 2;
  v.z = -3;
  v.yaw = 0.5f;
  v.covariance[0] = std::nanf("");
  EXPECT_EQ(encodeHex(v, 5, 197), kVision);
  const Message m = parseOne(kVision);
  EXPECT_EQ(m.compid, 197);
  EXPECT_EQ(m.len, 36);
  const auto d = m.as<VisionPositionEstimate>();
  ASSERT_TRUE(d);
  EXPECT_EQ(d->usec, 123456789u);
  EXPECT_EQ(d->x, 1.0f);
  EXPECT_EQ(d->z, -3.0f);
  EXPECT_EQ(d->yaw, 0.5f);
  EXPECT_TRUE(std::isnan(d->covariance[0]));
  EXPECT_EQ(d->covariance[1], 0.0f);  // zero-filled
  EXPECT_EQ(d->reset_counter, 0);
}

TEST(MavlinkTruncation, KeepsAtLeastOneByte) {
  const std::uint8_t zeros[9] = {};
  EXPECT_EQ(truncatedLength(zeros), 1u);
  ExtendedSysState e;  // all zero
  FrameEncoder enc(1, 191);
  const Frame f = enc.encode(e);
  EXPECT_EQ(f.bytes[1], 1);
  Parser p;
  p.feed(f.view());
  Message m;
  ASSERT_TRUE(p.next(m));
  EXPECT_EQ(m.as<ExtendedSysState>()->landed_state, 0);
}

TEST(MavlinkTruncation, InteriorZerosKept) {
  CommandAck a;
  a.command = 400;
  a.result = 0;
  a.target_system = 1;  // last-but-one byte, so only target_component is cut
  FrameEncoder enc(1, 1);
  const Frame f = enc.encode(a);
  EXPECT_EQ(f.bytes[1], 9);
  Parser p;
  p.feed(f.view());
  Message m;
  ASSERT_TRUE(p.next(m));
  EXPECT_EQ(m.as<CommandAck>()->target_system, 1);
}

TEST(MavlinkRoundTrip, EveryMessageType) {
  // Fill every field with a distinct pattern, encode, parse, compare the payload bytes.
  forEachMessageType([](auto tag) {
    using M = typename decltype(tag)::type;
    std::array<std::uint8_t, kMaxPayloadLen> raw{};
    const auto& l = layoutOf<M>();
    for (std::size_t i = 0; i < l.len; ++i)
      raw[i] = static_cast<std::uint8_t>(i * 7 + 3);
    const M original = deserializePayload<M>(raw.data());
    FrameEncoder enc(42, 7);
    const Frame f = enc.encode(original);
    Parser p;
    p.feed(f.view());
    Message m;
    ASSERT_TRUE(p.next(m)) << l.name;
    const auto back = m.as<M>();
    ASSERT_TRUE(back) << l.name;
    std::array<std::uint8_t, kMaxPayloadLen> again{};
    serializePayload(*back, again.data());
    EXPECT_EQ(std::vector<std::uint8_t>(raw.begin(), raw.begin() + l.len),
              std::vector<std::uint8_t>(again.begin(), again.begin() + l.len))
        << l.name;
  });
}

TEST(MavlinkV1, ParsesMavlink1Frame) {
  // MAVLink 1 HEARTBEAT built by hand: FE len seq sys comp msgid payload crc.
  std::vector<std::uint8_t> f = {0xFE, 9, 7, 1, 1, 0, 4, 0, 0, 0, 2, 3, 0x81, 4, 3};
  std::uint16_t crc = crcAccumulate(std::span<const std::uint8_t>(f).subspan(1), kCrcInit);
  crc = crcAccumulate(std::uint8_t{50}, crc);
  f.push_back(static_cast<std::uint8_t>(crc));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  Parser p;
  p.feed(f);
  Message m;
  ASSERT_TRUE(p.next(m));
  EXPECT_EQ(m.version, 1);
  EXPECT_EQ(m.seq, 7);
  const auto hb = m.as<Heartbeat>();
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->custom_mode, 4u);
  EXPECT_EQ(hb->type, 2);
  EXPECT_EQ(hb->base_mode, 0x81);
  EXPECT_EQ(p.stats().frames_v1, 1u);
  // The same frame with one bit flipped is rejected.
  f[8] ^= 1;
  p.feed(f);
  EXPECT_FALSE(p.next(m));
  EXPECT_EQ(p.stats().bad_crc, 1u);
}
