#pragma once
// A checking MCAP reader for our own logs: walks the records in file order (as a streaming
// reader does), decompresses chunks (zstd, lz4 or none), verifies chunk CRCs and the summary
// CRC, and reports the first defect with its byte offset — a truncated file, a corrupted
// chunk — together with everything read before it. Used by `morphnav log-info` and the tests;
// Foxglove and @mcap/core are the readers people use.
//
// Bounded: a chunk that claims more than `max_chunk_bytes` uncompressed is refused before
// anything is allocated.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace morphnav::bridge {

struct McapChannelInfo {
  std::string topic, message_encoding;
  std::uint16_t schema_id = 0;
};

struct McapMessageView {
  std::uint16_t channel_id = 0;
  std::uint64_t log_time_ns = 0;
  std::string_view data;
};

struct McapReadResult {
  bool ok = false;      ///< the whole file read without a defect, footer included
  std::string error;    ///< the first defect, naming its byte offset ("" when ok)
  bool footer = false;  ///< footer and trailing magic present
  std::map<std::uint16_t, std::string> schemas;  ///< id -> name
  std::map<std::uint16_t, McapChannelInfo> channels;
  std::map<std::uint16_t, std::uint64_t> message_counts;  ///< messages read, per channel
  std::uint64_t messages = 0;
  std::uint32_t chunks = 0;  ///< complete chunks read
  /// From the Statistics record (closed files only): what the writer says it wrote.
  std::optional<std::uint64_t> statistics_messages;
};

struct McapReadOptions {
  std::uint64_t max_chunk_bytes = 1ull << 30;
  std::function<void(const McapMessageView&)> on_message;
};

McapReadResult readMcap(std::string_view bytes, const McapReadOptions& options = {});
/// Reads the file (refused if it is not a regular file); errors name the path.
McapReadResult readMcapFile(const std::filesystem::path& path, const McapReadOptions& options = {});

}  // namespace morphnav::bridge
