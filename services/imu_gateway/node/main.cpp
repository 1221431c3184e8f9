// flydar-imu-gateway: MAVLink from PX4 (HIGHRES_IMU, SCALED_IMU, RAW_IMU) -> flydar/imu.
//
//   flydar-imu-gateway --device udp://:14550            listen for an autopilot
//   flydar-imu-gateway --device udpout://192.168.1.5:14550   talk to it (sends a 1 Hz heartbeat)
//   flydar-imu-gateway --device serial:///dev/ttyACM0:921600
//   flydar-imu-gateway --device flight.tlog [--replay fast]   a QGroundControl log or raw capture
//
// Live streams are read in batches: every --read-period-ms (default 5) the gateway takes all queued
// datagrams or bytes at once (UDP: each with its kernel receive time), one wake-up per period.
//
// Publishes ImuSample on flydar/imu (--publish samples, the default), or one ImuBatch per read on
// flydar/imu_batch (--publish batches: one DDS sample per read instead of one per measurement, what
// the onboard set uses), or both; health (frames in, samples out, rejections by reason, link
// sequence gaps as drops, latency) on flydar/health.
#include <chrono>
#include <fstream>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "batcher.hpp"
#include "convert.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/imu_gateway/config.hpp"
#include "flydar/imu_gateway/parser.hpp"
#include "flydar/imu_gateway/tlog.hpp"
#include "sources.hpp"

namespace flydar::imu {
namespace {
using namespace std::chrono_literals;

struct Options {
  cli::CommonOptions common;
  SampleBuilderConfig gateway;
  std::string device;
  std::uint32_t baud = 921600;
  std::string replay = "realtime";
  double read_period_ms = 5.0;  // live streams: one read batch per period (the estimator's 200 Hz tick)
  std::string publish = "samples";  // samples (flydar/imu) | batches (flydar/imu_batch) | both
};

// Parser + sample builder + writer(s), with the health bookkeeping. With batches, the samples of
// one read (every chunk fed until end_read(): one device read, or one recording chunk) leave as one
// ImuBatch (or several if long).
class Pipeline {
 public:
  Pipeline(dds::Node& node, const SampleBuilderConfig& config, const dds::EndpointOptions& writer_options,
           const std::string& publish)
      : node_(node), builder_(config), batcher_([this](const msg::ImuBatch& b) { write_batch(b); }) {
    if (publish != "batches") writer_.emplace(node.participant(), topics::kImu, writer_options);
    if (publish != "samples") batch_writer_.emplace(node.participant(), topics::kImuBatch, writer_options);
  }

  // Bytes that arrived at `arrival_ns` (nullopt: a recording without arrival times).
  // `before_publish` may hold a sample back (replay pacing).
  template <typename Pace>
  void feed(std::span<const std::uint8_t> bytes, std::optional<std::int64_t> arrival_ns, Pace&& before_publish) {
    parser_.feed(bytes, [&](const mavlink::Frame& f) {
      node_.health().in();
      const auto r = builder_.add(f, arrival_ns);
      if (r.rejected) node_.health().reject(r.rejected);
      if (!r.sample) return;
      before_publish(*r.sample);
      const msg::ImuSample m = to_msg(*r.sample);
      if (batch_writer_) {
        batcher_.add(m);  // counted when its batch is written
        if (writer_ && !writer_->write(m)) node_.health().drop("writer_refused");
      } else if (writer_->write(m)) {
        count_out(1, m);
      } else {
        node_.health().drop("writer_refused");
      }
    });
  }
  void feed(std::span<const std::uint8_t> bytes, std::optional<std::int64_t> arrival_ns) {
    feed(bytes, arrival_ns, [](const ImuSample&) {});
  }
  std::uint64_t published() const { return writer_ ? writer_->written() : published_in_batches_; }
  const mavlink::Parser& parser() const { return parser_; }

  // After each read (live) or record/chunk (file): the batch leaves, parser counters -> health.
  void end_read() {
    flush_batch();
    sync_parser_counters();
  }
  void flush_batch() { batcher_.flush(); }

