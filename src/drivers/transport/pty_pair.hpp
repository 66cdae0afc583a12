#pragma once
// A pseudo-terminal pair: this object is the master side (the simulated MCU's end, a
// ByteStream); slavePath() is a real tty device that the host opens with SerialPort, so the
// bytes of a simulated run cross the kernel exactly as they would over a USB serial line.

#include <cstdint>
#include <string>

#include "drivers/transport/byte_stream.hpp"

namespace morphnav::drivers {

class PtyPair final : public ByteStream {
 public:
  /// Creates the pair; throws TransportError with the OS error on failure.
  PtyPair();
  ~PtyPair() override;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  /// e.g. "/dev/pts/7": pass it to SerialPort.
  const std::string& slavePath() const { return slave_path_; }

  std::size_t read(std::span<std::uint8_t> buffer) override;
  std::size_t write(std::span<const std::uint8_t> data) override;
  std::string describe() const override { return "pty master for " + slave_path_; }
  int masterFd() const { return master_fd_; }

 private:
  int master_fd_ = -1;
  // Held open so the slave stays configured raw (no echo) and master reads do not fail with
  // EIO before or between host connections.
  int slave_fd_ = -1;
  std::string slave_path_;
};

}  // namespace morphnav::drivers
