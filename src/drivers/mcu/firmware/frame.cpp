#include "drivers/mcu/firmware/frame.hpp"

#include "drivers/mcu/firmware/cobs.hpp"
#include "drivers/mcu/firmware/crc16.hpp"

namespace morphnav::drivers::mcu {

size_t encodeFrame(MsgType type, uint8_t seq, const uint8_t* payload, size_t n, uint8_t* out,
                   size_t cap) {
  if (n > kMaxPayload || (n > 0 && payload == nullptr)) return 0;
  uint8_t packet[kMaxPacket];
  packet[0] = kProtocolVersion;
  packet[1] = static_cast<uint8_t>(type);
  packet[2] = seq;
  for (size_t i = 0; i < n; ++i)
    packet[kHeaderSize + i] = payload[i];
  const size_t body = kHeaderSize + n;
  const uint16_t crc = crc16(packet, body);
  packet[body] = static_cast<uint8_t>(crc);
  packet[body + 1] = static_cast<uint8_t>(crc >> 8);
  if (cap == 0) return 0;
  const size_t encoded = cobsEncode(packet, body + kCrcSize, out, cap - 1);
  if (encoded == 0) return 0;
  out[encoded] = 0x00;
  return encoded + 1;
}

FrameDecoder::Result FrameDecoder::push(uint8_t byte) {
  if (byte != 0x00) {
    if (len_ < sizeof buf_) {
      buf_[len_++] = byte;
    } else {
      overflow_ = true;  // keep counting nothing more; the frame is rejected at its delimiter
      ++stats_.bytes_discarded;
    }
    return Result::kNone;
  }
  return finishFrame();
}

FrameDecoder::Result FrameDecoder::reject(uint32_t& counter, size_t bytes) {
  ++counter;
  stats_.bytes_discarded += static_cast<uint32_t>(bytes);
  out_of_sync_ = true;
  len_ = 0;
  overflow_ = false;
  return Result::kRejected;
}

FrameDecoder::Result FrameDecoder::finishFrame() {
  if (len_ == 0 && !overflow_) return Result::kNone;  // empty frame: delimiter run, ignored
  if (overflow_) return reject(stats_.length_errors, len_);
  const size_t raw = len_;
  const size_t n = cobsDecode(buf_, len_, buf_, sizeof buf_);  // in place
  if (n == 0) return reject(stats_.cobs_errors, raw);
  if (n < kHeaderSize + kCrcSize || n > kMaxPacket) return reject(stats_.length_errors, raw);
  const size_t body = n - kCrcSize;
  const uint16_t got = static_cast<uint16_t>(buf_[body] | (buf_[body + 1] << 8));
  if (crc16(buf_, body) != got) return reject(stats_.crc_errors, raw);
  if (buf_[0] != kProtocolVersion) return reject(stats_.version_errors, raw);
  packet_.version = buf_[0];
  packet_.type = static_cast<MsgType>(buf_[1]);
  packet_.seq = buf_[2];
  packet_.payload = buf_ + kHeaderSize;
  packet_.payload_size = body - kHeaderSize;
  ++stats_.frames_ok;
  if (out_of_sync_) {
    ++stats_.resyncs;
    out_of_sync_ = false;
  }
  len_ = 0;
  return Result::kPacket;
}

}  // namespace morphnav::drivers::mcu
