#include "mavlink_output.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>

#include "flydar/common/io/device_url.hpp"
#include "flydar/common/io/serial.hpp"
#include "flydar/common/io/udp.hpp"
#include "pty_link.hpp"

namespace flydar::sim::app {

struct MavlinkOutput::Target {
  virtual ~Target() = default;
  virtual void send(const mavlink::Packet& p) = 0;
  virtual void service(std::int64_t) {}
  virtual void finish() {}
  virtual std::string describe() const = 0;
  std::uint64_t failed = 0;
};

namespace {

struct UdpTarget : MavlinkOutput::Target {
  io::UdpSocket socket;
  io::UdpEndpoint remote;
  UdpTarget(io::UdpSocket s, io::UdpEndpoint r) : socket(std::move(s)), remote(std::move(r)) {}
  void send(const mavlink::Packet& p) override {
    // One packet per datagram; unconnected sends so a missing listener is not an error.
    if (!socket.send_to(p.bytes, remote).ok()) ++failed;
  }
  std::string describe() const override { return "udp " + remote.str(); }
};

struct FileTarget : MavlinkOutput::Target {
  std::FILE* f = nullptr;
  std::string path;
  bool tlog;
  std::vector<std::uint8_t> buf;
  FileTarget(std::FILE* file, std::string p, bool is_tlog) : f(file), path(std::move(p)), tlog(is_tlog) {}
  ~FileTarget() override { finish(); }
  void send(const mavlink::Packet& p) override {
    buf.clear();
    if (tlog) {
      mavlink::append_tlog_record(buf, p.t_ns, p.bytes);
    } else {
      buf = p.bytes;
    }
    if (std::fwrite(buf.data(), 1, buf.size(), f) != buf.size()) ++failed;
  }
  void finish() override {
    if (f && std::fclose(f) != 0) spdlog::error("{}: write failed", path);
    f = nullptr;
  }
  std::string describe() const override { return (tlog ? "tlog " : "raw file ") + path; }
};

struct PtyTarget : MavlinkOutput::Target {
  PtyLink link;
  PtyTarget(const std::string& link_path, std::uint32_t baud, bool fast) : link("mavlink pty", link_path, baud, fast) {}
  void send(const mavlink::Packet& p) override { link.push(p.t_ns, p.bytes); }
  void service(std::int64_t now) override {
    link.read();  // the host's own MAVLink (heartbeats) is not used
    link.service(now);
  }
  std::string describe() const override { return "pty " + link.device_path(); }
};

struct SerialTarget : MavlinkOutput::Target {
  io::SerialPort port;
  explicit SerialTarget(io::SerialPort p) : port(std::move(p)) {}
  void send(const mavlink::Packet& p) override {
    if (!port.write(p.bytes, 100).ok()) ++failed;
  }
  std::string describe() const override { return "serial " + port.path(); }
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::unique_ptr<MavlinkOutput::Target> open_target(const std::string& text, const AppConfig& cfg) {
  if (text == "pty") {
    auto t = std::make_unique<PtyTarget>(cfg.output.mavlink_link, cfg.output.mavlink_baud, cfg.output.fast);
    std::string err;
    if (!t->link.open(&err)) throw std::runtime_error("--mavlink pty: " + err);
    std::cout << "mavlink-pty: " << t->link.device_path() << std::endl;
    return t;
  }
  std::string err;
  const auto url = io::parse_device_url(text, cfg.output.mavlink_baud, &err);
  if (!url) throw cli::UsageError("--mavlink: " + err);
  switch (url->kind) {
    case io::DeviceUrl::Kind::UdpIn:
    case io::DeviceUrl::Kind::UdpOut: {
      // The simulator is the autopilot: it sends to the given port (udp:// and udpout:// alike).
      auto sock = io::UdpSocket::bind({"", 0}, &err);
      if (!sock) throw std::runtime_error("--mavlink " + text + ": " + err);
      io::UdpEndpoint remote{url->host.empty() ? "127.0.0.1" : url->host, url->port};
      sockaddr_in check{};
      if (!io::resolve_ipv4(remote, check, &err)) throw cli::UsageError("--mavlink " + text + ": " + err);
      return std::make_unique<UdpTarget>(std::move(*sock), remote);
    }
    case io::DeviceUrl::Kind::Serial: {
      auto port = io::SerialPort::open(url->path, url->baud, &err);
      if (!port) throw std::runtime_error("--mavlink " + text + ": " + err);
      return std::make_unique<SerialTarget>(std::move(*port));
    }
    case io::DeviceUrl::Kind::File: {
      std::FILE* f = std::fopen(url->path.c_str(), "wb");
      if (!f) throw std::runtime_error("--mavlink " + url->path + ": cannot be created");
      std::setvbuf(f, nullptr, _IOFBF, 1 << 16);
      return std::make_unique<FileTarget>(f, url->path, ends_with(url->path, ".tlog"));
    }
  }
  throw cli::UsageError("--mavlink: unsupported target " + text);
}

}  // namespace

MavlinkOutput::MavlinkOutput(const AppConfig& config, const std::vector<std::string>& targets)
    : streamer_(config.mavlink, config.sim) {
  for (const auto& t : targets) targets_.push_back(open_target(t, config));
}

MavlinkOutput::~MavlinkOutput() = default;

void MavlinkOutput::on_imu(const ImuMeasurement& m) {
  for (const auto& p : streamer_.on_imu(m, airborne_)) {
    ++packets_;
    for (auto& t : targets_) t->send(p);
  }
}

void MavlinkOutput::service(std::int64_t now_ns) {
  for (auto& t : targets_) t->service(now_ns);
}

void MavlinkOutput::finish(std::int64_t now_ns) {
  for (auto& t : targets_) {
    t->service(now_ns);
    t->finish();
  }
}

std::string MavlinkOutput::summary() const {
  std::string s = "mavlink: " + std::to_string(packets_) + " packets (v" + std::to_string(streamer_.config().version) + ") to";
  for (const auto& t : targets_) {
    s += " " + t->describe();
    if (t->failed) s += " (" + std::to_string(t->failed) + " failed)";
  }
  return s;
}

}  // namespace flydar::sim::app
