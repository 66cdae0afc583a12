#pragma once
// A non-blocking, bidirectional byte stream (UDP socket, serial port, pty). Drivers are
// written against this so the same codec runs over any link and in tests over loopback.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace morphnav::drivers {

/// Opening or using a transport failed (names the device / address and the OS error).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  /// Reads what is available now into `buffer` (never blocks); returns the byte count (0: none).
  virtual std::size_t read(std::span<std::uint8_t> buffer) = 0;
  /// Writes `data` (never blocks); returns the bytes accepted (may be fewer when the link is full).
  virtual std::size_t write(std::span<const std::uint8_t> data) = 0;
  /// e.g. "udp 127.0.0.1:14550" or "serial /dev/ttyACM0 @115200".
  virtual std::string describe() const = 0;
};

}  // namespace morphnav::drivers
