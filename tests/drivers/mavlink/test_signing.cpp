// Message signing: round trip, wrong key, replayed and too-old timestamps, unsigned frames.
#include <gtest/gtest.h>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/messages.hpp"
#include "drivers/mavlink/parser.hpp"
#include "hex.hpp"

using namespace morphnav::drivers::mavlink;

namespace {
SigningKey testKey(std::uint8_t seed) {
  SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i)
    k[i] = static_cast<std::uint8_t>(seed + i);
  return k;
}
Frame signedHeartbeat(const SigningKey& key, std::uint8_t link, std::uint64_t ts,
                      std::uint8_t sysid = 1) {
  FrameEncoder enc(sysid, 191);
  enc.enableSigning(key, link);
  return enc.encode(Heartbeat{}, ts);
}
}  // namespace

TEST(MavlinkSigning, KnownSha256) {
  // SHA-256("") starts e3b0c442 98fc...; keyFromPassphrase is plain SHA-256.
  const SigningKey k = keyFromPassphrase("");
  EXPECT_EQ(morphnav::testing::toHex({k.data(), 6}), "e3b0c44298fc");
}

TEST(MavlinkSigning, RoundTrip) {
  const SigningKey key = testKey(1);
  const Frame f = signedHeartbeat(key, 3, 1'000'000);
  EXPECT_EQ(f.size, 12u + 9u + 13u);
  EXPECT_EQ(f.bytes[2], kIncompatSigned);
  Parser p;
  p.setSigning(key);
  p.feed(f.view());
  Message m;
  ASSERT_TRUE(p.next(m));
  EXPECT_TRUE(m.is_signed);
  EXPECT_TRUE(m.signature_verified);
  EXPECT_EQ(m.link_id, 3);
  EXPECT_EQ(m.timestamp, 1'000'000u);
  EXPECT_EQ(p.stats().signed_ok, 1u);
}

TEST(MavlinkSigning, WrongKeyRejected) {
  Parser p;
  p.setSigning(testKey(1));
  p.feed(signedHeartbeat(testKey(2), 0, 100).view());
  Message m;
  EXPECT_FALSE(p.next(m));
  EXPECT_EQ(p.stats().bad_signature, 1u);
}

TEST(MavlinkSigning, TamperedSignatureRejected) {
  Frame f = signedHeartbeat(testKey(1), 0, 100);
  f.bytes[f.size - 1] ^= 1;
  Parser p;
  p.setSigning(testKey(1));
  p.feed(f.view());
  Message m;
  EXPECT_FALSE(p.next(m));
  EXPECT_EQ(p.stats().bad_signature, 1u);
}

TEST(MavlinkSigning, ReplayedTimestampRejected) {
  const SigningKey key = testKey(1);
  const Frame f = signedHeartbeat(key, 0, 5000);
  Parser p;
  p.setSigning(key);
  p.feed(f.view());
  p.feed(f.view());                              // exact replay
  p.feed(signedHeartbeat(key, 0, 4999).view());  // older on the same stream
  p.feed(signedHeartbeat(key, 1, 4999).view());  // other link: its own stream, accepted
  p.feed(signedHeartbeat(key, 0, 5001).view());  // newer: accepted
  int n = 0;
  Message m;
  while (p.next(m))
    ++n;
  EXPECT_EQ(n, 3);
  EXPECT_EQ(p.stats().replayed, 2u);
}

TEST(MavlinkSigning, TooOldTimestampRejected) {
  const SigningKey key = testKey(1);
  Parser p;
  p.setSigning(key);
  p.feed(signedHeartbeat(key, 0, 10'000'000).view());
  // A new stream (sysid 2) whose timestamp is more than 1 min (6e6 units) behind local time.
  p.feed(signedHeartbeat(key, 0, 3'000'000, 2).view());
  // Within the window: accepted.
  p.feed(signedHeartbeat(key, 0, 5'000'000, 3).view());
  int n = 0;
  Message m;
  while (p.next(m))
    ++n;
  EXPECT_EQ(n, 2);
  EXPECT_EQ(p.stats().too_old, 1u);
}

TEST(MavlinkSigning, UnsignedRejectedWhenRequired) {
  FrameEncoder plain(1, 1);
  Parser strict;
  strict.setSigning(testKey(1), true);
  strict.feed(plain.encode(Heartbeat{}).view());
  Message m;
  EXPECT_FALSE(strict.next(m));
  EXPECT_EQ(strict.stats().unsigned_rejected, 1u);

  Parser lenient;
  lenient.setSigning(testKey(1), false);
  lenient.feed(plain.encode(Heartbeat{}).view());
  EXPECT_TRUE(lenient.next(m));
  EXPECT_FALSE(m.is_signed);
}

TEST(MavlinkSigning, WithoutKeySignedFramesPassUnverified) {
  Parser p;
  p.feed(signedHeartbeat(testKey(1), 0, 1).view());
  Message m;
  ASSERT_TRUE(p.next(m));
  EXPECT_TRUE(m.is_signed);
  EXPECT_FALSE(m.signature_verified);
}

TEST(MavlinkSigning, EncoderTimestampsRiseStrictly) {
  FrameEncoder enc(1, 1);
  enc.enableSigning(testKey(1), 0);
  const Frame a = enc.encode(Heartbeat{}, 100);
  const Frame b = enc.encode(Heartbeat{}, 100);  // same clock reading: bumped to 101
  Parser p;
  p.setSigning(testKey(1));
  p.feed(a.view());
  p.feed(b.view());
  Message m;
  ASSERT_TRUE(p.next(m));
  ASSERT_TRUE(p.next(m));
  EXPECT_EQ(m.timestamp, 101u);
}

TEST(MavlinkSigning, TimestampFromUnix) {
  EXPECT_EQ(signingTimestampFromUnix(1420070400.0 + 1.0), 100000u);
  EXPECT_EQ(signingTimestampFromUnix(0.0), 0u);
}
