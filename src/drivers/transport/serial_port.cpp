#include "drivers/transport/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace morphnav::drivers {
namespace {

speed_t toSpeed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      return B0;
  }
}

}  // namespace

bool SerialPort::isSupportedBaud(int baud) {
  return toSpeed(baud) != B0;
}

bool configureRawTty(int fd, int baud) {
  const speed_t speed = toSpeed(baud);
  if (speed == B0) {
    errno = EINVAL;
    return false;
  }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) return false;
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;  // ignore modem lines: the Due's USB port has none
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, speed) != 0 || cfsetospeed(&tio, speed) != 0) return false;
  return tcsetattr(fd, TCSANOW, &tio) == 0;
}

SerialPort::SerialPort(std::string device, int baud) : device_(std::move(device)), baud_(baud) {
  if (!isSupportedBaud(baud))
    throw TransportError("serial " + device_ + ": unsupported baud rate " + std::to_string(baud));
  fd_ = ::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw TransportError("serial " + device_ + ": cannot open: " + std::strerror(errno));
  if (!configureRawTty(fd_, baud)) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw TransportError("serial " + device_ + ": cannot configure: " + std::strerror(err));
  }
  tcflush(fd_, TCIOFLUSH);  // drop whatever was queued before we took the line
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

void SerialPort::fail(const char* op, int err) {
  if (error_.empty()) error_ = std::string(op) + ": " + std::strerror(err);
}

std::size_t SerialPort::read(std::span<std::uint8_t> buffer) {
  if (fd_ < 0 || buffer.empty()) return 0;
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      fail("read", errno);  // e.g. EIO: the device went away
      return 0;
    }
    // With VMIN = VTIME = 0 a tty returns 0 both for "no data" and after a hang-up: ask poll().
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
      if (error_.empty()) error_ = "read: hang-up (the other end closed the line)";
    return 0;
  }
}

std::size_t SerialPort::write(std::span<const std::uint8_t> data) {
  if (fd_ < 0 || data.empty()) return 0;
  for (;;) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) fail("write", errno);
    return 0;
  }
}

std::string SerialPort::describe() const {
  return "serial " + device_ + " @" + std::to_string(baud_) + (failed() ? " (" + error_ + ")" : "");
}

}  // namespace morphnav::drivers
