#pragma once
// Non-blocking UDP transport (IPv4 or IPv6, any address the user gives).
//  - client: `UdpSocket::connect("192.168.1.10:14550")` sends to that peer and reads its replies;
//  - server: `UdpSocket::bind("0.0.0.0:14550")` reads from anyone and replies to the last peer
//    it heard from (as ArduPilot's UDP server does). Port 0 binds an ephemeral port.
// One write() is one datagram, so write whole MAVLink frames.

#include <netinet/in.h>
#include <sys/socket.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "drivers/transport/byte_stream.hpp"

namespace morphnav::drivers {

/// "host:port" or "[v6addr]:port"; throws TransportError on bad syntax or unknown host.
struct UdpEndpoint {
  std::string host;
  std::uint16_t port = 0;
  static UdpEndpoint parse(const std::string& text);
  std::string str() const;
};

class UdpSocket final : public ByteStream {
 public:
  /// Server mode: bind `local`, reply to the most recent sender.
  static UdpSocket bind(const std::string& local);
  /// Client mode: send to `remote`; optionally bind `local` first (e.g. a fixed source port).
  static UdpSocket connect(const std::string& remote, const std::string& local = "");

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket() override;

  std::size_t read(std::span<std::uint8_t> buffer) override;
  /// One datagram; 0 when the socket buffer is full or (server mode) no peer is known yet.
  std::size_t write(std::span<const std::uint8_t> data) override;
  std::string describe() const override;

  std::uint16_t localPort() const;
  bool hasPeer() const { return peer_len_ > 0; }
  std::uint64_t datagramsDropped() const { return dropped_; }

 private:
  UdpSocket() = default;
  void close();

  int fd_ = -1;
  bool server_ = false;
  std::string description_;
  sockaddr_storage peer_{};
  socklen_t peer_len_ = 0;
  std::array<std::uint8_t, 65536> pending_{};  // rest of a datagram larger than the read buffer
  std::size_t pending_size_ = 0;
  std::size_t pending_pos_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace morphnav::drivers
