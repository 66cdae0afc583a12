#include "drivers/mcu/firmware/crc16.hpp"

namespace morphnav::drivers::mcu {
namespace {

// 512 bytes of flash on the Due; computed at compile time so there is no init code.
struct CrcTable {
  uint16_t v[256];
};

constexpr CrcTable makeTable() {
  CrcTable t{};
  for (int i = 0; i < 256; ++i) {
    uint16_t c = static_cast<uint16_t>(i << 8);
    for (int b = 0; b < 8; ++b)
      c = static_cast<uint16_t>((c & 0x8000u) ? (c << 1) ^ 0x1021u : (c << 1));
    t.v[i] = c;
  }
  return t;
}

constexpr CrcTable kTable = makeTable();

}  // namespace

uint16_t crc16Update(uint16_t crc, const uint8_t* data, size_t size) {
  for (size_t i = 0; i < size; ++i)
    crc = static_cast<uint16_t>((crc << 8) ^ kTable.v[((crc >> 8) ^ data[i]) & 0xFFu]);
  return crc;
}

}  // namespace morphnav::drivers::mcu
