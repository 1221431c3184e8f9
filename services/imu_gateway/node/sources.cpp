#include "sources.hpp"

#include <spdlog/spdlog.h>

#include "flydar/common/io/serial.hpp"
#include "flydar/common/io/udp.hpp"
#include "flydar/common/time.hpp"
#include "flydar/imu_gateway/messages.hpp"

namespace flydar::imu {
namespace {

class SerialSource final : public ByteSource {
 public:
  SerialSource(std::string path, std::uint32_t baud, io::SerialPort port)
      : path_(std::move(path)), baud_(baud), port_(std::move(port)) {}
  io::IoResult read(std::span<std::uint8_t> buf, int timeout_ms) override {
    if (!port_) {
      io::IoResult r;
      r.status = io::IoStatus::Closed;
      return r;
    }
    auto r = port_->read(buf, timeout_ms);
    if (r.status == io::IoStatus::Closed || r.status == io::IoStatus::Error) port_.reset();
    return r;
  }
  void poll(std::int64_t now_ns) override {
    if (port_ || now_ns - last_try_ns_ < kNsPerSec) return;
    last_try_ns_ = now_ns;
    std::string error;
    port_ = io::SerialPort::open(path_, baud_, &error);
    if (port_) {
      spdlog::info("{} reopened", path_);
    } else {
      spdlog::debug("{}: {}", path_, error);
    }
  }
  std::string describe() const override { return "serial " + path_ + " at " + std::to_string(baud_) + " baud"; }

 private:
  std::string path_;
  std::uint32_t baud_;
  std::optional<io::SerialPort> port_;
  std::int64_t last_try_ns_ = 0;
};

class UdpSource final : public ByteSource {
 public:
  UdpSource(io::UdpSocket socket, std::string what, bool send_heartbeats)
      : socket_(std::move(socket)), what_(std::move(what)), heartbeats_(send_heartbeats) {
    if (!enable_receive_timestamps(socket_.fd())) spdlog::warn("{}: no kernel receive times; arrival = read time", what_);
  }
  io::IoResult read(std::span<std::uint8_t> buf, int timeout_ms) override { return socket_.receive(buf, timeout_ms); }
  // Batches bypass UdpSocket::receive, so the last sender is not remembered: only the udpout://
  // (connected) source sends, and it never needs it.
  io::IoResult read_batch(std::span<std::uint8_t> buf, int timeout_ms, std::vector<Chunk>& chunks) override {
    return receive_batch(socket_.fd(), buf, timeout_ms, chunks);
  }
  void poll(std::int64_t now_ns) override {
    if (!heartbeats_ || now_ns - last_heartbeat_ns_ < kNsPerSec) return;
    last_heartbeat_ns_ = now_ns;
    mavlink::Heartbeat hb;
    hb.type = 6;         // MAV_TYPE_GCS
    hb.autopilot = 8;    // MAV_AUTOPILOT_INVALID
    const auto frame = mavlink::encode_message(hb, seq_++, 255, 190);  // a ground station's ids
    socket_.send(frame);
  }
  std::string describe() const override { return what_; }

 private:
  io::UdpSocket socket_;
  std::string what_;
  bool heartbeats_;
  std::int64_t last_heartbeat_ns_ = 0;
  std::uint8_t seq_ = 0;
};

}  // namespace

io::IoResult ByteSource::read_batch(std::span<std::uint8_t> buf, int timeout_ms, std::vector<Chunk>& chunks) {
  auto r = read(buf, timeout_ms);
  if (r.ok()) chunks.push_back({0, r.count, host_now_ns()});
  return r;
}

std::unique_ptr<ByteSource> open_stream(const io::DeviceUrl& url, std::string* error) {
  switch (url.kind) {
    case io::DeviceUrl::Kind::Serial: {
      auto port = io::SerialPort::open(url.path, url.baud, error);
      if (!port) return nullptr;
      return std::make_unique<SerialSource>(url.path, url.baud, std::move(*port));
    }
    case io::DeviceUrl::Kind::UdpIn: {
      auto sock = io::UdpSocket::bind({url.host, url.port}, error);
      if (!sock) return nullptr;
      return std::make_unique<UdpSource>(std::move(*sock), "UDP listening on " + io::UdpEndpoint{url.host, url.port}.str(),
                                         false);
    }
    case io::DeviceUrl::Kind::UdpOut: {
      auto sock = io::UdpSocket::bind({"", 0}, error);
      if (!sock || !sock->connect({url.host, url.port}, error)) return nullptr;
      return std::make_unique<UdpSource>(std::move(*sock), "UDP to " + io::UdpEndpoint{url.host, url.port}.str(), true);
    }
    case io::DeviceUrl::Kind::File:
      if (error) *error = "a file is replayed, not streamed";
      return nullptr;
  }
  return nullptr;
}

}  // namespace flydar::imu
