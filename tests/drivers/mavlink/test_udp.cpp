// UDP transport over loopback: client/server, reply-to-last-peer, partial reads, bad addresses.
#include <gtest/gtest.h>

#include <vector>

#include "drivers/transport/udp_socket.hpp"

using morphnav::drivers::TransportError;
using morphnav::drivers::UdpEndpoint;
using morphnav::drivers::UdpSocket;

namespace {
std::vector<std::uint8_t> bytes(std::initializer_list<int> v) {
  std::vector<std::uint8_t> out;
  for (int b : v)
    out.push_back(static_cast<std::uint8_t>(b));
  return out;
}
}  // namespace

TEST(UdpSocket, ClientServerLoopback) {
  UdpSocket server = UdpSocket::bind("127.0.0.1:0");
  const std::uint16_t port = server.localPort();
  ASSERT_NE(port, 0);
  std::uint8_t buf[64];
  EXPECT_EQ(server.read(buf), 0u);                // nothing yet, does not block
  EXPECT_EQ(server.write(bytes({1, 2, 3})), 0u);  // no peer known yet
  EXPECT_FALSE(server.hasPeer());

  UdpSocket client = UdpSocket::connect("127.0.0.1:" + std::to_string(port));
  EXPECT_EQ(client.write(bytes({10, 11, 12, 13})), 4u);
  // Loopback delivery happens inside sendto, so the datagram is readable now.
  ASSERT_EQ(server.read(buf), 4u);
  EXPECT_EQ(buf[0], 10);
  EXPECT_TRUE(server.hasPeer());
  EXPECT_EQ(server.write(bytes({20, 21})), 2u);  // reply goes to the last peer
  ASSERT_EQ(client.read(buf), 2u);
  EXPECT_EQ(buf[1], 21);
}

TEST(UdpSocket, SmallReadBufferKeepsRestOfDatagram) {
  UdpSocket server = UdpSocket::bind("127.0.0.1:0");
  UdpSocket client = UdpSocket::connect("127.0.0.1:" + std::to_string(server.localPort()));
  client.write(bytes({1, 2, 3, 4, 5}));
  client.write(bytes({6, 7}));
  std::uint8_t buf[3];
  std::vector<std::uint8_t> got;
  for (std::size_t n; (n = server.read(buf)) > 0;)
    got.insert(got.end(), buf, buf + n);
  EXPECT_EQ(got, bytes({1, 2, 3, 4, 5, 6, 7}));
}

TEST(UdpSocket, Ipv6Loopback) {
  try {
    UdpSocket server = UdpSocket::bind("[::1]:0");
    UdpSocket client = UdpSocket::connect("[::1]:" + std::to_string(server.localPort()));
    client.write(bytes({9}));
    std::uint8_t buf[4];
    EXPECT_EQ(server.read(buf), 1u);
  } catch (const TransportError& e) {
    GTEST_SKIP() << "no IPv6 loopback here: " << e.what();
  }
}

TEST(UdpSocket, BadAddressesAreErrors) {
  EXPECT_THROW(UdpEndpoint::parse("localhost"), TransportError);
  EXPECT_THROW(UdpEndpoint::parse("127.0.0.1:99999"), TransportError);
  EXPECT_THROW(UdpEndpoint::parse("127.0.0.1:abc"), TransportError);
  EXPECT_THROW(UdpEndpoint::parse("[::1"), TransportError);
  EXPECT_THROW(UdpSocket::bind("256.1.1.1:0"), TransportError);
  EXPECT_EQ(UdpEndpoint::parse("[::1]:14550").host, "::1");
  EXPECT_EQ(UdpEndpoint::parse("10.0.0.2:14550").port, 14550);
}

TEST(UdpSocket, PortInUseIsAnError) {
  UdpSocket a = UdpSocket::bind("127.0.0.1:0");
  // A second server on the same port must fail loudly rather than share the traffic.
  EXPECT_THROW(UdpSocket::bind("127.0.0.1:" + std::to_string(a.localPort())), TransportError);
  EXPECT_NE(a.describe().find("udp server"), std::string::npos);
}
