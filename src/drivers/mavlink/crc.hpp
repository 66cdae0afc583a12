#pragma once
// CRC-16/MCRF4XX (X.25) as MAVLink uses it: init 0xFFFF, no final XOR.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace morphnav::drivers::mavlink {

constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t crcAccumulate(std::uint8_t b, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(b ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8) ^
                                    (static_cast<std::uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

constexpr std::uint16_t crcAccumulate(std::span<const std::uint8_t> data, std::uint16_t crc) {
  for (std::uint8_t b : data)
    crc = crcAccumulate(b, crc);
  return crc;
}

constexpr std::uint16_t crcAccumulate(std::string_view s, std::uint16_t crc) {
  for (char c : s)
    crc = crcAccumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

}  // namespace morphnav::drivers::mavlink
