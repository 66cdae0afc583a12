#pragma once
// Streaming MAVLink parser (v2 and v1). Bytes go in with feed(); next() yields accepted frames.
// It resynchronises after garbage by rescanning from the byte after a rejected start marker,
// so a real frame hidden behind a false 0xFD is still found. Every rejection is counted.

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "drivers/mavlink/frame.hpp"
#include "drivers/mavlink/signing.hpp"

namespace morphnav::drivers::mavlink {

struct ParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t frames_v2 = 0;
  std::uint64_t frames_v1 = 0;
  std::uint64_t signed_ok = 0;        ///< signed frames whose signature we verified
  std::uint64_t bytes_discarded = 0;  ///< garbage and bytes of rejected frames
  std::uint64_t bad_crc = 0;
  std::uint64_t unknown_msgid = 0;
  std::uint64_t incompat_flags = 0;  ///< unknown incompat_flags bits
  std::uint64_t bad_signature = 0;
  std::uint64_t replayed = 0;           ///< timestamp not above the stream's last one
  std::uint64_t too_old = 0;            ///< timestamp older than local time - 1 min
  std::uint64_t unsigned_rejected = 0;  ///< unsigned frame while signatures are required
  std::uint64_t seq_lost = 0;           ///< frames missing according to sequence numbers

  std::uint64_t frames() const { return frames_v1 + frames_v2; }
  std::uint64_t dropped() const {
    return bad_crc + unknown_msgid + incompat_flags + bad_signature + replayed + too_old +
           unsigned_rejected;
  }
};

class Parser {
 public:
  /// Verify signatures with `key`; when `require_signed`, unsigned frames are dropped.
  void setSigning(const SigningKey& key, bool require_signed = true);
  void clearSigning() { key_.reset(); }
  /// Our own current signing time (10 us units since 2015); feeds the too-old rule.
  void setLocalTimestamp(std::uint64_t ts) { replay_.advanceLocalTime(ts); }

  void feed(std::span<const std::uint8_t> data);
  /// Next accepted frame, or false when more bytes are needed.
  bool next(Message& out);
  /// Convenience: feed and call `on_message(const Message&)` for each accepted frame.
  template <class F>
  void parse(std::span<const std::uint8_t> data, F&& on_message) {
    feed(data);
    while (next(scratch_))
      on_message(scratch_);
  }

  const ParserStats& stats() const { return stats_; }
  /// Bytes buffered while waiting for the rest of a frame.
  std::size_t pending() const { return buf_.size() - head_; }

 private:
  enum class Step { kNeedMore, kDropByte, kDropFrame, kAccept };
  Step tryV2(const std::uint8_t* p, std::size_t avail, Message& out, std::size_t& total);
  Step tryV1(const std::uint8_t* p, std::size_t avail, Message& out, std::size_t& total);
  Step checkSignature(const std::uint8_t* p, std::size_t frame_len, Message& out);
  void trackSequence(const Message& m);
  void compact();

  std::vector<std::uint8_t> buf_;
  std::size_t head_ = 0;
  ParserStats stats_;
  std::optional<SigningKey> key_;
  bool require_signed_ = true;
  ReplayGuard replay_;
  std::unordered_map<std::uint16_t, std::uint8_t> last_seq_;
  Message scratch_;
};

}  // namespace morphnav::drivers::mavlink
