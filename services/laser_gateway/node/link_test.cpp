// The gateway's serial link against an emulated RPLIDAR on a real pseudo-terminal, in real time:
// normal streaming, a device that stops answering, and a device that disappears (pty closed) and
// comes back at the same symlink path.
#include "link.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "flydar/common/io/serial.hpp"
#include "flydar/common/time.hpp"
#include "flydar/laser_gateway/testing/fake_rplidar.hpp"

using namespace flydar::laser;
using namespace std::chrono_literals;
namespace t = flydar::laser::testing;

namespace {
// An emulated device behind the master side of a pty, streaming at 16 kHz in real time.
class PtyDevice {
 public:
  explicit PtyDevice(const std::string& link) : link_(link) { open(); }
  ~PtyDevice() { close(); }

  void open() {
    std::string error;
    auto pty = flydar::io::PseudoTerminal::create(&error, link_);
    ASSERT_TRUE(pty) << error;
    pty_.emplace(std::move(*pty));
    stop_ = false;
    thread_ = std::thread([this] { run(); });
  }
  void close() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    pty_.reset();
  }
  void set_silent(bool silent) { silent_ = silent; }

 private:
  void run() {
    t::FakeRplidar device;
    std::vector<std::uint8_t> buf(512);
    std::int64_t start = 0;
    std::uint64_t frames = 0;
    while (!stop_) {
      const auto r = pty_->read(buf, 1);
      if (r.ok() && !silent_) device.receive(std::span(buf.data(), r.count));
      if (device.scanning() && !silent_) {
        const std::int64_t now = flydar::monotonic_now_ns();
        if (start == 0) {
          start = now;
          frames = 0;
        }
        const auto due = static_cast<std::uint64_t>((now - start) / 6'000'000);  // one ultra capsule per 6 ms
        if (due > frames) {
          device.stream_frames(due - frames);
          frames = due;
        }
      } else {
        start = 0;  // idle or silent: streaming restarts from now
      }
      auto out = device.take_tx();
      if (!out.empty() && !silent_) pty_->write(out, 20);
    }
  }
  std::string link_;
  std::optional<flydar::io::PseudoTerminal> pty_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> silent_{false};
};

GatewayConfig quick_config() {
  GatewayConfig c;
  c.client.response_timeout_s = 0.2;
  c.client.data_timeout_s = 0.2;
  c.client.reset_settle_s = 0.1;
  c.client.request_retries = 1;
  c.client.restarts_before_reconnect = 1;
  c.reconnect_interval_s = 0.05;
  return c;
}

struct Runner {
  explicit Runner(const std::string& path) : gateway(quick_config()), link(gateway, path, 256000, 0.05) {}
  LaserGateway gateway;
  GatewayLink link;
  std::size_t samples = 0;
  std::size_t wrong = 0;
  void run_for(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      link.step(2);
      for (const LaserBatch& b : gateway.take_batches()) {
        for (std::size_t k = 0; k < b.ranges_m.size(); ++k) {
          const double mm = t::FakeRplidar::default_distance_mm(b.first_index + k);
          if (b.quality[k] != 0 && std::abs(static_cast<double>(b.ranges_m[k]) * 1000.0 - mm) > 8.0) ++wrong;
        }
        samples += b.ranges_m.size();
      }
    }
  }
};

std::string temp_link(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("flydar-laser-link-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
}  // namespace

TEST(GatewayLink, StreamsFromAPseudoTerminal) {
  const std::string path = temp_link("normal");
  PtyDevice device(path);
  Runner r(path);
  r.run_for(1500ms);
  EXPECT_TRUE(r.gateway.scanning());
  EXPECT_GT(r.samples, 12000u);  // ~16,000 samples/s once started
  EXPECT_EQ(r.wrong, 0u);
  EXPECT_EQ(r.link.opens(), 1u);
}

TEST(GatewayLink, SilentDeviceIsRestartedThenReopened) {
  const std::string path = temp_link("silent");
  PtyDevice device(path);
  Runner r(path);
  r.run_for(800ms);
  ASSERT_TRUE(r.gateway.scanning());
  device.set_silent(true);
  r.run_for(1500ms);
  EXPECT_FALSE(r.gateway.scanning());
  EXPECT_GE(r.gateway.stats().client.silent_restarts, 1u);
  EXPECT_GE(r.link.link_losses(), 1u);  // asked for a reconnect, closed and reopened the port
  EXPECT_GE(r.link.opens(), 2u);
  device.set_silent(false);
  const std::size_t before = r.samples;
  r.run_for(1500ms);
  EXPECT_TRUE(r.gateway.scanning());
  EXPECT_GT(r.samples, before + 5000);
  EXPECT_EQ(r.wrong, 0u);
}

TEST(GatewayLink, DeviceThatDisappearsAndComesBackAtTheSamePath) {
  const std::string path = temp_link("replug");
  auto device = std::make_unique<PtyDevice>(path);
  Runner r(path);
  r.run_for(800ms);
  ASSERT_TRUE(r.gateway.scanning());
  device.reset();  // pty closed: reads fail at once
  r.run_for(500ms);
  EXPECT_FALSE(r.link.is_open());
  EXPECT_EQ(r.link.link_losses(), 1u);
  device = std::make_unique<PtyDevice>(path);  // a new pty behind the same symlink
  const std::size_t before = r.samples;
  r.run_for(1500ms);
  EXPECT_TRUE(r.link.is_open());
  EXPECT_TRUE(r.gateway.scanning());
  EXPECT_GT(r.samples, before + 10000);
  EXPECT_EQ(r.link.opens(), 2u);
  EXPECT_EQ(r.wrong, 0u);
  EXPECT_EQ(r.gateway.stats().stamper.streams, 2u);
}
