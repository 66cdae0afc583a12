#include "bridge/http_file_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace morphnav::bridge {

namespace {

std::string contentType(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".csv") return "text/csv; charset=utf-8";
  if (e == ".png") return "image/png";
  if (e == ".js") return "text/javascript";
  return "application/octet-stream";  // log.mcap, .bt, ...
}

bool sendAll(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void reply(int fd, int code, const char* status, const std::string& type, const std::string& body,
           bool head) {
  std::ostringstream h;
  h << "HTTP/1.1 " << code << ' ' << status << "\r\nContent-Type: " << type
    << "\r\nContent-Length: " << body.size()
    << "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n";
  const std::string hs = h.str();
  if (sendAll(fd, hs.data(), hs.size()) && !head) sendAll(fd, body.data(), body.size());
}

/// "/a%20b/report.html?x" -> "a b/report.html"; false for anything that could leave the root.
bool decodeTarget(const std::string& target, std::string& out) {
  std::string path = target.substr(0, target.find_first_of("?#"));
  if (path.empty() || path[0] != '/') return false;
  out.clear();
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (path[i] == '%' && i + 2 < path.size() &&
        std::isxdigit(static_cast<unsigned char>(path[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(path[i + 2]))) {
      out += static_cast<char>(std::stoi(path.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += path[i];
    }
  }
  if (out.find('\0') != std::string::npos) return false;
  for (const auto& part : std::filesystem::path(out))
    if (part == "..") return false;
  return true;
}

}  // namespace

HttpFileServer::HttpFileServer(std::filesystem::path root, std::uint16_t port) {
  std::error_code ec;
  root_ = std::filesystem::canonical(root, ec);
  if (ec || !std::filesystem::is_directory(root_))
    throw std::runtime_error(root.string() + ": not a directory");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(listen_fd_, 16) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t len = sizeof a;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

HttpFileServer::~HttpFileServer() {
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void HttpFileServer::serve(const std::atomic<bool>& stop) {
  while (!stop) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    // A client that sends nothing must not hold the server: 5 s to send its request line.
    timeval tv{5, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    handle(fd);
    ::close(fd);
  }
}

void HttpFileServer::handle(int fd) {
  std::string req;
  char buf[4096];
  while (req.find("\r\n\r\n") == std::string::npos && req.size() < 16384) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return;
    req.append(buf, static_cast<std::size_t>(n));
  }
  std::istringstream line(req.substr(0, req.find("\r\n")));
  std::string method, target, version;
  line >> method >> target >> version;
  const bool head = method == "HEAD";
  if (method != "GET" && !head)
    return reply(fd, 405, "Method Not Allowed", "text/plain", "GET only\n", false);
  std::string rel;
  if (!decodeTarget(target, rel))
    return reply(fd, 404, "Not Found", "text/plain", "not found\n", head);
  std::filesystem::path file = root_ / rel;
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) file /= "report.html";
  const auto real = std::filesystem::canonical(file, ec);
  // Inside the root after resolving symlinks, and a regular file (not a FIFO or a device).
  const auto [end, _] = std::mismatch(root_.begin(), root_.end(), real.begin(), real.end());
  if (ec || end != root_.end() || !std::filesystem::is_regular_file(real, ec))
    return reply(fd, 404, "Not Found", "text/plain", "not found\n", head);
  std::ifstream in(real, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  ++served_;
  reply(fd, 200, "OK", contentType(real), body.str(), head);
}

}  // namespace morphnav::bridge
