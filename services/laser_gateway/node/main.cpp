// flydar-laser-gateway: an RPLIDAR (the A3's laser module, fixed to the airframe) on a serial port
// or pseudo-terminal -> flydar/laser (RangeBatch). Sample times come from the sample index and the
// clock mapper, never from arrival; no-return samples are kept (range 0, quality 0).
//
//   flydar-laser-gateway [--config laser_gateway.yaml] [--device serial:///dev/ttyUSB0:256000]
//                        [--scan-mode ultra|express|standard] [--sample-rate-hz 16000] ...
//   flydar-laser-gateway --input laser.bin --output laser.csv      (offline: a recorded byte stream)
//
// Publishes: flydar/laser (RangeBatch), flydar/health. Subscribes: nothing.
#include <fstream>
#include <iostream>
#include <map>

#include "convert.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/io/device_url.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/laser_gateway/gateway.hpp"
#include "link.hpp"

namespace flydar::laser {
namespace {

struct Options {
  cli::CommonOptions common;
  GatewayConfig gateway;
  std::string scan_mode;
  std::string input;
  std::string output;
  double read_pause_ms = 5.0;  // bytes accumulate this long between reads (fewer wake-ups)
};

// Core counters are cumulative; HealthCounters counts increments.
class HealthSync {
 public:
  void update(HealthCounters& h, const GatewayStats& s) {
    push(h, "in", s.parser.samples, [&](std::uint64_t d) { h.in(d); });
    push(h, "out", s.stamper.samples - s.stamper.unstamped_dropped, [&](std::uint64_t d) { h.out(d); });
    push(h, "bad_checksum", s.parser.bad_checksums, [&](std::uint64_t d) { h.reject("bad_checksum", d); });
    push(h, "bad_node", s.parser.bad_nodes, [&](std::uint64_t d) { h.reject("bad_node", d); });
    push(h, "bad_descriptor", s.parser.bad_descriptors, [&](std::uint64_t d) { h.reject("bad_descriptor", d); });
    push(h, "bytes_skipped", s.parser.bytes_skipped, [&](std::uint64_t d) { h.reject("bytes_skipped", d); });
    push(h, "samples_lost", s.parser.samples_lost, [&](std::uint64_t d) { h.drop("samples_lost", d); });
    push(h, "undecodable", s.parser.samples_undecodable, [&](std::uint64_t d) { h.drop("undecodable", d); });
    push(h, "unstamped", s.stamper.unstamped_dropped, [&](std::uint64_t d) { h.drop("unstamped", d); });
    push(h, "silent_restarts", s.client.silent_restarts, [&](std::uint64_t d) { h.drop("silent_restarts", d); });
  }

