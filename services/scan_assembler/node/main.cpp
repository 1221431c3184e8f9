// flydar-scan-assembler: flydar/laser (RangeBatch) + flydar/rate (RateEstimate) -> flydar/scan
// (PlanarScan), one scan per revolution cut at magnetic north.
//
//   flydar-scan-assembler [--config scan_assembler.yaml] [--angle-mode per_sample|paper]
//                         [--mount-yaw-rad R] [--mount-x-m X] [--mount-y-m Y]
//
// Subscribes: flydar/rate, flydar/laser. Publishes: flydar/scan, flydar/health.
#include <map>
#include <mutex>

#include "convert.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/scan_assembler/assembler.hpp"

namespace flydar::scan {
namespace {
using namespace std::chrono_literals;

struct Options {
  cli::CommonOptions common;
  AssemblerConfig assembler;
  std::string angle_mode;
};

// The core's counters are cumulative; HealthCounters counts increments.
class HealthSync {
 public:
  void update(HealthCounters& h, const AssemblerStats& s) {
    push("in", s.laser_in, [&](std::uint64_t d) { h.in(d); });
    push("out", s.points_out, [&](std::uint64_t d) { h.out(d); });
    // (Named copies of the bindings: C++20 lets lambdas capture structured bindings, clang 14 not yet.)
    for (const auto& [key, n] : s.rejected) {
      const std::string& reason = key;
      push("r/" + reason, n, [&](std::uint64_t d) { h.reject(reason, d); });
    }
    for (const auto& [key, n] : s.dropped_samples) {
      const std::string& reason = key;
      if (reason == "partial_revolution") continue;  // the start-up half turn and the turn after a drop
      // Only a sample given up for lack of time is lost; the others arrived while no heading was
      // known (estimator not locked, before the first rate, revolution too slow on the ground) or
      // belong to a revolution that cannot be complete: rejected, with their reason.
      if (reason == "rate_timeout") {
        push("d/" + reason, n, [&](std::uint64_t d) { h.drop(reason, d); });
      } else {
        push("rs/" + reason, n, [&](std::uint64_t d) { h.reject(reason, d); });
      }
    }
  }

 private:
  template <typename F>
  void push(const std::string& key, std::uint64_t total, F&& f) {
    std::uint64_t& last = last_[key];
    if (total > last) f(total - last);
    last = total;
  }
  std::map<std::string, std::uint64_t> last_;
};

int run(int argc, char** argv) {
  Options o;
  if (const auto path = cli::find_config_path(argc, argv)) {
    auto map = ConfigMap::load_file(*path);
    load_assembler_config(map, o.assembler);
  }
  CLI::App app{"flydar-scan-assembler: flydar/laser + flydar/rate -> flydar/scan, one scan per revolution"};
  cli::add_common(app, o.common);
  AssemblerConfig& a = o.assembler;
  app.add_option("--angle-mode", o.angle_mode, "per_sample | paper (default: from the file, else per_sample)")
      ->check(CLI::IsMember({"per_sample", "paper"}));
  app.add_option("--mount-yaw-rad", a.mount_yaw_rad, "beam direction from body +x, clockwise from above")
      ->capture_default_str();
  app.add_option("--mount-x-m", a.mount_x_m, "laser position forward of the spin axis, m")->capture_default_str();
  app.add_option("--mount-y-m", a.mount_y_m, "laser position right of the spin axis, m")->capture_default_str();
  app.add_option("--range-min-m", a.range_min_m, "shorter ranges are kept as no return")->capture_default_str();
  app.add_option("--range-max-m", a.range_max_m, "longer ranges are kept as no return")->capture_default_str();
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  if (o.angle_mode == "paper") a.angle_mode = AngleMode::Paper;
  if (o.angle_mode == "per_sample") a.angle_mode = AngleMode::PerSample;
  if (a.range_max_m <= a.range_min_m) throw cli::UsageError("--range-max-m must be larger than --range-min-m");

  dds::Node node("scan-assembler", o.common);
  dds::Writer<msg::PlanarScan> writer(node.participant(), topics::kScan);
  ScanAssembler assembler(a);
  std::mutex mutex;  // the core is fed from two listener threads
  std::uint32_t seq = 0;
  HealthSync sync;
  std::int64_t next_health_ns = 0;
  auto publish = [&] {
    const std::int64_t now = host_now_ns();
    for (const Scan& s : assembler.take_scans()) {
      writer.write(to_msg(s, seq++));
      node.health().latency_s(ns_to_s(now - s.end_ns));
    }
    if (now >= next_health_ns) {  // counters to the health publisher at 10 Hz (it publishes at 1 Hz)
      sync.update(node.health(), assembler.stats());
      next_health_ns = now + 100 * kNsPerMs;
    }
  };
  dds::Reader<msg::RateEstimate> rate_reader(node.participant(), topics::kRate,
                                             [&](const msg::RateEstimate& m, const auto&) {
                                               std::lock_guard lock(mutex);
                                               assembler.add_rate(from_msg(m));
                                               publish();
                                             });
  dds::Reader<msg::RangeBatch> laser_reader(node.participant(), topics::kLaser,
                                            [&](const msg::RangeBatch& m, const auto&) {
                                              std::lock_guard lock(mutex);
                                              assembler.add_laser(from_msg(m));
                                              publish();
                                            });
  spdlog::info("{} angles, mounting yaw {:.4f} rad at ({:.3f}, {:.3f}) m, ranges {:.2f}..{:.2f} m",
               angle_mode_name(a.angle_mode), a.mount_yaw_rad, a.mount_x_m, a.mount_y_m, a.range_min_m, a.range_max_m);
  std::uint64_t last_scans = 0;
  while (!shutdown::wait_for(1s)) {
    std::lock_guard lock(mutex);
    const AssemblerStats s = assembler.stats();
    const bool flowing = s.scans_out > last_scans;
    last_scans = s.scans_out;
    node.health().status(flowing ? 0 : 1, flowing ? "" : "no scan in the last second");
  }
  const AssemblerStats s = assembler.stats();
  spdlog::info("stopped: {} scans, {} laser samples, {} rate samples", s.scans_out, s.laser_in, s.rate_in);
  return cli::kExitOk;
}

}  // namespace
}  // namespace flydar::scan

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-scan-assembler", [&] { return flydar::scan::run(argc, argv); });
}
