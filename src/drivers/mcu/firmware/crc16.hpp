#pragma once
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, xorout 0; check("123456789") =
// 0x29B1). Written here because no Debian package provides a freestanding CRC for the MCU.

#include <stddef.h>
#include <stdint.h>

namespace morphnav::drivers::mcu {

inline constexpr uint16_t kCrcInit = 0xFFFF;

/// Continues a CRC over `size` bytes; start with kCrcInit.
uint16_t crc16Update(uint16_t crc, const uint8_t* data, size_t size);

inline uint16_t crc16(const uint8_t* data, size_t size) {
  return crc16Update(kCrcInit, data, size);
}

}  // namespace morphnav::drivers::mcu
