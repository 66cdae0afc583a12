#pragma once
// A serial line (termios) as a non-blocking ByteStream: raw 8N1, no flow control, no line
// discipline processing, any standard baud rate. Also opens the slave side of a PtyPair.

#include <cstdint>
#include <string>

#include "drivers/transport/byte_stream.hpp"

namespace morphnav::drivers {

class SerialPort final : public ByteStream {
 public:
  /// Opens `device` at `baud` (e.g. 115200; must be a standard termios rate). Throws
  /// TransportError naming the device and the OS error.
  SerialPort(std::string device, int baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  std::size_t read(std::span<std::uint8_t> buffer) override;
  std::size_t write(std::span<const std::uint8_t> data) override;
  std::string describe() const override;

  /// Set when the device reported an error or hang-up (e.g. unplugged); reads then return 0.
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  int fd() const { return fd_; }
  int baud() const { return baud_; }

  /// True if `baud` is a rate termios can set.
  static bool isSupportedBaud(int baud);

 private:
  void fail(const char* op, int err);

  std::string device_;
  int baud_;
  int fd_ = -1;
  std::string error_;
};

/// Puts an open tty fd into raw 8N1 mode at `baud`; returns false and sets errno on failure.
bool configureRawTty(int fd, int baud);

}  // namespace morphnav::drivers
