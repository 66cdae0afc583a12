#pragma once
// MAVLink 2 message signing: 13-byte block = link_id, 48-bit timestamp (10 us units since
// 2015-01-01), first 48 bits of SHA-256(key + header + payload + crc + link_id + timestamp).
// SHA-256 comes from Debian's libcrypto (OpenSSL).

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string_view>

namespace morphnav::drivers::mavlink {

using SigningKey = std::array<std::uint8_t, 32>;
using Signature48 = std::array<std::uint8_t, 6>;

constexpr std::size_t kSignatureBlockLen = 13;
constexpr std::uint64_t kSigningEpochUnixS = 1420070400;  // 2015-01-01T00:00:00Z
constexpr std::uint64_t kTimestampMax = (std::uint64_t{1} << 48) - 1;
/// A signed packet more than this (10 us units, = 1 min) older than the local time is rejected.
constexpr std::uint64_t kTimestampWindow = 6'000'000;

/// Signing timestamp (10 us units since 2015-01-01) for a unix time in seconds.
std::uint64_t signingTimestampFromUnix(double unix_s);

/// Key from a passphrase as Mission Planner / node-mavlink make it: SHA-256(passphrase).
SigningKey keyFromPassphrase(std::string_view passphrase);

/// Signature of `signed_part` = frame bytes from the magic byte up to and including the 6-byte
/// timestamp of the signature block (i.e. everything except the 6 signature bytes).
Signature48 computeSignature(const SigningKey& key, std::span<const std::uint8_t> signed_part);

/// Timestamp rules on the receiving side: per (link, sysid, compid) stream, timestamps must rise
/// strictly; any packet older than the local time minus the window is rejected.
class ReplayGuard {
 public:
  enum class Verdict { kOk, kReplayed, kTooOld };
  /// Checks and, when kOk, records the timestamp.
  Verdict check(std::uint8_t link_id, std::uint8_t sysid, std::uint8_t compid,
                std::uint64_t timestamp);
  /// Raises the local time (e.g. from our own clock); it never goes backwards.
  void advanceLocalTime(std::uint64_t timestamp);
  std::uint64_t localTime() const { return local_; }

 private:
  static constexpr std::size_t kMaxStreams = 1024;
  std::map<std::uint32_t, std::uint64_t> last_;
  std::uint64_t local_ = 0;
};

}  // namespace morphnav::drivers::mavlink
