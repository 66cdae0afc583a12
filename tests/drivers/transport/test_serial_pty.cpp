// SerialPort and PtyPair through the kernel: raw 8-bit transparency both ways, non-blocking
// reads and writes, errors that name the device, hang-up detection.

#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <vector>

#include "drivers/transport/pty_pair.hpp"
#include "drivers/transport/serial_port.hpp"

using namespace morphnav::drivers;

namespace {

/// Reads from `s` until `n` bytes arrived; poll() only bounds a hang (the kernel delivers pty
/// data asynchronously), it never decides a result.
std::vector<std::uint8_t> readN(ByteStream& s, int fd, std::size_t n) {
  std::vector<std::uint8_t> out;
  std::uint8_t buf[4096];
  for (int guard = 0; guard < 200 && out.size() < n; ++guard) {
    pollfd p{fd, POLLIN, 0};
    ::poll(&p, 1, 50);
    const std::size_t got = s.read(buf);
    out.insert(out.end(), buf, buf + got);
  }
  return out;
}

std::vector<std::uint8_t> allByteValues() {
  std::vector<std::uint8_t> v;
  for (int rep = 0; rep < 4; ++rep)
    for (int b = 0; b < 256; ++b)
      v.push_back(static_cast<std::uint8_t>(b));
  return v;
}

}  // namespace

TEST(PtyPair, SlaveIsATerminal) {
  PtyPair pty;
  EXPECT_EQ(pty.slavePath().rfind("/dev/pts/", 0), 0u) << pty.slavePath();
  SerialPort port(pty.slavePath(), 115200);
  EXPECT_TRUE(::isatty(port.fd()));
  EXPECT_NE(port.describe().find("@115200"), std::string::npos);
  EXPECT_NE(pty.describe().find(pty.slavePath()), std::string::npos);
}

TEST(PtyPair, EveryByteValuePassesUnchangedBothWays) {
  PtyPair pty;
  SerialPort port(pty.slavePath(), 921600);
  const auto data = allByteValues();  // includes NUL, CR, LF, ^C, XON/XOFF, DEL
  ASSERT_EQ(pty.write(data), data.size());
  EXPECT_EQ(readN(port, port.fd(), data.size()), data);
  ASSERT_EQ(port.write(data), data.size());
  EXPECT_EQ(readN(pty, pty.masterFd(), data.size()), data);
  // No echo: nothing came back to the writer.
  std::uint8_t buf[16];
  EXPECT_EQ(port.read(buf), 0u);
  EXPECT_EQ(pty.read(buf), 0u);
}

TEST(PtyPair, ReadsAndWritesNeverBlock) {
  PtyPair pty;
  SerialPort port(pty.slavePath(), 115200);
  std::uint8_t buf[64];
  EXPECT_EQ(port.read(buf), 0u);
  EXPECT_EQ(pty.read(buf), 0u);
  // Nobody reads the host side: the kernel buffer fills and write() accepts less, at once.
  const std::vector<std::uint8_t> big(1 << 20, 0x5A);
  const std::size_t accepted = pty.write(big);
  EXPECT_GT(accepted, 0u);
  EXPECT_LT(accepted, big.size());
  EXPECT_FALSE(port.failed());
}

TEST(SerialPort, ErrorsNameTheDevice) {
  try {
    SerialPort p("/dev/does-not-exist-mcu", 115200);
    FAIL() << "opened a missing device";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/does-not-exist-mcu"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos);
  }
  PtyPair pty;
  try {
    SerialPort p(pty.slavePath(), 123456);
    FAIL() << "accepted a non-standard baud rate";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("123456"), std::string::npos);
  }
  EXPECT_THROW(SerialPort("/dev/null", 115200), TransportError);  // not a tty
  EXPECT_TRUE(SerialPort::isSupportedBaud(115200));
  EXPECT_FALSE(SerialPort::isSupportedBaud(0));
}

TEST(SerialPort, HangUpIsReportedNotThrown) {
  auto pty = std::make_unique<PtyPair>();
  SerialPort port(pty->slavePath(), 115200);
  pty.reset();  // the other end goes away (USB cable pulled)
  std::uint8_t buf[8];
  EXPECT_EQ(port.read(buf), 0u);
  EXPECT_TRUE(port.failed());
  EXPECT_NE(port.describe().find("read"), std::string::npos);
}
