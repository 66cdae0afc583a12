#include "drivers/transport/pty_pair.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "drivers/transport/serial_port.hpp"

namespace morphnav::drivers {
namespace {

[[noreturn]] void throwOs(const char* what, int err, int fd1, int fd2) {
  if (fd1 >= 0) ::close(fd1);
  if (fd2 >= 0) ::close(fd2);
  throw TransportError(std::string("pty: ") + what + ": " + std::strerror(err));
}

}  // namespace

PtyPair::PtyPair() {
  master_fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_fd_ < 0) throwOs("posix_openpt", errno, -1, -1);
  if (::grantpt(master_fd_) != 0 || ::unlockpt(master_fd_) != 0)
    throwOs("grantpt/unlockpt", errno, master_fd_, -1);
  char name[128];
  if (::ptsname_r(master_fd_, name, sizeof name) != 0) throwOs("ptsname", errno, master_fd_, -1);
  slave_path_ = name;
  slave_fd_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_fd_ < 0) throwOs("open slave", errno, master_fd_, -1);
  // Raw before any byte flows: a cooked slave would echo the MCU's bytes back to it.
  if (!configureRawTty(slave_fd_, 115200)) throwOs("configure slave", errno, master_fd_, slave_fd_);
}

PtyPair::~PtyPair() {
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
}

std::size_t PtyPair::read(std::span<std::uint8_t> buffer) {
  if (buffer.empty()) return 0;
  for (;;) {
    const ssize_t n = ::read(master_fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0 && errno == EINTR) continue;
    return 0;  // EAGAIN: nothing yet
  }
}

std::size_t PtyPair::write(std::span<const std::uint8_t> data) {
  if (data.empty()) return 0;
  for (;;) {
    const ssize_t n = ::write(master_fd_, data.data(), data.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    return 0;  // EAGAIN: the host is not reading; the caller counts the drop
  }
}

}  // namespace morphnav::drivers