 private:
  // Parser counters that grew since the last call -> health.
  void sync_parser_counters() {
    const auto& s = parser_.stats();
    const std::pair<const char*, std::uint64_t> now[] = {
        {"crc_error", s.crc_errors}, {"length_error", s.length_errors}, {"unsupported_flags", s.unsupported_flags}};
    for (const auto& [name, value] : now) {
      auto& last = last_[name];
      if (value > last) node_.health().reject(name, value - last);
      last = value;
    }
    auto& last_gap = last_["link_sequence_gap"];
    if (s.sequence_gaps > last_gap) node_.health().drop("link_sequence_gap", s.sequence_gaps - last_gap);
    last_gap = s.sequence_gaps;
  }

  void write_batch(const msg::ImuBatch& b) {
    const auto n = b.samples().size();
    if (batch_writer_->write(b)) {
      published_in_batches_ += n;
      count_out(n, b.samples().front());  // latency of the oldest: what waited longest
    } else {
      node_.health().drop("writer_refused", n);
    }
  }
  void count_out(std::uint64_t n, const msg::ImuSample& sample) {
    node_.health().out(n);
    node_.health().latency_s(ns_to_s(host_now_ns() - dds::from_msg_time(sample.stamp())));
  }

  dds::Node& node_;
  mavlink::Parser parser_;
  SampleBuilder builder_;
  std::optional<dds::Writer<msg::ImuSample>> writer_;
  std::optional<dds::Writer<msg::ImuBatch>> batch_writer_;
  Batcher batcher_;
  std::uint64_t published_in_batches_ = 0;
  std::map<std::string, std::uint64_t> last_;
};

// Reads in batches: after one wake-up it takes everything queued, hands it on, then sleeps until
// `read_period_ms` after that wake-up so the next batch accumulates (1 kHz datagrams -> one
// wake-up per period instead of one per datagram; arrival times are the kernel's, per datagram).
int run_stream(const io::DeviceUrl& url, double read_period_ms, Pipeline& pipeline) {
  std::string error;
  auto source = open_stream(url, &error);
  if (!source) throw cli::UsageError(url.original + ": " + error);
  spdlog::info("reading {} (batches every {} ms)", source->describe(), read_period_ms);
  std::vector<std::uint8_t> buf(256 * 1024);
  std::vector<Chunk> chunks;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(read_period_ms * 1e6));
  std::int64_t last_poll = 0;
  while (!shutdown::requested()) {
    chunks.clear();
    const auto r = source->read_batch(buf, 100, chunks);
    const auto woke = std::chrono::steady_clock::now();
    for (const Chunk& c : chunks) pipeline.feed(std::span<const std::uint8_t>(buf.data() + c.offset, c.size), c.arrival_ns);
    pipeline.end_read();
    if (r.status == io::IoStatus::Error) spdlog::warn("{}: {}", source->describe(), r.message);
    const std::int64_t now = host_now_ns();
    if (now - last_poll > 100 * kNsPerMs) {
      source->poll(now);
      last_poll = now;
    }
    if (r.ok() && period.count() > 0) std::this_thread::sleep_until(woke + period);
    // A closed serial port or a failing socket returns at once: wait for poll() to reopen it
    // instead of spinning (and logging) at full speed.
    if (r.status == io::IoStatus::Closed || r.status == io::IoStatus::Error) std::this_thread::sleep_for(100ms);
  }
  return cli::kExitOk;
}

// Replays a recording: fast (as quick as DDS takes it, original stamps) or at its original
// timing (stamps on today's clock).
int run_file(const std::string& path, bool realtime, Pipeline& pipeline) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw cli::UsageError("cannot open " + path);
  char head[9] = {};
  in.read(head, 9);
  in.clear();
  in.seekg(0);
  const auto magic = [](char c) {
    return static_cast<std::uint8_t>(c) == mavlink::kMagicV1 || static_cast<std::uint8_t>(c) == mavlink::kMagicV2;
  };
  const bool tlog = path.ends_with(".tlog") || (!magic(head[0]) && magic(head[8]));
  const std::int64_t host0 = host_now_ns();
  std::optional<std::int64_t> first;  // first stamp (tlog) or device time (raw), ns
  auto wait_until = [&](std::int64_t t_ns) {
    if (!first) first = t_ns;
    const auto due = host0 + (t_ns - *first);
    const auto now = host_now_ns();
    if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
  };
  spdlog::info("replaying {} ({}) {}", path, tlog ? "tlog" : "raw MAVLink", realtime ? "at its original timing" : "fast");
  if (tlog) {
    mavlink::TlogReader reader(in);
    while (auto rec = reader.next()) {
      if (shutdown::requested()) break;
      const std::int64_t stamp = static_cast<std::int64_t>(rec->utc_us) * kNsPerUs;
      if (realtime) wait_until(stamp);
      pipeline.feed(rec->frame, realtime ? host_now_ns() : stamp);
      pipeline.end_read();
    }
    if (reader.bytes_skipped()) spdlog::warn("{}: {} bytes between records skipped", path, reader.bytes_skipped());
  } else {
    std::vector<char> buf(16384);
    while (in && !shutdown::requested()) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      const auto bytes = std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(buf.data()),
                                                       static_cast<std::size_t>(in.gcount()));
      if (!realtime) {
        pipeline.feed(bytes, std::nullopt);
      } else {
        pipeline.feed(bytes, std::nullopt, [&](const ImuSample& s) {
          pipeline.flush_batch();  // what was due leaves before the wait
          wait_until(static_cast<std::int64_t>(s.device_time_us) * kNsPerUs);
        });
      }
      pipeline.end_read();
    }
  }
  const auto& st = pipeline.parser().stats();
  spdlog::info("{}: {} frames, {} samples published, {} CRC errors, {} sequence gaps", path, st.frames,
               pipeline.published(), st.crc_errors, st.sequence_gaps);
  std::this_thread::sleep_for(500ms);  // let reliable readers take the last samples
  return cli::kExitOk;
}

