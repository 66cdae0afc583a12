#pragma once
// Framing: packet = [version][type][seq][payload...][crc16 LE] -> COBS -> 0x00 delimiter.
// FrameDecoder is a byte-at-a-time state machine with one fixed buffer: it never allocates,
// rejects anything malformed, counts why, and resynchronises at the next 0x00.

#include "drivers/mcu/firmware/messages.hpp"

namespace morphnav::drivers::mcu {

struct Packet {
  uint8_t version = 0;
  MsgType type = MsgType::kHeartbeat;
  uint8_t seq = 0;
  const uint8_t* payload = nullptr;  ///< points into the decoder; valid until the next push()
  size_t payload_size = 0;
};

/// Builds one complete frame (COBS body + 0x00) into `out`; returns its size, 0 if it does not
/// fit or the payload is longer than kMaxPayload.
size_t encodeFrame(MsgType type, uint8_t seq, const uint8_t* payload, size_t n, uint8_t* out,
                   size_t cap);

template <class Msg>
size_t encodeFrame(const Msg& msg, uint8_t seq, uint8_t* out, size_t cap) {
  uint8_t payload[kMaxPayload];
  const size_t n = encode(msg, payload, sizeof payload);
  return encodeFrame(msgTypeOf(msg), seq, payload, n, out, cap);
}

struct DecoderStats {
  uint32_t frames_ok = 0;
  uint32_t crc_errors = 0;
  uint32_t cobs_errors = 0;
  uint32_t length_errors = 0;   ///< shorter than a header + CRC, or longer than kMaxFrame
  uint32_t version_errors = 0;  ///< valid CRC, other protocol version: dropped
  uint32_t resyncs = 0;         ///< times a valid frame followed rejected bytes
  uint32_t bytes_discarded = 0;
  uint32_t rejected() const { return crc_errors + cobs_errors + length_errors + version_errors; }
};

class FrameDecoder {
 public:
  enum class Result : uint8_t { kNone, kPacket, kRejected };

  /// Feeds one byte. kPacket: packet() holds a new CRC-checked packet of this version.
  Result push(uint8_t byte);
  const Packet& packet() const { return packet_; }
  const DecoderStats& stats() const { return stats_; }

 private:
  Result finishFrame();
  Result reject(uint32_t& counter, size_t bytes);

  uint8_t buf_[kMaxFrame];
  size_t len_ = 0;
  bool overflow_ = false;
  bool out_of_sync_ = false;
  Packet packet_;
  DecoderStats stats_;
};

/// Counts frames missing between consecutive sequence numbers (uint8, wrapping).
class SequenceTracker {
 public:
  /// Returns how many frames were skipped before `seq` (0 for the first or an in-order frame).
  uint8_t observe(uint8_t seq) {
    const uint8_t missed = have_ ? static_cast<uint8_t>(seq - expected_) : 0;
    have_ = true;
    expected_ = static_cast<uint8_t>(seq + 1);
    if (missed != 0) {
      ++gaps_;
      lost_ += missed;
    }
    return missed;
  }
  void reset() { have_ = false; }
  uint32_t gaps() const { return gaps_; }  ///< gap events
  uint32_t lost() const { return lost_; }  ///< frames missing in total

 private:
  bool have_ = false;
  uint8_t expected_ = 0;
  uint32_t gaps_ = 0;
  uint32_t lost_ = 0;
};

}  // namespace morphnav::drivers::mcu