 private:
  template <typename F>
  void push(HealthCounters&, const std::string& key, std::uint64_t total, F&& f) {
    std::uint64_t& last = last_[key];
    if (total > last) f(total - last);
    last = total;
  }
  std::map<std::string, std::uint64_t> last_;
};

void log_event(const ClientEvent& e) {
  switch (e.level) {
    case ClientEvent::Level::Info: spdlog::info("{}", e.text); break;
    case ClientEvent::Level::Warn: spdlog::warn("{}", e.text); break;
    case ClientEvent::Level::Error: spdlog::error("{}", e.text); break;
  }
}

int run_live(const Options& o) {
  std::string error;
  const auto url = io::parse_device_url(o.gateway.device, o.gateway.baud, &error);
  if (!url) throw cli::UsageError("--device: " + error);
  if (url->kind == io::DeviceUrl::Kind::UdpIn || url->kind == io::DeviceUrl::Kind::UdpOut) {
    throw cli::UsageError("--device: the laser speaks over a serial line, not " + url->original);
  }
  // A bare path (e.g. a pty symlink) carries no baud rate: the configured one applies.
  GatewayConfig config = o.gateway;
  config.baud = url->baud != 0 ? url->baud : o.gateway.baud;
  config.stamper.baud = config.baud;
  dds::Node node("laser-gateway", o.common);
  dds::Writer<msg::RangeBatch> writer(node.participant(), topics::kLaser);
  LaserGateway gateway(config);
  GatewayLink link(gateway, url->path, config.baud, o.gateway.reconnect_interval_s, o.read_pause_ms * 1e-3);
  HealthSync sync;
  spdlog::info("device {} at {} baud, {} scan, {} samples/s, batches of {}", url->path, config.baud,
               scan_mode_name(o.gateway.client.scan_mode), o.gateway.stamper.sample_rate_hz,
               o.gateway.stamper.batch_samples);
  bool was_scanning = false;
  std::int64_t next_health_ns = 0;
  while (!shutdown::requested()) {
    link.step(5);
    for (const auto& m : link.take_messages()) spdlog::info("{}", m);
    for (const auto& e : gateway.take_events()) log_event(e);
    const std::int64_t now = host_now_ns();
    for (const LaserBatch& b : gateway.take_batches()) {
      writer.write(to_msg(b, o.gateway.range_min_m, o.gateway.range_max_m));
      const double last_sample_s = static_cast<double>(b.ranges_m.size() - 1) * b.sample_period_s;
      node.health().latency_s(ns_to_s(now - b.first_ns) - last_sample_s);
    }
    if (now >= next_health_ns) {  // counters to the health publisher at 10 Hz (it publishes at 1 Hz)
      sync.update(node.health(), gateway.stats());
      next_health_ns = now + 100 * kNsPerMs;
    }
    if (gateway.scanning() != was_scanning) {
      was_scanning = gateway.scanning();
      node.health().status(was_scanning ? 0 : 1,
                           was_scanning ? "" : std::string("not scanning: ") + state_name(gateway.client().state()));
    }
  }
  link.close();
  for (const LaserBatch& b : gateway.take_batches()) writer.write(to_msg(b, o.gateway.range_min_m, o.gateway.range_max_m));
  sync.update(node.health(), gateway.stats());
  spdlog::info("stopped: {} samples, {} batches, {} bad checksums, {} samples lost, {} link losses",
               gateway.stats().parser.samples, gateway.stats().stamper.batches, gateway.stats().parser.bad_checksums,
               gateway.stats().parser.samples_lost, link.link_losses());
  return cli::kExitOk;
}

// Offline: a recorded device byte stream (what the device sent, e.g. flydar-sim --laser FILE)
// decoded and timed by index alone (t = index / sample rate), written as CSV.
int run_offline(const Options& o) {
  log::init("laser-gateway", o.common.log_level);
  std::ifstream in(o.input, std::ios::binary);
  if (!in) throw cli::UsageError("--input: cannot read " + o.input);
  std::ofstream out(o.output.empty() ? "/dev/stdout" : o.output);
  if (!out) throw cli::UsageError("--output: cannot write " + o.output);
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  ResponseParser parser;
  const double period = 1.0 / (o.gateway.stamper.sample_rate_hz > 0 ? o.gateway.stamper.sample_rate_hz : 16000.0);
  out << "stream,index,t_s,range_m,quality\n";
  Progress progress("decoding", size, o.output.empty());
  std::vector<char> buf(1 << 16);
  std::uint64_t done = 0;
  auto write = [&] {
    for (const IndexedSample& s : parser.samples()) {
      out << s.stream << ',' << s.index << ',' << static_cast<double>(s.index) * period << ',' << s.sample.range_m
          << ',' << static_cast<int>(s.sample.quality) << '\n';
    }
    parser.samples().clear();
  };
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) break;
    parser.feed(std::span(reinterpret_cast<const std::uint8_t*>(buf.data()), n));
    write();
    done += n;
    progress.update(done);
  }
  parser.flush();
  write();
  progress.finish();
  const ParserStats& s = parser.stats();
  spdlog::info("{} samples in {} frames; {} bad checksums, {} bad nodes, {} samples lost, {} bytes skipped", s.samples,
               s.frames, s.bad_checksums, s.bad_nodes, s.samples_lost, s.bytes_skipped);
  return s.frames > 0 ? cli::kExitOk : cli::kExitRuntime;
}

int run(int argc, char** argv) {
  Options o;
  if (const auto path = cli::find_config_path(argc, argv)) {
    auto map = ConfigMap::load_file(*path);
    load_gateway_config(map, o.gateway);
  }
  CLI::App app{"flydar-laser-gateway: RPLIDAR serial protocol -> flydar/laser (RangeBatch)"};
  cli::add_common(app, o.common);
  GatewayConfig& g = o.gateway;
  app.add_option("--device", g.device, "serial:///dev/ttyUSB0[:baud], a device path or a pty symlink")
      ->capture_default_str();
  app.add_option("--baud", g.baud, "baud rate (when the device URL gives none)")->capture_default_str();
  app.add_option("--scan-mode", o.scan_mode, "ultra | express | standard (default: from the file, else ultra)")
      ->check(CLI::IsMember({"ultra", "express", "standard"}));
  app.add_option("--sample-rate-hz", g.stamper.sample_rate_hz, "device samples/s (0: ask the device)")
      ->capture_default_str();
  app.add_option("--batch-samples", g.stamper.batch_samples, "samples per RangeBatch")->capture_default_str();
  app.add_option("--read-pause-ms", o.read_pause_ms,
                 "let bytes accumulate this long between reads, ms (fewer wake-ups; sample times come from the index)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 20.0));
  app.add_option("--input", o.input, "offline: decode a recorded device byte stream instead of a device");
  app.add_option("--output", o.output, "offline: CSV output (default stdout)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  if (o.scan_mode == "standard") g.client.scan_mode = ScanMode::Standard;
  if (o.scan_mode == "express") g.client.scan_mode = ScanMode::Express;
  if (o.scan_mode == "ultra") g.client.scan_mode = ScanMode::Ultra;
  if (g.stamper.sample_rate_hz == 0.0) g.client.query_sample_rate = true;
  g.stamper.baud = g.baud;
  if (!o.input.empty()) return run_offline(o);
  return run_live(o);
}

}  // namespace
}  // namespace flydar::laser

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-laser-gateway", [&] { return flydar::laser::run(argc, argv); });
}
