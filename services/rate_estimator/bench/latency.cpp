// bench-rate-latency: IMU frame sent to the gateway (UDP, loopback) -> RateEstimate received here,
// through flydar-imu-gateway and flydar-rate-estimator (two DDS hops), printed beside the raw
// two-hop Fast DDS latency measured in the same run (this process -> an echo process -> here, with
// ImuSample-sized samples, at the same rate).
//
//   bench-rate-latency [--seconds S] [--method own|paper]
//
// Which frame made a tick: ticks lie on the 200 Hz grid and are computed when the first sample at
// or after them arrives; that sample is found among the ImuSamples this process also receives
// (by stamp), and its frame's send time is known here.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include <CLI/CLI.hpp>

#include "flydar/common/health.hpp"
#include "flydar/common/io/udp.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/testing/process.hpp"
#include "mavlink_stream.hpp"
#include "synthetic.hpp"

using namespace flydar;
using namespace std::chrono_literals;

namespace {
constexpr const char* kPing = "bench/rate_latency/ping";
constexpr const char* kPong = "bench/rate_latency/pong";

int echo(int domain) {
  shutdown::install();
  flydar::dds::ParticipantOptions po;
  po.name = "rate-latency-echo";
  po.domain = domain;
  flydar::dds::Participant p(po);
  flydar::dds::Writer<msg::ImuSample> out(p, kPong);
  flydar::dds::Reader<msg::ImuSample> in(p, kPing, [&](const msg::ImuSample& s, const eprosima::fastdds::dds::SampleInfo&) {
    out.write(s);
  });
  std::printf("echo ready\n");
  std::fflush(stdout);
  while (!shutdown::wait_for(100ms)) {
  }
  return 0;
}

void print_row(const char* what, std::vector<double> v) {
  if (v.empty()) {
    std::printf("| %s | 0 | - | - | - |\n", what);
    return;
  }
  const std::size_t n = v.size();
  const double p50 = percentile(v, 0.5), p99 = percentile(v, 0.99), mx = v.back();
  std::printf("| %s | %zu | %.3f | %.3f | %.3f |\n", what, n, p50, p99, mx);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench-rate-latency: gateway + estimator latency beside raw two-hop DDS latency"};
  double seconds = 10;
  std::string method = "own";
  int echo_domain = -1;
  app.add_option("--seconds", seconds, "how long to stream")->capture_default_str();
  app.add_option("--method", method, "estimator method")->check(CLI::IsMember({"own", "paper"}));
  app.add_option("--echo", echo_domain, "(internal) run as the echo process on this DDS domain");
  CLI11_PARSE(app, argc, argv);
  if (echo_domain >= 0) return echo(echo_domain);

  const int domain = flydar::testing::unique_domain();
  const std::map<std::string, std::string> env = {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)},
                                                  {"FLYDAR_LOG_LEVEL", "warn"}};
  std::uint16_t port = 0;
  {
    auto probe = io::UdpSocket::bind({"127.0.0.1", 0});
    port = probe->local_port();
  }
  flydar::testing::ChildProcess gateway(flydar::testing::bin_path("flydar-imu-gateway"),
                                        {"--device", "udp://127.0.0.1:" + std::to_string(port)}, env);
  flydar::testing::ChildProcess estimator(flydar::testing::bin_path("flydar-rate-estimator"), {"--method", method},
                                          env);
  flydar::testing::ChildProcess echoer(argv[0], {"--echo", std::to_string(domain)}, env);

  flydar::dds::ParticipantOptions po;
  po.name = "rate-latency";
  po.domain = domain;
  flydar::dds::Participant participant(po);
  std::mutex mutex;
  std::vector<std::pair<std::int64_t, std::int64_t>> rates;       // (tick stamp, received)
  std::vector<std::pair<std::int64_t, std::uint64_t>> imu;        // (stamp, device us)
  std::vector<double> raw_ms;
  flydar::dds::Reader<msg::RateEstimate> rate_reader(participant, topics::kRate,
                                             [&](const msg::RateEstimate& m, const eprosima::fastdds::dds::SampleInfo&) {
                                               const auto now = host_now_ns();
                                               std::lock_guard lock(mutex);
                                               rates.emplace_back(flydar::dds::from_msg_time(m.stamp()), now);
                                             });
  flydar::dds::Reader<msg::ImuSample> imu_reader(participant, topics::kImu,
                                         [&](const msg::ImuSample& m, const eprosima::fastdds::dds::SampleInfo&) {
                                           std::lock_guard lock(mutex);
                                           imu.emplace_back(flydar::dds::from_msg_time(m.stamp()), m.device_time_us());
                                         });
  flydar::dds::Writer<msg::ImuSample> ping(participant, kPing);
  flydar::dds::Reader<msg::ImuSample> pong(participant, kPong, [&](const msg::ImuSample& m, const eprosima::fastdds::dds::SampleInfo&) {
    const auto now = host_now_ns();
    std::lock_guard lock(mutex);
    raw_ms.push_back(ns_to_s(now - flydar::dds::from_msg_time(m.stamp())) * 1e3);
  });
  if (!rate_reader.wait_for_matched(1, 20s) || !imu_reader.wait_for_matched(1, 20s) || !ping.wait_for_matched(1, 20s) ||
      !pong.wait_for_matched(1, 20s)) {
    std::fprintf(stderr, "bench-rate-latency: the processes did not come up\n");
    return 1;
  }
  std::this_thread::sleep_for(500ms);

  rate::testing::SyntheticConfig c;
  c.command = {{0.0, 8.0}};
  c.duration_s = seconds;
  c.imu_hz = 200;
  const auto run = rate::testing::generate(c);
  const auto frames = rate::testing::encode_stream(run.samples);
  auto sock = io::UdpSocket::bind({"127.0.0.1", 0});
  sock->connect({"127.0.0.1", port});
  std::map<std::uint64_t, std::int64_t> sent;  // device us -> send time
  const std::int64_t host0 = host_now_ns() + 100 * kNsPerMs;
  msg::ImuSample probe;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::int64_t due = host0 + run.samples[i].t_ns;
    const std::int64_t now = host_now_ns();
    if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
    const std::int64_t t_send = host_now_ns();
    sock->send(frames[i]);
    sent[static_cast<std::uint64_t>(run.samples[i].t_ns / 1000)] = t_send;
    probe.stamp(flydar::dds::to_msg_time(host_now_ns()));
    ping.write(probe);
  }
  std::this_thread::sleep_for(500ms);

  std::vector<double> chain_ms;
  {
    std::lock_guard lock(mutex);
    std::sort(imu.begin(), imu.end());
    for (const auto& [tick, received] : rates) {
      const auto it = std::lower_bound(imu.begin(), imu.end(), std::make_pair(tick, std::uint64_t{0}));
      if (it == imu.end()) continue;
      const auto s = sent.find(it->second);
      if (s == sent.end()) continue;
      chain_ms.push_back(ns_to_s(received - s->second) * 1e3);
    }
  }
  std::printf("## Latency (%s, %.0f s at 200 Hz IMU / 200 Hz tick, loopback, same run)\n\n", method.c_str(), seconds);
  std::printf("| path | samples | p50 (ms) | p99 (ms) | max (ms) |\n|---|---|---|---|---|\n");
  print_row("IMU frame sent to the gateway -> RateEstimate received (UDP + 2 DDS hops + parsing + estimation)",
            chain_ms);
  print_row("raw two-hop Fast DDS (here -> echo -> here)", raw_ms);
  estimator.stop();
  gateway.stop();
  echoer.stop();
  return 0;
}
