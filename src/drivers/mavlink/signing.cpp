#include "drivers/mavlink/signing.hpp"

#include <openssl/sha.h>

#include <algorithm>
#include <vector>

namespace morphnav::drivers::mavlink {

std::uint64_t signingTimestampFromUnix(double unix_s) {
  const double t = (unix_s - static_cast<double>(kSigningEpochUnixS)) * 1e5;
  if (!(t > 0)) return 0;
  return std::min<std::uint64_t>(static_cast<std::uint64_t>(t), kTimestampMax);
}

SigningKey keyFromPassphrase(std::string_view passphrase) {
  SigningKey key{};
  SHA256(reinterpret_cast<const unsigned char*>(passphrase.data()), passphrase.size(), key.data());
  return key;
}

Signature48 computeSignature(const SigningKey& key, std::span<const std::uint8_t> signed_part) {
  // One contiguous buffer: key (32) + at most 280 - 6 frame bytes; no allocation per frame.
  std::array<std::uint8_t, 32 + 280> buf{};
  const std::size_t n = std::min(signed_part.size(), buf.size() - key.size());
  std::copy(key.begin(), key.end(), buf.begin());
  std::copy_n(signed_part.begin(), n, buf.begin() + key.size());
  std::array<std::uint8_t, SHA256_DIGEST_LENGTH> digest{};
  SHA256(buf.data(), key.size() + n, digest.data());
  Signature48 sig{};
  std::copy_n(digest.begin(), sig.size(), sig.begin());
  return sig;
}

ReplayGuard::Verdict ReplayGuard::check(std::uint8_t link_id, std::uint8_t sysid,
                                        std::uint8_t compid, std::uint64_t timestamp) {
  const std::uint32_t key = (std::uint32_t{link_id} << 16) | (std::uint32_t{sysid} << 8) | compid;
  auto it = last_.find(key);
  if (it != last_.end() && timestamp <= it->second) return Verdict::kReplayed;
  if (local_ > kTimestampWindow && timestamp < local_ - kTimestampWindow) return Verdict::kTooOld;
  if (it == last_.end()) {
    if (last_.size() >= kMaxStreams) last_.erase(last_.begin());  // bounded memory
    last_.emplace(key, timestamp);
  } else {
    it->second = timestamp;
  }
  local_ = std::max(local_, timestamp);
  return Verdict::kOk;
}

void ReplayGuard::advanceLocalTime(std::uint64_t timestamp) {
  local_ = std::max(local_, timestamp);
}

}  // namespace morphnav::drivers::mavlink
