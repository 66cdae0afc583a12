#include "bridge/mcap_reader.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <fstream>
#include <sstream>

#include "bridge/mcap_records.hpp"

namespace morphnav::bridge {

using namespace mcap;

namespace {

/// Bounds-checked cursor over one record's content.
class Cursor {
 public:
  Cursor(std::string_view s) : s_(s) {}
  template <typename T>
  bool read(T& v) {
    if (s_.size() - pos_ < sizeof(T)) return false;
    v = get<T>(reinterpret_cast<const unsigned char*>(s_.data() + pos_));
    pos_ += sizeof(T);
    return true;
  }
  bool readString(std::string_view& v) {
    std::uint32_t n = 0;
    if (!read(n) || s_.size() - pos_ < n) return false;
    v = s_.substr(pos_, n);
    pos_ += n;
    return true;
  }
  bool readBytes64(std::string_view& v) {
    std::uint64_t n = 0;
    if (!read(n) || s_.size() - pos_ < n) return false;
    v = s_.substr(pos_, n);
    pos_ += n;
    return true;
  }
  std::string_view rest() const { return s_.substr(pos_); }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

std::string at(std::uint64_t off) {
  return "at byte " + std::to_string(off);
}

bool decompress(std::string_view compression, std::string_view in, std::string& out,
                std::string& why) {
  if (compression.empty()) {
    out.assign(in);
    return true;
  }
  if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) return why = std::string("zstd: ") + ZSTD_getErrorName(n), false;
    if (n != out.size())
      return why = "decompressed " + std::to_string(n) + " bytes, header says " +
                   std::to_string(out.size()),
             false;
    return true;
  }
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      return why = "lz4: no context", false;
    std::size_t dst = out.size(), src = in.size();
    const std::size_t r = LZ4F_decompress(ctx, out.data(), &dst, in.data(), &src, nullptr);
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(r)) return why = std::string("lz4: ") + LZ4F_getErrorName(r), false;
    if (dst != out.size()) return why = "lz4: short chunk", false;
    return true;
  }
  why = "unknown compression '" + std::string(compression) + "'";
  return false;
}

class Walker {
 public:
  Walker(const McapReadOptions& o, McapReadResult& r) : opt_(o), r_(r) {}

  /// Records of `s` (the data section or a chunk's records); `base` = file offset of s[0] for
  /// messages (chunk records have none: `in_chunk`).
  bool walk(std::string_view s, std::uint64_t base, bool in_chunk) {
    std::size_t pos = 0;
    while (pos < s.size()) {
      const std::uint64_t off = base + pos;
      if (s.size() - pos < 9)
        return fail((in_chunk ? "chunk records end inside a record header "
                              : "truncated file: "
                                "a record header ") +
                    at(off));
      const auto op = static_cast<std::uint8_t>(s[pos]);
      const auto len =
          get<std::uint64_t>(reinterpret_cast<const unsigned char*>(s.data() + pos + 1));
      if (len > s.size() - pos - 9)
        return fail((in_chunk ? std::string("a record in a chunk overruns it ")
                              : "truncated file: " + opName(op) + " record of " +
                                    std::to_string(len) + " bytes ") +
                    at(off) + " (" + std::to_string(s.size() - pos - 9) + " left)");
      const std::string_view content = s.substr(pos + 9, len);
      pos += 9 + len;
      if (op == kFooter && !in_chunk) {
        footer_at_ = off;
        return true;
      }
      if (!record(op, content, off, in_chunk)) return false;
    }
    return true;
  }
  std::optional<std::uint64_t> footer_at_;

