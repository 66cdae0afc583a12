#pragma once
// Consistent Overhead Byte Stuffing (Cheshire & Baker 1999): removes every 0x00 from a packet
// so that 0x00 can delimit frames. Small enough to write here; no Debian package provides it.

#include <stddef.h>
#include <stdint.h>

namespace morphnav::drivers::mcu {

/// Worst-case encoded size of `n` input bytes (without the 0x00 delimiter).
constexpr size_t cobsMaxEncodedSize(size_t n) {
  return n + n / 254 + 1;
}

/// Encodes `in` into `out`; returns the encoded size, or 0 if `out_cap` is too small.
size_t cobsEncode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap);

/// Decodes one frame body (no delimiter) into `out`; returns the decoded size, or 0 when the
/// input is not valid COBS (a zero byte, a code running past the end) or `out_cap` is too small.
/// `out` may equal `in` (in-place decoding).
size_t cobsDecode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap);

}  // namespace morphnav::drivers::mcu
