#include "bridge/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>

#include "bridge/mcap_records.hpp"

namespace morphnav::bridge {

namespace mcap {
std::uint32_t crc32(std::uint32_t crc, std::string_view bytes) {
  // zlib's crc32 is the IEEE polynomial MCAP specifies; it takes at most uInt bytes a call.
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left = bytes.size();
  uLong c = crc;
  while (left > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    c = ::crc32(c, p, n);
    p += n;
    left -= n;
  }
  return static_cast<std::uint32_t>(c);
}
}  // namespace mcap

using namespace mcap;

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot create " + path.string());
  std::string head(kMagic);
  std::string header;
  putString(header, options_.profile);
  putString(header, "morphnav");
  putRecord(head, kHeader, header);
  writeFile(head);
  std::fflush(file_);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw; close() reports
  }
}

void McapWriter::writeFile(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size())
    throw std::runtime_error("write error on " + path_.string());
  offset_ += bytes.size();
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding,
                                    std::string_view data) {
  // Schema ids start at 1 (0 means "no schema").
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  std::string c;
  put<std::uint16_t>(c, id);
  putString(c, name);
  putString(c, encoding);
  putString(c, data);
  std::string rec;
  putRecord(rec, kSchema, c);
  writeFile(rec);
  schema_records_.push_back(std::move(rec));
  return id;
}

std::uint16_t McapWriter::addChannel(std::string_view topic, std::uint16_t schema_id,
                                     std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  std::string c;
  put<std::uint16_t>(c, id);
  put<std::uint16_t>(c, schema_id);
  putString(c, topic);
  putString(c, message_encoding);
  std::string map;
  for (const auto& [k, v] : metadata) {
    putString(map, k);
    putString(map, v);
  }
  putString(c, map);
  std::string rec;
  putRecord(rec, kChannel, c);
  writeFile(rec);
  channel_records_.push_back(std::move(rec));
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data) {
  if (closed_) throw std::logic_error("McapWriter::write after close");
  if (channel_id >= channel_records_.size())
    throw std::invalid_argument("McapWriter::write: unknown channel");
  log_time_ns = std::max(log_time_ns, end_ns_);
  if (message_count_ == 0) start_ns_ = log_time_ns;
  end_ns_ = log_time_ns;
  if (chunk_.empty()) chunk_start_ns_ = log_time_ns;
  chunk_end_ns_ = log_time_ns;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  put<std::uint8_t>(chunk_, kMessage);
  put<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  put<std::uint16_t>(chunk_, channel_id);
  put<std::uint32_t>(chunk_, sequence_[channel_id]++);
  put<std::uint64_t>(chunk_, log_time_ns);
  put<std::uint64_t>(chunk_, log_time_ns);
  chunk_.append(data);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) writeChunk();
}

