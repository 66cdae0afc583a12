// `morphnav view`'s server over a real loopback socket: files served byte for byte, and
// nothing outside the directory (.., symlinks out, non-regular files).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "bridge/http_file_server.hpp"

using morphnav::bridge::HttpFileServer;

namespace {

std::string request(std::uint16_t port, const std::string& text) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return "connect failed";
  }
  ::send(fd, text.data(), text.size(), 0);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
    out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return out;
}

std::string get(std::uint16_t port, const std::string& path) {
  return request(port, "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
}

std::string body(const std::string& response) {
  const auto p = response.find("\r\n\r\n");
  return p == std::string::npos ? "" : response.substr(p + 4);
}

class HttpFileServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ =
        std::filesystem::temp_directory_path() / ("morphnav_view_" + std::to_string(::getpid()));
    std::filesystem::create_directories(root_ / "sub");
    std::ofstream(root_ / "report.html") << "<html>report</html>";
    std::ofstream(root_ / "sub" / "report.html") << "sub report";
    std::string binary("\x89MCAP0\r\n\0\1\2", 11);
    std::ofstream(root_ / "log.mcap", std::ios::binary) << binary;
    std::ofstream(root_.parent_path() / ("morphnav_secret_" + std::to_string(::getpid())))
        << "secret";
    std::filesystem::create_symlink(
        root_.parent_path() / ("morphnav_secret_" + std::to_string(::getpid())), root_ / "escape");
    ::mkfifo((root_ / "fifo").c_str(), 0600);
    server_ = std::make_unique<HttpFileServer>(root_);
    thread_ = std::thread([this] { server_->serve(stop_); });
  }
  void TearDown() override {
    stop_ = true;
    thread_.join();
    std::filesystem::remove_all(root_);
    std::filesystem::remove(root_.parent_path() /
                            ("morphnav_secret_" + std::to_string(::getpid())));
  }
  std::filesystem::path root_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<HttpFileServer> server_;
  std::thread thread_;
};

}  // namespace

TEST_F(HttpFileServerTest, ServesFilesByteForByte) {
  const auto r = get(server_->port(), "/report.html");
  EXPECT_EQ(r.rfind("HTTP/1.1 200 OK\r\n", 0), 0u) << r;
  EXPECT_NE(r.find("Content-Type: text/html"), std::string::npos);
  EXPECT_EQ(body(r), "<html>report</html>");
  EXPECT_EQ(body(get(server_->port(), "/log.mcap")), std::string("\x89MCAP0\r\n\0\1\2", 11));
  // A directory serves its report (the demo's per-policy run directories).
  EXPECT_EQ(body(get(server_->port(), "/sub/")), "sub report");
  EXPECT_EQ(body(get(server_->port(), "/")), "<html>report</html>");
  EXPECT_EQ(body(get(server_->port(), "/report%2Ehtml?x=1")), "<html>report</html>");
}

TEST_F(HttpFileServerTest, HeadSendsNoBody) {
  const auto r = request(server_->port(), "HEAD /report.html HTTP/1.1\r\n\r\n");
  EXPECT_EQ(r.rfind("HTTP/1.1 200 OK", 0), 0u);
  EXPECT_NE(r.find("Content-Length: 19"), std::string::npos);
  EXPECT_EQ(body(r), "");
}

TEST_F(HttpFileServerTest, NothingOutsideTheDirectory) {
  for (const char* p : {"/../morphnav_secret", "/sub/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
                        "/escape", "/fifo", "/missing.html", "relative"})
    EXPECT_EQ(get(server_->port(), p).rfind("HTTP/1.1 404", 0), 0u) << p;
  EXPECT_EQ(request(server_->port(), "POST /report.html HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 405", 0),
            0u);
}

TEST(HttpFileServer, ANonDirectoryIsNamed) {
  try {
    HttpFileServer s("/nonexistent-dir");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir"), std::string::npos);
  }
}
