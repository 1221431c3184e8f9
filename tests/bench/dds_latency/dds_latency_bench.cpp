// DDS round-trip latency through the project's wrappers (flydar::dds::Writer/Reader) and through
// the raw Fast DDS API, measured side by side in one run between two processes on loopback.
//
//   bench-dds_latency [--rounds N] [--samples-per-round M]
//
// An echo process returns every ping. The measuring process alternates the two paths round by
// round (wrapped, raw, wrapped, ...) so machine noise hits both alike, for 64 B and 16 KB
// payloads (RangeBatch with 2 and 4082 ranges), and prints p50/p99 and the wrapper/raw ratio.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <mutex>

#include "flydar/common/health.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {
using namespace std::chrono_literals;
using namespace eprosima::fastdds::dds;
using Sample = msg::RangeBatch;

constexpr const char* kPingWrapped = "bench/ping/wrapped";
constexpr const char* kPongWrapped = "bench/pong/wrapped";
constexpr const char* kPingRaw = "bench/ping/raw";
constexpr const char* kPongRaw = "bench/pong/raw";

// The raw path: plain DataWriter / DataReader with the same QoS the wrappers would use.
class RawEndpoint : public DataReaderListener {
 public:
  using Fn = std::function<void(Sample&)>;
  RawEndpoint(dds::Participant& p, const char* out_topic, const char* in_topic, Fn fn) : p_(p), fn_(std::move(fn)) {
    auto* to = p.topic(out_topic, TypeSupport(new msg::RangeBatchPubSubType()));
    auto* ti = p.topic(in_topic, TypeSupport(new msg::RangeBatchPubSubType()));
    dds::EndpointOptions opt;
    opt.from_profile = false;
    writer_ = p.publisher()->create_datawriter(to, dds::writer_qos(p.publisher(), out_topic, opt));
    reader_ = p.subscriber()->create_datareader(ti, dds::reader_qos(p.subscriber(), in_topic, opt), this);
  }
  ~RawEndpoint() override {
    reader_->set_listener(nullptr);
    p_.subscriber()->delete_datareader(reader_);
    p_.publisher()->delete_datawriter(writer_);
  }
  void on_data_available(DataReader* r) override {
    SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) fn_(sample_);
    }
  }
  void on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& s) override { matched = s.current_count; }
  bool write(Sample& s) { return writer_->write(&s); }
  std::atomic<int> matched{0};

 private:
  dds::Participant& p_;
  Fn fn_;
  Sample sample_;
  DataWriter* writer_ = nullptr;
  DataReader* reader_ = nullptr;
};

int run_echo() {
  shutdown::install();
  dds::Participant p({"bench-echo", "", "", -1});
  dds::Writer<Sample> pong(p, kPongWrapped);
  dds::Reader<Sample> ping(p, kPingWrapped, [&](const Sample& s, const SampleInfo&) { pong.write(s); });
  std::unique_ptr<RawEndpoint> raw;
  raw = std::make_unique<RawEndpoint>(p, kPongRaw, kPingRaw, [&](Sample& s) { raw->write(s); });
  while (!shutdown::wait_for(100ms)) {
  }
  return 0;
}

struct Waiter {
  std::mutex m;
  std::condition_variable cv;
  std::uint32_t last = 0;
  void arrived(std::uint32_t seq) {
    {
      std::lock_guard lock(m);
      last = seq;
    }
    cv.notify_one();
  }
  bool wait(std::uint32_t seq) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, 2s, [&] { return last == seq; });
  }
};