void McapWriter::writeChunk() {
  if (chunk_.empty()) return;
  std::string compressed(ZSTD_compressBound(chunk_.size()), '\0');
  const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(),
                                      chunk_.size(), options_.zstd_level);
  if (ZSTD_isError(n))
    throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n) + " writing " +
                             path_.string());
  compressed.resize(n);
  std::string c;
  put<std::uint64_t>(c, chunk_start_ns_);
  put<std::uint64_t>(c, chunk_end_ns_);
  put<std::uint64_t>(c, chunk_.size());
  put<std::uint32_t>(c, crc32(0, chunk_));
  putString(c, "zstd");
  put<std::uint64_t>(c, compressed.size());
  c += compressed;
  std::string out;
  putRecord(out, kChunk, c);
  ChunkIndex ix{chunk_start_ns_, chunk_end_ns_, offset_, out.size(), 0, {}, n, chunk_.size()};
  // One message index per channel, right after the chunk.
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m;
    put<std::uint16_t>(m, channel);
    put<std::uint32_t>(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      put<std::uint64_t>(m, t);
      put<std::uint64_t>(m, off);
    }
    ix.index_offsets[channel] = offset_ + out.size();
    const std::size_t before = out.size();
    putRecord(out, kMessageIndex, m);
    ix.index_length += out.size() - before;
  }
  writeFile(out);
  std::fflush(file_);
  chunk_indexes_.push_back(std::move(ix));
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::flush() {
  if (closed_) return;
  writeChunk();
  std::fflush(file_);
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  struct Closer {
    std::FILE*& f;
    ~Closer() {
      if (f) std::fclose(f);
      f = nullptr;
    }
  } closer{file_};
  writeChunk();
  std::string data_end;
  put<std::uint32_t>(data_end, 0);  // data section CRC: not computed (0 = not available)
  std::string rec;
  putRecord(rec, kDataEnd, data_end);
  writeFile(rec);

  // Summary: schemas, channels, statistics, chunk indexes, each group found by a summary offset.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::pair<Opcode, std::pair<std::uint64_t, std::uint64_t>>> groups;
  const auto group = [&](Opcode op, const auto& fill) {
    const std::uint64_t start = summary_start + summary.size();
    fill();
    const std::uint64_t length = summary_start + summary.size() - start;
    if (length > 0) groups.push_back({op, {start, length}});
  };
  group(kSchema, [&] {
    for (const auto& s : schema_records_)
      summary += s;
  });
  group(kChannel, [&] {
    for (const auto& s : channel_records_)
      summary += s;
  });
  group(kStatistics, [&] {
    std::string s;
    put<std::uint64_t>(s, message_count_);
    put<std::uint16_t>(s, static_cast<std::uint16_t>(schema_records_.size()));
    put<std::uint32_t>(s, static_cast<std::uint32_t>(channel_records_.size()));
    put<std::uint32_t>(s, 0);  // attachments
    put<std::uint32_t>(s, 0);  // metadata
    put<std::uint32_t>(s, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put<std::uint64_t>(s, start_ns_);
    put<std::uint64_t>(s, end_ns_);
    std::string counts;
    for (const auto& [ch, n] : channel_counts_) {
      put<std::uint16_t>(counts, ch);
      put<std::uint64_t>(counts, n);
    }
    putString(s, counts);
    putRecord(summary, kStatistics, s);
  });
  group(kChunkIndex, [&] {
    for (const auto& ix : chunk_indexes_) {
      std::string s;
      put<std::uint64_t>(s, ix.start_ns);
      put<std::uint64_t>(s, ix.end_ns);
      put<std::uint64_t>(s, ix.chunk_offset);
      put<std::uint64_t>(s, ix.chunk_length);
      std::string offsets;
      for (const auto& [ch, off] : ix.index_offsets) {
        put<std::uint16_t>(offsets, ch);
        put<std::uint64_t>(offsets, off);
      }
      putString(s, offsets);
      put<std::uint64_t>(s, ix.index_length);
      putString(s, "zstd");
      put<std::uint64_t>(s, ix.compressed_size);
      put<std::uint64_t>(s, ix.uncompressed_size);
      putRecord(summary, kChunkIndex, s);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, range] : groups) {
    std::string s;
    put<std::uint8_t>(s, op);
    put<std::uint64_t>(s, range.first);
    put<std::uint64_t>(s, range.second);
    putRecord(summary, kSummaryOffset, s);
  }
  // Footer; its CRC covers the summary and summary offset sections and the footer up to itself.
  std::string footer;
  put<std::uint8_t>(footer, kFooter);
  put<std::uint64_t>(footer, 8 + 8 + 4);
  put<std::uint64_t>(footer, summary_start);
  put<std::uint64_t>(footer, summary_offset_start);
  const std::uint32_t crc = crc32(crc32(0, summary), footer);
  put<std::uint32_t>(footer, crc);
  writeFile(summary + footer + std::string(kMagic));
  if (std::fflush(file_) != 0) throw std::runtime_error("write error on " + path_.string());
}

}  // namespace morphnav::bridge