int run(int argc, char** argv) {
  Options o;
  if (const auto path = cli::find_config_path(argc, argv)) {
    ConfigMap map = ConfigMap::load_file(*path);
    map.get("device", o.device).get("baud", o.baud, 50u, 20'000'000u);
    map.get("replay", o.replay).get("read_period_ms", o.read_period_ms, 0.0, 50.0);
    map.get_enum("publish", o.publish, {{"samples", "samples"}, {"batches", "batches"}, {"both", "both"}});
    ConfigMap g = map.section("gateway");
    load(g, o.gateway);
    map.finish();
  }
  CLI::App app{"flydar-imu-gateway: MAVLink IMU messages from PX4 (serial, UDP or a recording) -> flydar/imu."};
  cli::add_common(app, o.common);
  app.add_option("--device", o.device, "udp://[host]:port | udpout://host:port | serial:///dev/tty..[:baud] | FILE");
  app.add_option("--baud", o.baud, "serial baud rate when the URL has none")->capture_default_str();
  app.add_option("--replay", o.replay, "files: realtime (original timing) or fast")
      ->check(CLI::IsMember({"realtime", "fast"}))
      ->capture_default_str();
  app.add_option("--read-period-ms", o.read_period_ms,
                 "live streams: read what arrived once per period, ms (0: on every arrival; adds up to this latency)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--publish", o.publish,
                 "samples: flydar/imu, one DDS sample per measurement; batches: flydar/imu_batch, one per read; both")
      ->check(CLI::IsMember({"samples", "batches", "both"}))
      ->capture_default_str();
  double range_dps = o.gateway.gyro_range_rad_s * 180.0 / 3.141592653589793;
  app.add_option("--gyro-range-dps", range_dps, "gyro full-scale range, deg/s")->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  o.gateway.gyro_range_rad_s = range_dps * 3.141592653589793 / 180.0;
  if (o.device.empty()) throw cli::UsageError("--device is required (or device: in the config)");
  std::string error;
  const auto url = io::parse_device_url(o.device, o.baud, &error);
  if (!url) throw cli::UsageError("--device " + o.device + ": " + error);

  dds::Node node("imu-gateway", o.common);
  // Synchronous publishing: asynchronous (a burst in one datagram) was measured no cheaper for the
  // set (bench-soak --compare: the gateway's extra thread hand-off ate the reader's saving).
  Pipeline pipeline(node, o.gateway, dds::EndpointOptions{}, o.publish);
  if (url->kind == io::DeviceUrl::Kind::File) return run_file(url->path, o.replay == "realtime", pipeline);
  return run_stream(*url, o.read_period_ms, pipeline);
}

}  // namespace
}  // namespace flydar::imu

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-imu-gateway", [&] { return flydar::imu::run(argc, argv); });
}
