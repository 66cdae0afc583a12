#pragma once
// A small MCAP writer (https://mcap.dev/spec, format version 0): header, schemas, channels,
// zstd-compressed chunks with their message indexes, data end, summary (schemas, channels,
// statistics, chunk indexes), summary offsets and footer. Written by us because no C++ MCAP
// package is in Debian 12; the test suite reads the files back with the independent npm reader
// (@mcap/core) and with our own McapReader.
//
// Crash safety: schema and channel records go to the file at once, messages into the open
// chunk, and a chunk is written (and the file flushed) when it reaches `chunk_bytes` or when
// flush() is called. A process killed mid-run leaves a file that a streaming reader reads up
// to its last complete chunk; only close() writes the summary and footer.
//
// Performance: one zstd call per chunk (level 3: about 5-10x smaller JSON for ~1 ms per
// 256 KiB on this machine); message records are copied once into the chunk buffer.
//
//   McapWriter w("run/log.mcap");
//   const auto s = w.addSchema("foxglove.PoseInFrame", "jsonschema", schema_text);
//   const auto c = w.addChannel("/pose", s, "json");
//   w.write(c, t_ns, json_text);
//   w.close();

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace morphnav::bridge {

struct McapWriterOptions {
  std::size_t chunk_bytes = 256 * 1024;  ///< uncompressed size at which a chunk is written
  int zstd_level = 3;
  std::string profile;  ///< Header.profile ("" = no well-known profile)
};

class McapWriter {
 public:
  /// Creates (truncates) `path`. Throws std::runtime_error naming the path when it cannot.
  explicit McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  ~McapWriter();  ///< closes the file (summary and footer) if close() was not called
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t addChannel(std::string_view topic, std::uint16_t schema_id,
                           std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Log time = publish time = `log_time_ns`. Times should not decrease (message indexes and
  /// chunk time ranges assume it; an earlier time is clamped to the newest one written).
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::string_view data);
  /// Writes the open chunk (if any) and flushes the file.
  void flush();
  /// Writes the last chunk, the summary and the footer. Throws std::runtime_error on a write
  /// error (disk full): a file without its footer is still readable by a streaming reader.
  void close();

  std::uint64_t messageCount() const { return message_count_; }
  std::uint64_t messageCount(std::uint16_t channel_id) const {
    const auto it = channel_counts_.find(channel_id);
    return it == channel_counts_.end() ? 0 : it->second;
  }
  std::size_t schemaCount() const { return schema_records_.size(); }
  std::uint32_t chunkCount() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }
  std::uint64_t bytesWritten() const { return offset_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, chunk_offset, chunk_length, index_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t compressed_size, uncompressed_size;
  };
  void writeFile(const std::string& bytes);
  void writeChunk();

  std::filesystem::path path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;
  bool closed_ = false;
  std::vector<std::string> schema_records_, channel_records_;  // repeated in the summary
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  // The open chunk.
  std::string chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::vector<ChunkIndex> chunk_indexes_;
};

}  // namespace morphnav::bridge
