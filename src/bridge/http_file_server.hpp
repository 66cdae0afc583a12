#pragma once
// A minimal HTTP/1.1 file server for `morphnav view`: GET and HEAD of the regular files under
// one directory, on 127.0.0.1 only (never another interface: a run directory is not for the
// network). One connection at a time, `Connection: close`; paths with "..", symlinks leaving
// the directory, and anything not a regular file give 404. Enough for a browser opening a
// self-contained report.html; not a general web server.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>

namespace morphnav::bridge {

class HttpFileServer {
 public:
  /// Binds 127.0.0.1:`port` (0 = a free port). Throws std::runtime_error naming the problem.
  HttpFileServer(std::filesystem::path root, std::uint16_t port = 0);
  ~HttpFileServer();
  HttpFileServer(const HttpFileServer&) = delete;
  HttpFileServer& operator=(const HttpFileServer&) = delete;

  std::uint16_t port() const { return port_; }
  /// Serves until `stop` becomes true (checked at least every 200 ms).
  void serve(const std::atomic<bool>& stop);
  std::uint64_t requestsServed() const { return served_; }

 private:
  void handle(int fd);
  std::filesystem::path root_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::uint64_t served_ = 0;
};

}  // namespace morphnav::bridge
