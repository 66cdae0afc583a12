#pragma once
// MCAP primitive encoding shared by the writer and the reader: little-endian integers,
// u32-length-prefixed strings, record opcodes.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace morphnav::bridge::mcap {

inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i)
    b[i] = static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF);
  out.append(b, sizeof(T));
}
inline void putString(std::string& out, std::string_view s) {
  put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
/// opcode, u64 content length, content.
inline void putRecord(std::string& out, Opcode op, std::string_view content) {
  put<std::uint8_t>(out, op);
  put<std::uint64_t>(out, content.size());
  out.append(content);
}

template <typename T>
T get(const unsigned char* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<T>(v);
}

/// CRC-32 (IEEE 802.3, the one MCAP uses), continuing from `crc` (0 to start).
std::uint32_t crc32(std::uint32_t crc, std::string_view bytes);

}  // namespace morphnav::bridge::mcap