int run_measure(int rounds, int per_round) {
  const std::string self = "/proc/self/exe";
  char exe[4096] = {0};
  if (readlink(self.c_str(), exe, sizeof exe - 1) < 0) return 1;
  const std::string domain = std::to_string(testing::unique_domain());
  setenv("FLYDAR_DDS_DOMAIN", domain.c_str(), 1);
  testing::ChildProcess echo(exe, {"--echo"}, {{"FLYDAR_DDS_DOMAIN", domain}});

  dds::Participant p({"bench-measure", "", "", -1});
  Waiter wrapped_wait, raw_wait;
  dds::Writer<Sample> ping(p, kPingWrapped);
  dds::Reader<Sample> pong(p, kPongWrapped, [&](const Sample& s, const SampleInfo&) { wrapped_wait.arrived(s.seq()); });
  RawEndpoint raw(p, kPingRaw, kPongRaw, [&](Sample& s) { raw_wait.arrived(s.seq()); });
  if (!ping.wait_for_matched(1, 20s) || !pong.wait_for_matched(1, 20s)) {
    std::fprintf(stderr, "echo process did not match\n");
    return 1;
  }
  while (raw.matched.load() < 1) std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(300ms);

  std::printf("DDS round trip (two processes, loopback UDPv4, reliable), %d rounds x %d samples per path\n", rounds,
              per_round);
  std::printf("| payload | path | p50 (us) | p99 (us) | samples |\n|---|---|---|---|---|\n");
  struct Row {
    std::vector<double> wrapped, raw;
  };
  for (std::size_t n_ranges : {std::size_t{2}, std::size_t{4082}}) {  // 64 B and 16 KB serialised
    Sample s;
    s.ranges_m().assign(n_ranges, 1.25f);
    msg::RangeBatchPubSubType t;
    const auto payload = t.getSerializedSizeProvider(&s)();
    Row row;
    std::uint32_t seq = 0;
    auto measure = [&](auto write, Waiter& w, std::vector<double>& out, int n) {
      for (int i = 0; i < n; ++i) {
        s.seq(++seq);
        const std::int64_t t0 = monotonic_now_ns();
        write();
        if (!w.wait(seq)) {
          std::fprintf(stderr, "timeout waiting for echo %u\n", seq);
          continue;
        }
        out.push_back(static_cast<double>(monotonic_now_ns() - t0) * 1e-3);
      }
    };
    // Warm-up, then alternate paths per round.
    measure([&] { ping.write(s); }, wrapped_wait, row.wrapped, 50);
    measure([&] { raw.write(s); }, raw_wait, row.raw, 50);
    row.wrapped.clear();
    row.raw.clear();
    for (int r = 0; r < rounds; ++r) {
      measure([&] { ping.write(s); }, wrapped_wait, row.wrapped, per_round);
      measure([&] { raw.write(s); }, raw_wait, row.raw, per_round);
    }
    const double wp50 = percentile(row.wrapped, 0.5), wp99 = percentile(row.wrapped, 0.99);
    const double rp50 = percentile(row.raw, 0.5), rp99 = percentile(row.raw, 0.99);
    const std::string label = payload < 1024 ? std::to_string(payload) + " B" : std::to_string(payload / 1024) + " KB";
    std::printf("| %s | raw Fast DDS | %.1f | %.1f | %zu |\n", label.c_str(), rp50, rp99, row.raw.size());
    std::printf("| %s | flydar::dds wrappers | %.1f | %.1f | %zu |\n", label.c_str(), wp50, wp99, row.wrapped.size());
    std::printf("| %s | wrapper / raw | %.3f | %.3f | |\n", label.c_str(), wp50 / rp50, wp99 / rp99);
  }
  echo.stop();
  return 0;
}

}  // namespace
}  // namespace flydar

int main(int argc, char** argv) {
  CLI::App app{"DDS round-trip latency: project wrappers vs raw Fast DDS, side by side", "bench-dds_latency"};
  bool echo = false;
  int rounds = 20, per_round = 100;
  app.add_flag("--echo", echo, "Run as the echo process (used internally)");
  app.add_option("--rounds", rounds, "Alternating rounds per payload size");
  app.add_option("--samples-per-round", per_round, "Round trips per path per round");
  CLI11_PARSE(app, argc, argv);
  return echo ? flydar::run_echo() : flydar::run_measure(rounds, per_round);
}
