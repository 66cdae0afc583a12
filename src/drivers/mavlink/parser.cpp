#include "drivers/mavlink/parser.hpp"

#include <algorithm>
#include <cstring>

#include "drivers/mavlink/crc.hpp"
#include "drivers/mavlink/registry.hpp"

namespace morphnav::drivers::mavlink {

void Parser::setSigning(const SigningKey& key, bool require_signed) {
  key_ = key;
  require_signed_ = require_signed;
}

void Parser::feed(std::span<const std::uint8_t> data) {
  stats_.bytes_in += data.size();
  compact();
  buf_.insert(buf_.end(), data.begin(), data.end());
}

void Parser::compact() {
  if (head_ == 0) return;
  if (head_ >= buf_.size()) {
    buf_.clear();
  } else {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(head_));
  }
  head_ = 0;
}

bool Parser::next(Message& out) {
  while (head_ < buf_.size()) {
    const std::uint8_t* p = buf_.data() + head_;
    const std::size_t avail = buf_.size() - head_;
    if (p[0] != kMagicV2 && p[0] != kMagicV1) {
      // Skip to the next possible start marker.
      std::size_t skip = 1;
      while (skip < avail && p[skip] != kMagicV2 && p[skip] != kMagicV1)
        ++skip;
      stats_.bytes_discarded += skip;
      head_ += skip;
      continue;
    }
    std::size_t total = 0;
    const Step step = p[0] == kMagicV2 ? tryV2(p, avail, out, total) : tryV1(p, avail, out, total);
    switch (step) {
      case Step::kNeedMore:
        return false;
      case Step::kDropByte:
        stats_.bytes_discarded += 1;
        head_ += 1;
        break;
      case Step::kDropFrame:
        stats_.bytes_discarded += total;
        head_ += total;
        break;
      case Step::kAccept:
        head_ += total;
        trackSequence(out);
        return true;
    }
  }
  return false;
}

Parser::Step Parser::tryV2(const std::uint8_t* p, std::size_t avail, Message& out,
                           std::size_t& total) {
  if (avail < kHeaderLenV2) return Step::kNeedMore;
  const std::uint8_t len = p[1];
  const std::uint8_t incompat = p[2];
  if ((incompat & ~kIncompatSigned) != 0) {
    ++stats_.incompat_flags;
    return Step::kDropByte;
  }
  const std::uint32_t msgid = p[7] | (std::uint32_t{p[8]} << 8) | (std::uint32_t{p[9]} << 16);
  const MessageLayout* layout = findLayout(msgid);
  if (!layout) {
    ++stats_.unknown_msgid;
    return Step::kDropByte;
  }
  const bool is_signed = (incompat & kIncompatSigned) != 0;
  const std::size_t frame_len = kHeaderLenV2 + len + 2;
  total = frame_len + (is_signed ? kSignatureBlockLen : 0);
  if (avail < total) return Step::kNeedMore;
  std::uint16_t crc = crcAccumulate({p + 1, kHeaderLenV2 - 1 + len}, kCrcInit);
  crc = crcAccumulate(layout->crc_extra, crc);
  if (crc != getLe<std::uint16_t>(p + kHeaderLenV2 + len)) {
    ++stats_.bad_crc;
    return Step::kDropByte;
  }
  out.version = 2;
  out.incompat_flags = incompat;
  out.compat_flags = p[3];
  out.seq = p[4];
  out.sysid = p[5];
  out.compid = p[6];
  out.msgid = msgid;
  out.len = len;
  out.is_signed = is_signed;
  out.signature_verified = false;
  out.link_id = 0;
  out.timestamp = 0;
  if (is_signed) {
    const std::uint8_t* s = p + frame_len;
    out.link_id = s[0];
    for (int i = 5; i >= 0; --i)
      out.timestamp = (out.timestamp << 8) | s[1 + i];
    if (key_) {
      const Step v = checkSignature(p, frame_len, out);
      if (v != Step::kAccept) return v;
    }
  } else if (key_ && require_signed_) {
    ++stats_.unsigned_rejected;
    return Step::kDropFrame;
  }
  std::memcpy(out.payload.data(), p + kHeaderLenV2, len);
  std::fill(out.payload.begin() + len, out.payload.end(), std::uint8_t{0});
  ++stats_.frames_v2;
  return Step::kAccept;
}

Parser::Step Parser::checkSignature(const std::uint8_t* p, std::size_t frame_len, Message& out) {
  const Signature48 expected = computeSignature(*key_, {p, frame_len + 7});
  if (!std::equal(expected.begin(), expected.end(), p + frame_len + 7)) {
    ++stats_.bad_signature;
    return Step::kDropFrame;
  }
  switch (replay_.check(out.link_id, out.sysid, out.compid, out.timestamp)) {
    case ReplayGuard::Verdict::kReplayed:
      ++stats_.replayed;
      return Step::kDropFrame;
    case ReplayGuard::Verdict::kTooOld:
      ++stats_.too_old;
      return Step::kDropFrame;
    case ReplayGuard::Verdict::kOk:
      break;
  }
  out.signature_verified = true;
  ++stats_.signed_ok;
  return Step::kAccept;
}

Parser::Step Parser::tryV1(const std::uint8_t* p, std::size_t avail, Message& out,
                           std::size_t& total) {
  if (avail < kHeaderLenV1) return Step::kNeedMore;
  const std::uint8_t len = p[1];
  const MessageLayout* layout = findLayout(p[5]);
  if (!layout) {
    ++stats_.unknown_msgid;
    return Step::kDropByte;
  }
  total = kHeaderLenV1 + len + 2;
  if (avail < total) return Step::kNeedMore;
  std::uint16_t crc = crcAccumulate({p + 1, kHeaderLenV1 - 1 + len}, kCrcInit);
  crc = crcAccumulate(layout->crc_extra, crc);
  if (crc != getLe<std::uint16_t>(p + kHeaderLenV1 + len)) {
    ++stats_.bad_crc;
    return Step::kDropByte;
  }
  if (key_ && require_signed_) {  // MAVLink 1 cannot be signed
    ++stats_.unsigned_rejected;
    return Step::kDropFrame;
  }
  out = Message{};
  out.version = 1;
  out.seq = p[2];
  out.sysid = p[3];
  out.compid = p[4];
  out.msgid = p[5];
  out.len = len;
  std::memcpy(out.payload.data(), p + kHeaderLenV1, len);
  ++stats_.frames_v1;
  return Step::kAccept;
}

void Parser::trackSequence(const Message& m) {
  const std::uint16_t key = static_cast<std::uint16_t>((m.sysid << 8) | m.compid);
  auto [it, inserted] = last_seq_.try_emplace(key, m.seq);
  if (!inserted) {
    const std::uint8_t gap = static_cast<std::uint8_t>(m.seq - it->second - 1);
    if (gap < 128) stats_.seq_lost += gap;  // larger "gaps" are reorders or restarts
    it->second = m.seq;
  }
}

}  // namespace morphnav::drivers::mavlink