 private:
  static std::string opName(std::uint8_t op) {
    static const char* const kNames[] = {"",           "header",           "footer",
                                         "schema",     "channel",          "message",
                                         "chunk",      "message index",    "chunk index",
                                         "attachment", "attachment index", "statistics",
                                         "metadata",   "metadata index",   "summary offset",
                                         "data end"};
    return op < std::size(kNames) && op > 0 ? kNames[op] : "0x" + hex(op);
  }
  static std::string hex(unsigned v) {
    std::ostringstream o;
    o << std::hex << v;
    return o.str();
  }
  bool fail(const std::string& why) {
    r_.error = why;
    return false;
  }
  bool record(std::uint8_t op, std::string_view content, std::uint64_t off, bool in_chunk) {
    Cursor c(content);
    switch (op) {
      case kSchema: {
        std::uint16_t id = 0;
        std::string_view name, enc, data;
        if (!c.read(id) || !c.readString(name) || !c.readString(enc) || !c.readString(data))
          return fail("malformed schema record " + at(off));
        r_.schemas[id] = std::string(name);
        return true;
      }
      case kChannel: {
        std::uint16_t id = 0, schema = 0;
        std::string_view topic, enc, meta;
        if (!c.read(id) || !c.read(schema) || !c.readString(topic) || !c.readString(enc) ||
            !c.readString(meta))
          return fail("malformed channel record " + at(off));
        if (schema != 0 && !r_.schemas.count(schema))
          return fail("channel '" + std::string(topic) + "' names unknown schema " +
                      std::to_string(schema) + " " + at(off));
        r_.channels[id] = {std::string(topic), std::string(enc), schema};
        return true;
      }
      case kMessage: {
        McapMessageView m;
        std::uint32_t seq = 0;
        std::uint64_t publish = 0;
        if (!c.read(m.channel_id) || !c.read(seq) || !c.read(m.log_time_ns) || !c.read(publish))
          return fail("malformed message record " + at(off));
        if (!r_.channels.count(m.channel_id))
          return fail("message on unknown channel " + std::to_string(m.channel_id) + " " + at(off));
        m.data = c.rest();
        ++r_.messages;
        ++r_.message_counts[m.channel_id];
        if (opt_.on_message) opt_.on_message(m);
        return true;
      }
      case kChunk: {
        if (in_chunk) return fail("chunk inside a chunk " + at(off));
        std::uint64_t start = 0, end = 0, size = 0;
        std::uint32_t crc = 0;
        std::string_view compression, records;
        if (!c.read(start) || !c.read(end) || !c.read(size) || !c.read(crc) ||
            !c.readString(compression) || !c.readBytes64(records))
          return fail("malformed chunk record " + at(off));
        if (size > opt_.max_chunk_bytes)
          return fail("chunk " + at(off) + " claims " + std::to_string(size) +
                      " bytes uncompressed, over the limit of " +
                      std::to_string(opt_.max_chunk_bytes));
        std::string plain(size, '\0');
        std::string why;
        if (!decompress(compression, records, plain, why))
          return fail("corrupted chunk " + at(off) + ": " + why);
        if (crc != 0 && crc32(0, plain) != crc)
          return fail("corrupted chunk " + at(off) + ": CRC mismatch (stored " + hex(crc) +
                      ", computed " + hex(crc32(0, plain)) + ")");
        // Walk the chunk's records; messages count only when the whole chunk is good.
        McapReadResult saved = r_;
        if (!walk(plain, 0, true)) {
          const std::string e = r_.error;
          r_ = std::move(saved);
          return fail("corrupted chunk " + at(off) + ": " + e);
        }
        ++r_.chunks;
        return true;
      }
      case kStatistics: {
        std::uint64_t n = 0;
        if (!c.read(n)) return fail("malformed statistics record " + at(off));
        r_.statistics_messages = n;
        return true;
      }
      default:
        return true;  // header, indexes, attachments, metadata, data end, summary offsets
    }
  }
  const McapReadOptions& opt_;
  McapReadResult& r_;
};

}  // namespace

McapReadResult readMcap(std::string_view bytes, const McapReadOptions& options) {
  McapReadResult r;
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic) {
    r.error = "not an MCAP file (no leading magic)";
    return r;
  }
  Walker w(options, r);
  if (!w.walk(bytes.substr(kMagic.size()), kMagic.size(), false)) return r;
  if (!w.footer_at_) {
    r.error = "truncated file: no footer (a run that did not close its log); " +
              std::to_string(r.chunks) + " complete chunks read";
    return r;
  }
  const std::uint64_t f = *w.footer_at_;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < f + 9 + 20 + kMagic.size()) {
    r.error = "truncated file: the trailing magic after the footer " + at(f) + " is cut short";
    return r;
  }
  if (bytes.size() != f + 9 + 20 + kMagic.size() ||
      bytes.substr(bytes.size() - kMagic.size()) != kMagic) {
    r.error = "footer " + at(f) + " is not followed by the trailing magic at the end of the file";
    return r;
  }
  r.footer = true;
  const auto summary_start = get<std::uint64_t>(p + f + 9);
  const auto crc = get<std::uint32_t>(p + f + 9 + 16);
  if (summary_start != 0 && crc != 0) {
    if (summary_start > f) {
      r.error = "footer's summary start " + std::to_string(summary_start) + " is past the footer";
      return r;
    }
    const std::string_view covered = bytes.substr(summary_start, f + 9 + 16 - summary_start);
    if (crc32(0, covered) != crc) {
      r.error = "summary CRC mismatch (the summary section or the footer is corrupted)";
      return r;
    }
  }
  if (r.statistics_messages && *r.statistics_messages != r.messages) {
    r.error = "statistics say " + std::to_string(*r.statistics_messages) +
              " messages, the chunks hold " + std::to_string(r.messages);
    return r;
  }
  r.ok = true;
  return r;
}

McapReadResult readMcapFile(const std::filesystem::path& path, const McapReadOptions& options) {
  McapReadResult r;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    r.error = path.string() + ": not a regular file";
    return r;
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in) {
    r.error = path.string() + ": cannot read";
    return r;
  }
  const std::string bytes = ss.str();
  r = readMcap(bytes, options);
  if (!r.error.empty()) r.error = path.string() + ": " + r.error;
  return r;
}

}  // namespace morphnav::bridge
