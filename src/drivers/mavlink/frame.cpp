#include "drivers/mavlink/frame.hpp"

#include <algorithm>

#include "drivers/mavlink/crc.hpp"

namespace morphnav::drivers::mavlink {

std::size_t truncatedLength(std::span<const std::uint8_t> payload) {
  std::size_t len = payload.size();
  while (len > 1 && payload[len - 1] == 0)
    --len;
  return len;
}

Frame encodeFrame(std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid, std::uint32_t msgid,
                  std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                  const SigningKey* key, std::uint8_t link_id, std::uint64_t timestamp) {
  Frame f;
  payload = payload.first(std::min(payload.size(), kMaxPayloadLen));
  const std::size_t len = truncatedLength(payload);
  std::uint8_t* b = f.bytes.data();
  b[0] = kMagicV2;
  b[1] = static_cast<std::uint8_t>(len);
  b[2] = key ? kIncompatSigned : 0;
  b[3] = 0;
  b[4] = seq;
  b[5] = sysid;
  b[6] = compid;
  b[7] = static_cast<std::uint8_t>(msgid);
  b[8] = static_cast<std::uint8_t>(msgid >> 8);
  b[9] = static_cast<std::uint8_t>(msgid >> 16);
  std::copy_n(payload.begin(), len, b + kHeaderLenV2);
  std::uint16_t crc =
      crcAccumulate(std::span<const std::uint8_t>(b + 1, kHeaderLenV2 - 1 + len), kCrcInit);
  crc = crcAccumulate(crc_extra, crc);
  putLe<std::uint16_t>(b + kHeaderLenV2 + len, crc);
  f.size = kHeaderLenV2 + len + 2;
  if (key) {
    b[f.size] = link_id;
    std::uint64_t ts = std::min(timestamp, kTimestampMax);
    for (int i = 0; i < 6; ++i)
      b[f.size + 1 + i] = static_cast<std::uint8_t>(ts >> (8 * i));
    const Signature48 sig = computeSignature(*key, {b, f.size + 7});
    std::copy(sig.begin(), sig.end(), b + f.size + 7);
    f.size += kSignatureBlockLen;
  }
  return f;
}

void FrameEncoder::enableSigning(const SigningKey& key, std::uint8_t link_id) {
  key_ = key;
  link_id_ = link_id;
  signing_ = true;
}

Frame FrameEncoder::encodeRaw(std::uint32_t msgid, std::uint8_t crc_extra,
                              std::span<const std::uint8_t> payload, std::uint64_t timestamp) {
  std::uint64_t ts = 0;
  if (signing_) {
    ts = std::max(timestamp, last_timestamp_ + 1);
    last_timestamp_ = ts;
  }
  return encodeFrame(seq_++, sysid_, compid_, msgid, crc_extra, payload, signing_ ? &key_ : nullptr,
                     link_id_, ts);
}

}  // namespace morphnav::drivers::mavlink
