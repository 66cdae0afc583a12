#pragma once
// MAVLink 2 frame encoding (with v2 zero truncation and optional signing) and the decoded
// message type the parser yields.
//
// Why our own codec: Debian ships no C++ MAVLink library (no c_library_v2 / MAVSDK package),
// and nothing is downloaded at build time; the message subset we need is small and
// table-driven (messages.hpp), and tests pin it to frames made by the reference C library.

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/mavlink/field_layout.hpp"
#include "drivers/mavlink/signing.hpp"

namespace morphnav::drivers::mavlink {

constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::uint8_t kMagicV1 = 0xFE;
constexpr std::size_t kHeaderLenV2 = 10;
constexpr std::size_t kHeaderLenV1 = 6;
constexpr std::size_t kMaxPayloadLen = 255;
constexpr std::size_t kMaxFrameLen = kHeaderLenV2 + kMaxPayloadLen + 2 + kSignatureBlockLen;
constexpr std::uint8_t kIncompatSigned = 0x01;

/// One encoded frame (no allocation).
struct Frame {
  std::array<std::uint8_t, kMaxFrameLen> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

/// Encodes a raw payload (full, untruncated) into a v2 frame; truncates trailing zeros.
/// With `key`, appends the signature block (link_id, timestamp).
Frame encodeFrame(std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid, std::uint32_t msgid,
                  std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                  const SigningKey* key = nullptr, std::uint8_t link_id = 0,
                  std::uint64_t timestamp = 0);

/// Length of a payload after MAVLink 2 zero truncation (at least 1).
std::size_t truncatedLength(std::span<const std::uint8_t> payload);

/// A sender (sysid, compid) with its sequence counter and optional signing.
class FrameEncoder {
 public:
  FrameEncoder(std::uint8_t sysid, std::uint8_t compid) : sysid_(sysid), compid_(compid) {}

  void enableSigning(const SigningKey& key, std::uint8_t link_id);
  void disableSigning() { signing_ = false; }
  bool signing() const { return signing_; }
  void setSequence(std::uint8_t seq) { seq_ = seq; }
  std::uint8_t sysid() const { return sysid_; }
  std::uint8_t compid() const { return compid_; }

  /// Encodes `m`; `timestamp` (10 us units since 2015) is used when signing, raised if needed
  /// so that our timestamps rise strictly.
  template <class M>
  Frame encode(const M& m, std::uint64_t timestamp = 0) {
    std::array<std::uint8_t, kMaxPayloadLen> payload{};
    const std::size_t len = serializePayload(m, payload.data());
    return encodeRaw(M::kId, layoutOf<M>().crc_extra, {payload.data(), len}, timestamp);
  }
  Frame encodeRaw(std::uint32_t msgid, std::uint8_t crc_extra,
                  std::span<const std::uint8_t> payload, std::uint64_t timestamp = 0);

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
  bool signing_ = false;
  SigningKey key_{};
  std::uint8_t link_id_ = 0;
  std::uint64_t last_timestamp_ = 0;
};

/// A frame accepted by the parser. The payload is zero-filled to 255 bytes, so typed decoding
/// of truncated (v2) or extension-less (v1) payloads reads zeros, as the protocol says.
struct Message {
  std::uint8_t version = 2;  ///< 1 or 2
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::uint8_t len = 0;  ///< payload bytes as received
  bool is_signed = false;
  bool signature_verified = false;  ///< checked against our key
  std::uint8_t link_id = 0;
  std::uint64_t timestamp = 0;
  std::array<std::uint8_t, kMaxPayloadLen> payload{};

  /// Typed view; nullopt when the id does not match.
  template <class M>
  std::optional<M> as() const {
    if (msgid != M::kId) return std::nullopt;
    return deserializePayload<M>(payload.data());
  }
};

}  // namespace morphnav::drivers::mavlink
