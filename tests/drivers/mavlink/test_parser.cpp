// Parser robustness: garbage between frames, split and truncated frames, bad CRC, unknown ids,
// unknown incompat flags. Everything is counted; nothing crashes.
#include <gtest/gtest.h>

#include <random>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/parser.hpp"

using namespace morphnav::drivers::mavlink;

namespace {
std::vector<Frame> sampleFrames(int n) {
  FrameEncoder enc(1, 1);
  std::vector<Frame> frames;
  for (int i = 0; i < n; ++i) {
    LocalPositionNed lp;
    lp.time_boot_ms = static_cast<std::uint32_t>(i);
    lp.x = static_cast<float>(i + 1);  // non-zero payload: no truncation to 1 byte
    frames.push_back(enc.encode(lp));
  }
  return frames;
}

std::vector<Message> drain(Parser& p) {
  std::vector<Message> out;
  Message m;
  while (p.next(m))
    out.push_back(m);
  return out;
}
}  // namespace

TEST(MavlinkParser, RandomGarbageBetweenFrames) {
  std::mt19937 rng(7);
  std::vector<std::uint8_t> stream;
  const auto frames = sampleFrames(200);
  for (const Frame& f : frames) {
    const int garbage = static_cast<int>(rng() % 40);
    for (int i = 0; i < garbage; ++i) {
      // Bias towards start markers so that false starts really happen.
      const std::uint32_t r = rng();
      stream.push_back(r % 5 == 0 ? 0xFD : (r % 7 == 0 ? 0xFE : static_cast<std::uint8_t>(r)));
    }
    stream.insert(stream.end(), f.bytes.begin(), f.bytes.begin() + f.size);
  }
  // A false start marker near the end waits for up to one frame length of bytes before it can
  // be rejected; trailing idle bytes flush it (on a live link the next frames do that).
  stream.insert(stream.end(), kMaxFrameLen, std::uint8_t{0x55});
  Parser p;
  std::vector<Message> got;
  // Feed in random chunk sizes.
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 64, stream.size() - i);
    p.feed({stream.data() + i, n});
    i += n;
    for (auto& m : drain(p))
      got.push_back(m);
  }
  // A false 0xFD can hide a real frame start only if the bytes after it pass the CRC, which
  // the CRC makes negligible; so every frame is found, in order.
  ASSERT_EQ(got.size(), frames.size());
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_EQ(got[i].as<LocalPositionNed>()->time_boot_ms, i);
  EXPECT_GT(p.stats().bytes_discarded, 0u);
  EXPECT_GT(p.stats().unknown_msgid + p.stats().bad_crc + p.stats().incompat_flags, 0u);
  EXPECT_EQ(p.stats().frames(), frames.size());
}

TEST(MavlinkParser, TruncatedFrameThenRecovery) {
  const auto frames = sampleFrames(2);
  Parser p;
  // First frame cut short, then the next full frame: the broken one fails CRC, the next parses.
  p.feed({frames[0].bytes.data(), frames[0].size - 5});
  Message m;
  EXPECT_FALSE(p.next(m));
  EXPECT_GT(p.pending(), 0u);
  p.feed(frames[1].view());
  const auto got = drain(p);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].as<LocalPositionNed>()->time_boot_ms, 1u);
  EXPECT_GE(p.stats().dropped(), 1u);
}

TEST(MavlinkParser, ByteByByte) {
  const auto frames = sampleFrames(5);
  Parser p;
  int n = 0;
  for (const Frame& f : frames)
    for (std::size_t i = 0; i < f.size; ++i)
      p.parse({&f.bytes[i], 1}, [&](const Message&) { ++n; });
  EXPECT_EQ(n, 5);
  EXPECT_EQ(p.stats().dropped(), 0u);
  EXPECT_EQ(p.stats().seq_lost, 0u);
}

TEST(MavlinkParser, BadCrcCounted) {
  auto frames = sampleFrames(3);
  frames[1].bytes[12] ^= 0x40;  // payload bit flip
  Parser p;
  for (const Frame& f : frames)
    p.feed(f.view());
  EXPECT_EQ(drain(p).size(), 2u);
  EXPECT_EQ(p.stats().bad_crc, 1u);
  EXPECT_EQ(p.stats().seq_lost, 1u);  // seq 1 never arrived
}

TEST(MavlinkParser, UnknownMessageIdCounted) {
  // A well-formed frame with an id we do not know (crc cannot be checked without CRC_EXTRA).
  const std::uint8_t payload[4] = {1, 2, 3, 4};
  const Frame unknown = encodeFrame(0, 1, 1, 0x123456, 0, payload);
  const auto good = sampleFrames(1);
  Parser p;
  p.feed(unknown.view());
  p.feed(good[0].view());
  EXPECT_EQ(drain(p).size(), 1u);
  EXPECT_EQ(p.stats().unknown_msgid, 1u);
}

TEST(MavlinkParser, UnknownIncompatFlagDropped) {
  auto frames = sampleFrames(2);
  frames[0].bytes[2] = 0x02;  // unknown incompat bit
  Parser p;
  p.feed(frames[0].view());
  p.feed(frames[1].view());
  EXPECT_EQ(drain(p).size(), 1u);
  EXPECT_EQ(p.stats().incompat_flags, 1u);
}

TEST(MavlinkParser, LongerPayloadThanKnownIsAccepted) {
  // A newer dialect may send more extension bytes; we decode what we know.
  std::array<std::uint8_t, 255> payload{};
  ExtendedSysState e;
  e.landed_state = 2;
  serializePayload(e, payload.data());
  payload[5] = 9;  // beyond our 2-byte layout
  const Frame f = encodeFrame(0, 1, 1, ExtendedSysState::kId,
                              layoutOf<ExtendedSysState>().crc_extra, {payload.data(), 6});
  Parser p;
  p.feed(f.view());
  Message m;
  ASSERT_TRUE(p.next(m));
  EXPECT_EQ(m.as<ExtendedSysState>()->landed_state, 2);
}

TEST(MavlinkParser, PureNoiseNeverYieldsOrCrashes) {
  std::mt19937 rng(123);
  Parser p;
  std::vector<std::uint8_t> noise(1 << 16);
  for (auto& b : noise)
    b = static_cast<std::uint8_t>(rng());
  p.feed(noise);
  const auto got = drain(p);
  EXPECT_LE(got.size(), 1u);  // a 16-bit CRC lets a random frame through ~1 in 65536 tries
  EXPECT_LT(p.pending(), kMaxFrameLen);
  EXPECT_EQ(p.stats().bytes_in, noise.size());
}
