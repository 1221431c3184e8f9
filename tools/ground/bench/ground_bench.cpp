// bench-ground: what the ground station's Foxglove path costs, measured side by side in one run.
//  1. JSON encoding of each channel's message (the work a DDS callback does when a client subscribes).
//  2. Server::publish() as seen by the DDS callback, with no client, one client that reads, and one
//     that reads plus one that has stopped reading (the stalled client must not slow the publisher).
//  3. publish -> receive latency over loopback for a scan.
//  4. WebSocket frame parsing throughput (masked 64 KiB frames).
// Prints medians (and the 99th percentile where the tail matters) and ratios.
#include <fmt/format.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <thread>
#include <vector>

#include "flydar/common/time.hpp"
#include "flydar/ground/foxglove/messages.hpp"
#include "flydar/ground/foxglove/server.hpp"
#include "flydar/ground/ws/client.hpp"

namespace flydar::ground {
namespace {
using namespace std::chrono_literals;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// CPU time of this thread spent in `fn`, in microseconds, `reps` times (robust to a busy machine).
std::vector<double> cpu_us(int reps, const std::function<void()>& fn) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps));
  for (int i = 0; i < reps; ++i) {
    const std::int64_t a = thread_cpu_ns();
    fn();
    t.push_back(static_cast<double>(thread_cpu_ns() - a) / 1e3);
  }
  return t;
}

ScanSample make_scan(std::size_t n) {
  ScanSample s;
  s.end_ns = host_now_ns();
  s.start_ns = s.end_ns - 170'000'000;
  s.range_min_m = 0.1f;
  s.range_max_m = 40.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::numbers::pi / 2 - 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    s.angles_rad.push_back(static_cast<float>(a));
    s.ranges_m.push_back(static_cast<float>(3.0 + std::sin(3 * a)));
    s.quality.push_back(static_cast<std::uint8_t>(i % 255 + 1));
  }
  return s;
}

MapSample make_map(int side) {
  MapSample m;
  m.map = OccupancyMap::filled(side, side, 0.05, OccupancyMap::kUnknown, {-side * 0.025, -side * 0.025, 0.0});
  for (std::size_t i = 0; i < m.map.cells.size(); ++i) m.map.cells[i] = static_cast<std::int8_t>(i % 7 == 0 ? 100 : (i % 3 ? 0 : -1));
  return m;
}

void encoding_table() {
  RateSample r;
  r.stamp_ns = host_now_ns();
  r.rate_hz = 7.1;
  PoseSample p;
  const ScanSample scan = make_scan(2700);
  const MapSample map400 = make_map(400), map1000 = make_map(1000);
  std::vector<PoseSample> traj(5000);
  struct Row {
    const char* what;
    int reps;
    std::function<std::string()> fn;
  };
  const std::vector<Row> rows = {
      {"rate (flydar.Rate)", 2000, [&] { return foxglove::encode_rate(r); }},
      {"pose (foxglove.PoseInFrame)", 2000, [&] { return foxglove::encode_pose(p); }},
      {"scan, 2700 points (foxglove.LaserScan)", 200, [&] { return foxglove::encode_laser_scan(scan, &p); }},
      {"trajectory, 5000 poses (PosesInFrame)", 20, [&] { return foxglove::encode_trajectory(traj, 0); }},
      {"map 400 x 400 (foxglove.Grid)", 20, [&] { return foxglove::encode_grid(map400); }},
      {"map 1000 x 1000 (foxglove.Grid)", 10, [&] { return foxglove::encode_grid(map1000); }},
  };
  fmt::print("\n1. JSON encoding per message (thread CPU time)\n");
  fmt::print("  {:<42} {:>12} {:>12} {:>12}\n", "message", "median us", "p99 us", "bytes");
  for (const auto& row : rows) {
    std::size_t bytes = 0;
    const auto t = cpu_us(row.reps, [&] { bytes = row.fn().size(); });
    fmt::print("  {:<42} {:>12.1f} {:>12.1f} {:>12}\n", row.what, percentile(t, 0.5), percentile(t, 0.99), bytes);
  }
}

