#include "drivers/mcu/firmware/cobs.hpp"

namespace morphnav::drivers::mcu {

size_t cobsEncode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap) {
  if (out_cap < cobsMaxEncodedSize(n)) return 0;
  size_t code_pos = 0;
  size_t w = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < n; ++i) {
    if (in[i] == 0) {
      out[code_pos] = code;
      code_pos = w++;
      code = 1;
    } else {
      out[w++] = in[i];
      if (++code == 0xFF) {
        out[code_pos] = code;
        code_pos = w++;
        code = 1;
      }
    }
  }
  out[code_pos] = code;
  return w;
}

size_t cobsDecode(const uint8_t* in, size_t n, uint8_t* out, size_t out_cap) {
  size_t r = 0;
  size_t w = 0;
  while (r < n) {
    const uint8_t code = in[r++];
    if (code == 0) return 0;
    const size_t run = static_cast<size_t>(code) - 1;
    if (run > n - r) return 0;  // the code points past the end of the frame
    if (w + run > out_cap) return 0;
    for (size_t i = 0; i < run; ++i) {
      if (in[r] == 0) return 0;
      out[w++] = in[r++];
    }
    // A code < 0xFF stands for a zero, except at the very end of the frame.
    if (code != 0xFF && r < n) {
      if (w >= out_cap) return 0;
      out[w++] = 0;
    }
  }
  return w;
}

}  // namespace morphnav::drivers::mcu
