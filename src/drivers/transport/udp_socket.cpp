#include "drivers/transport/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace morphnav::drivers {

namespace {
std::string osError(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

struct Resolved {
  sockaddr_storage addr{};
  socklen_t len = 0;
  int family = AF_INET;
};

Resolved resolve(const UdpEndpoint& ep, bool passive) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV | (passive ? AI_PASSIVE : 0);
  addrinfo* res = nullptr;
  const std::string port = std::to_string(ep.port);
  const int rc =
      ::getaddrinfo(ep.host.empty() ? nullptr : ep.host.c_str(), port.c_str(), &hints, &res);
  if (rc != 0 || !res)
    throw TransportError("udp " + ep.str() + ": cannot resolve: " + ::gai_strerror(rc));
  Resolved r;
  std::memcpy(&r.addr, res->ai_addr, res->ai_addrlen);
  r.len = static_cast<socklen_t>(res->ai_addrlen);
  r.family = res->ai_family;
  ::freeaddrinfo(res);
  return r;
}

int openSocket(int family, const std::string& what) {
  const int fd = ::socket(family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw TransportError(osError("udp " + what + ": socket"));
  return fd;
}
}  // namespace

UdpEndpoint UdpEndpoint::parse(const std::string& text) {
  UdpEndpoint ep;
  std::string port_text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw TransportError("udp '" + text + "': expected [address]:port");
    ep.host = text.substr(1, close - 1);
    port_text = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) throw TransportError("udp '" + text + "': expected host:port");
    ep.host = text.substr(0, colon);
    port_text = text.substr(colon + 1);
  }
  char* end = nullptr;
  errno = 0;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (port_text.empty() || *end != '\0' || errno != 0 || port < 0 || port > 65535)
    throw TransportError("udp '" + text + "': port must be an integer in [0, 65535]");
  ep.port = static_cast<std::uint16_t>(port);
  return ep;
}

std::string UdpEndpoint::str() const {
  return (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
         std::to_string(port);
}

UdpSocket UdpSocket::bind(const std::string& local) {
  const UdpEndpoint ep = UdpEndpoint::parse(local);
  const Resolved r = resolve(ep, true);
  UdpSocket s;
  s.server_ = true;
  s.description_ = "udp server " + ep.str();
  s.fd_ = openSocket(r.family, ep.str());
  // No SO_REUSEADDR: on Linux it would let two UDP servers share a port silently.
  if (::bind(s.fd_, reinterpret_cast<const sockaddr*>(&r.addr), r.len) != 0)
    throw TransportError(osError(s.description_ + ": bind"));
  return s;
}

UdpSocket UdpSocket::connect(const std::string& remote, const std::string& local) {
  const UdpEndpoint ep = UdpEndpoint::parse(remote);
  const Resolved r = resolve(ep, false);
  UdpSocket s;
  s.description_ = "udp " + ep.str();
  s.fd_ = openSocket(r.family, ep.str());
  if (!local.empty()) {
    const Resolved l = resolve(UdpEndpoint::parse(local), true);
    if (::bind(s.fd_, reinterpret_cast<const sockaddr*>(&l.addr), l.len) != 0)
      throw TransportError(osError(s.description_ + ": bind " + local));
  }
  if (::connect(s.fd_, reinterpret_cast<const sockaddr*>(&r.addr), r.len) != 0)
    throw TransportError(osError(s.description_ + ": connect"));
  std::memcpy(&s.peer_, &r.addr, r.len);
  s.peer_len_ = r.len;
  return s;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept {
  *this = std::move(other);
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    server_ = other.server_;
    description_ = std::move(other.description_);
    peer_ = other.peer_;
    peer_len_ = other.peer_len_;
    pending_ = other.pending_;
    pending_size_ = std::exchange(other.pending_size_, 0);
    pending_pos_ = std::exchange(other.pending_pos_, 0);
    dropped_ = other.dropped_;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  close();
}

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::size_t UdpSocket::read(std::span<std::uint8_t> buffer) {
  std::size_t n = 0;
  while (n < buffer.size()) {
    if (pending_pos_ < pending_size_) {
      const std::size_t k = std::min(buffer.size() - n, pending_size_ - pending_pos_);
      std::memcpy(buffer.data() + n, pending_.data() + pending_pos_, k);
      pending_pos_ += k;
      n += k;
      continue;
    }
    if (fd_ < 0) break;
    sockaddr_storage from{};
    socklen_t from_len = sizeof(from);
    const ssize_t got = ::recvfrom(fd_, pending_.data(), pending_.size(), 0,
                                   reinterpret_cast<sockaddr*>(&from), &from_len);
    if (got < 0) {
      // ECONNREFUSED: an earlier datagram hit a closed port (ICMP); the link is still usable.
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) break;
      throw TransportError(osError(description_ + ": recvfrom"));
    }
    if (server_) {
      peer_ = from;
      peer_len_ = from_len;
    }
    pending_size_ = static_cast<std::size_t>(got);
    pending_pos_ = 0;
  }
  return n;
}

std::size_t UdpSocket::write(std::span<const std::uint8_t> data) {
  if (fd_ < 0 || data.empty()) return 0;
  if (peer_len_ == 0) {  // server that has not heard from anyone yet
    ++dropped_;
    return 0;
  }
  const ssize_t sent = server_ ? ::sendto(fd_, data.data(), data.size(), MSG_NOSIGNAL,
                                          reinterpret_cast<const sockaddr*>(&peer_), peer_len_)
                               : ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL);
  if (sent < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) {
      ++dropped_;
      return 0;
    }
    throw TransportError(osError(description_ + ": send"));
  }
  return static_cast<std::size_t>(sent);
}

std::string UdpSocket::describe() const {
  return description_;
}

std::uint16_t UdpSocket::localPort() const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port);
  return ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
}

}  // namespace morphnav::drivers