struct Reader {
  explicit Reader(std::uint16_t port, bool read) : client("127.0.0.1", port, {"foxglove.websocket.v1"}), reading(read) {
    client.receive(2s);  // serverInfo
    client.receive(2s);  // advertise
    client.send(ws::Opcode::Text, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
    if (reading) thread = std::thread([this] { run(); });
  }
  ~Reader() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
  void run() {
    while (!stop) {
      auto m = client.receive(50ms);
      if (m && m->opcode == ws::Opcode::Binary) {
        std::uint64_t sent_ns = 0;  // the publish time travels in the Message Data timestamp
        for (int k = 0; k < 8; ++k) sent_ns |= std::uint64_t(std::uint8_t(m->payload[std::size_t(5 + k)])) << (8 * k);
        latencies_us.push_back(static_cast<double>(monotonic_now_ns() - static_cast<std::int64_t>(sent_ns)) / 1e3);
        ++received;
      }
    }
  }
  ws::Client client;
  bool reading;
  std::atomic<bool> stop{false};
  std::atomic<int> received{0};
  std::vector<double> latencies_us;
  std::thread thread;
};

void publish_table() {
  const std::string payload = foxglove::encode_laser_scan(make_scan(2700), nullptr);
  ws::ServerOptions o;
  o.port = 0;
  o.queue_max_bytes = 4u << 20;
  foxglove::Server server(o, "bench");
  const auto channel = server.add_channel({"/scan", "foxglove.LaserScan", "{}", false});
  constexpr int kMessages = 2000;  // about 5 minutes of scans at 6.7 Hz, sent back to back at 1 kHz
  auto run = [&](const char* label) {
    std::vector<double> t;
    for (int i = 0; i < kMessages; ++i) {
      const std::int64_t a = monotonic_now_ns();
      server.publish(channel, static_cast<std::uint64_t>(a), [&] { return payload; });
      t.push_back(static_cast<double>(monotonic_now_ns() - a) / 1e3);
      std::this_thread::sleep_for(1ms);
    }
    return std::make_pair(std::string(label), t);
  };
  std::vector<std::pair<std::string, std::vector<double>>> rows;
  rows.push_back(run("no client"));
  std::vector<double> latency;
  int received_fast = 0;
  {
    Reader fast(server.port(), true);
    std::this_thread::sleep_for(200ms);
    rows.push_back(run("1 client reading"));
    std::this_thread::sleep_for(200ms);
    fast.stop = true;
    fast.thread.join();
    latency = fast.latencies_us;
  }
  std::uint64_t dropped_before = server.counters().socket.frames_dropped;
  {
    Reader fast(server.port(), true);
    Reader stalled(server.port(), false);
    std::this_thread::sleep_for(200ms);
    rows.push_back(run("1 reading + 1 stalled client"));
    std::this_thread::sleep_for(200ms);
    fast.stop = true;
    fast.thread.join();
    received_fast = fast.received;
  }
  const std::uint64_t dropped = server.counters().socket.frames_dropped - dropped_before;
  fmt::print("\n2. publish() in the DDS callback (wall time), {} scans of {} bytes, 1 ms apart\n", kMessages, payload.size());
  fmt::print("  {:<32} {:>12} {:>12} {:>12} {:>10}\n", "clients", "median us", "p99 us", "max us", "x median");
  const double base = percentile(rows[1].second, 0.5);
  for (const auto& [label, t] : rows) {
    fmt::print("  {:<32} {:>12.1f} {:>12.1f} {:>12.1f} {:>10.2f}\n", label, percentile(t, 0.5), percentile(t, 0.99),
               *std::max_element(t.begin(), t.end()), percentile(t, 0.5) / base);
  }
  fmt::print("  with the stalled client: the reading client got {} of {}; {} frames dropped for the stalled one "
             "(queue {} MiB)\n",
             received_fast, kMessages, dropped, o.queue_max_bytes >> 20);
  fmt::print("\n3. publish -> receive over loopback (scan, one reading client)\n");
  fmt::print("  median {:.1f} us, p99 {:.1f} us, {} messages\n", percentile(latency, 0.5), percentile(latency, 0.99), latency.size());
}

void parser_table() {
  const std::string body(64 * 1024, 'x');
  std::string stream;
  for (int i = 0; i < 64; ++i) stream += ws::encode_frame(ws::Opcode::Binary, body, true, ws::MaskKey{1, 2, 3, 4});
  const auto t = cpu_us(50, [&] {
    ws::FrameParser p(ws::FrameParser::Side::Server, 1 << 20);
    p.feed(stream);
    int n = 0;
    while (p.next()) ++n;
    if (n != 64) std::abort();
  });
  const double mb = static_cast<double>(stream.size()) / 1e6;
  fmt::print("\n4. frame parsing (64 masked frames of 64 KiB, thread CPU time)\n  median {:.0f} us for {:.1f} MB: {:.0f} MB/s\n",
             percentile(t, 0.5), mb, mb / (percentile(t, 0.5) / 1e6));
}
}  // namespace
}  // namespace flydar::ground

int main() {
  fmt::print("bench-ground (Release build recommended; 2 shared cores here)\n");
  flydar::ground::encoding_table();
  flydar::ground::publish_table();
  flydar::ground::parser_table();
  return 0;
}
