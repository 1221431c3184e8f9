#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <thread>

#include "flydar/common/io/device_url.hpp"
#include "flydar/common/io/serial.hpp"
#include "flydar/common/io/udp.hpp"

using namespace flydar::io;

TEST(DeviceUrl, ParsesMavsdkStyleNames) {
  auto u = parse_device_url("udp://:14540", 57600);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->kind, DeviceUrl::Kind::UdpIn);
  EXPECT_EQ(u->host, "");
  EXPECT_EQ(u->port, 14540);
  u = parse_device_url("udpout://10.0.0.2:14550", 0);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->kind, DeviceUrl::Kind::UdpOut);
  EXPECT_EQ(u->host, "10.0.0.2");
  u = parse_device_url("serial:///dev/ttyACM0:921600", 57600);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->kind, DeviceUrl::Kind::Serial);
  EXPECT_EQ(u->path, "/dev/ttyACM0");
  EXPECT_EQ(u->baud, 921600u);
  u = parse_device_url("/dev/ttyUSB0", 256000);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->baud, 256000u);
  u = parse_device_url("flight.tlog", 0);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->kind, DeviceUrl::Kind::File);
}

TEST(DeviceUrl, RejectsMalformed) {
  std::string err;
  EXPECT_FALSE(parse_device_url("udp://host", 0, &err));
  EXPECT_NE(err.find("host:port"), std::string::npos);
  EXPECT_FALSE(parse_device_url("udp://:99999", 0, &err));
  EXPECT_FALSE(parse_device_url("udpout://:14550", 0, &err));
  EXPECT_FALSE(parse_device_url("serial:///dev/ttyS0:fast", 0, &err));
  EXPECT_FALSE(parse_device_url("tcp://x:1", 0, &err));
  EXPECT_NE(err.find("unknown scheme"), std::string::npos);
}

TEST(Serial, PseudoTerminalCarriesRawBytesAtAnyBaud) {
  std::string err;
  auto pty = PseudoTerminal::create(&err);
  ASSERT_TRUE(pty) << err;
  for (std::uint32_t baud : {256000u, 921600u, 115200u}) {
    auto port = SerialPort::open(pty->slave_path(), baud, &err);
    ASSERT_TRUE(port) << err;
    // Bytes a line discipline would mangle (CR, XON/XOFF, ^C) must pass unchanged.
    const std::array<std::uint8_t, 8> msg{0xA5, 0x5A, 0x0D, 0x0A, 0x11, 0x13, 0x03, 0xFF};
    ASSERT_TRUE(pty->write(msg).ok());
    std::array<std::uint8_t, 64> buf{};
    std::size_t got = 0;
    while (got < msg.size()) {
      auto r = port->read(std::span(buf).subspan(got), 1000);
      ASSERT_EQ(r.status, IoStatus::Ok) << r.message;
      got += r.count;
    }
    EXPECT_TRUE(std::equal(msg.begin(), msg.end(), buf.begin()));
    ASSERT_TRUE(port->write(std::span<const std::uint8_t>(msg.data(), 2)).ok());
    auto r = pty->read(buf, 1000);
    ASSERT_EQ(r.status, IoStatus::Ok);
    EXPECT_EQ(buf[0], 0xA5);
  }
}

TEST(Serial, ReadTimesOutAndReportsDisconnect) {
  std::string err;
  auto pty = PseudoTerminal::create(&err);
  ASSERT_TRUE(pty) << err;
  auto port = SerialPort::open(pty->slave_path(), 256000, &err);
  ASSERT_TRUE(port) << err;
  std::array<std::uint8_t, 16> buf{};
  EXPECT_EQ(port->read(buf, 20).status, IoStatus::Timeout);
  pty.reset();  // the device goes away
  IoStatus s = IoStatus::Timeout;
  for (int i = 0; i < 10 && s == IoStatus::Timeout; ++i) s = port->read(buf, 50).status;
  EXPECT_EQ(s, IoStatus::Closed);
}

TEST(Serial, OpenMissingDeviceIsAnError) {
  std::string err;
  EXPECT_FALSE(SerialPort::open("/dev/flydar-does-not-exist", 115200, &err));
  EXPECT_NE(err.find("/dev/flydar-does-not-exist"), std::string::npos);
}

TEST(Udp, RoundTripAndReplyToSender) {
  std::string err;
  auto server = UdpSocket::bind({"127.0.0.1", 0}, &err);
  ASSERT_TRUE(server) << err;
  auto client = UdpSocket::bind({"127.0.0.1", 0}, &err);
  ASSERT_TRUE(client) << err;
  ASSERT_TRUE(client->connect({"127.0.0.1", server->local_port()}, &err)) << err;
  const std::array<std::uint8_t, 3> ping{1, 2, 3};
  ASSERT_TRUE(client->send(ping).ok());
  std::array<std::uint8_t, 16> buf{};
  auto r = server->receive(buf, 1000);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.count, 3u);
  ASSERT_TRUE(server->send(std::span<const std::uint8_t>(buf.data(), r.count)).ok());
  r = client->receive(buf, 1000);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(buf[2], 3);
  EXPECT_EQ(server->receive(buf, 10).status, IoStatus::Timeout);
}

TEST(Udp, SendWithoutPeerIsAnError) {
  auto s = UdpSocket::bind({"127.0.0.1", 0});
  ASSERT_TRUE(s);
  const std::array<std::uint8_t, 1> b{0};
  EXPECT_EQ(s->send(b).status, IoStatus::Error);
}
