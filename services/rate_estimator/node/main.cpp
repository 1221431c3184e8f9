// flydar-rate-estimator: spin rate and heading from the saturated gyro and the magnetometer.
//
//   live:     subscribes flydar/imu (ImuSample) and flydar/imu_batch (ImuBatch: the gateway's
//             --publish batches), each gateway sample fed once (imu_merge.hpp); publishes
//             flydar/rate (RateEstimate) every tick, health on flydar/health
//   offline:  flydar-rate-estimator --input FILE --output est.csv [--method paper|own]
//             FILE: a MAVLink stream (.tlog or raw bytes) or an IMU CSV; at full speed
//
// Configuration: config/rate_estimator.yaml (method, tick, both methods' parameters); flags win.
#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>

#include "convert.hpp"
#include "imu_merge.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/io/estimate_csv.hpp"
#include "flydar/rate_estimator/io/imu_file.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"

namespace flydar::rate {
namespace {
using namespace std::chrono_literals;

struct Options {
  cli::CommonOptions common;
  RateEstimatorConfig estimator;
  std::string method;
  std::string input, output;
  bool quiet = false;
};

// Copies counters that grew since the last call into the health counters (as rejections).
class CounterSync {
 public:
  void sync(const std::map<std::string, std::uint64_t>& now, HealthCounters& health, bool as_rejections) {
    for (const auto& [name, value] : now) {
      auto& last = last_[name];
      if (value > last) {
        if (as_rejections) {
          health.reject(name, value - last);
        } else {
          health.drop(name, value - last);
        }
      }
      last = value;
    }
  }

 private:
  std::map<std::string, std::uint64_t> last_;
};

int run_offline(const Options& o) {
  log::init("rate-estimator", o.common.log_level);
  if (o.output.empty()) throw cli::UsageError("--input needs --output est.csv");
  std::unique_ptr<io::ImuFileReader> reader;
  try {
    reader = std::make_unique<io::ImuFileReader>(o.input);
  } catch (const std::exception& e) {
    throw cli::UsageError(e.what());
  }
  std::ofstream out(o.output);
  if (!out) throw cli::UsageError("cannot write " + o.output);
  io::write_estimate_header(out);
  spdlog::info("{}: {} ({:.1f} MB), method {}, tick {} Hz", o.input, io::to_string(reader->format()),
               static_cast<double>(reader->bytes_total()) / 1e6, to_string(o.estimator.method), o.estimator.tick_hz);

  auto estimator = make_estimator(o.estimator);
  TickDriver driver(*estimator, o.estimator.tick_hz);
  std::uint64_t by_state[3] = {0, 0, 0};
  auto sink = [&](const RateOutput& r) {
    io::write_estimate_row(out, r);
    ++by_state[static_cast<int>(r.state)];
  };
  Progress progress("rate-estimator", reader->bytes_total(), o.quiet);
  std::uint64_t samples = 0;
  while (auto s = reader->next()) {
    driver.add(*s, sink);
    if (++samples % 4096 == 0) progress.update(reader->bytes_read());
  }
  progress.finish();
  out.flush();
  if (!out) throw std::runtime_error("writing " + o.output + " failed");

  spdlog::info("{} samples, {} ticks: {} tracking, {} initialising, {} lost ({} skipped in gaps) -> {}", samples,
               driver.ticks(), by_state[1], by_state[0], by_state[2], driver.ticks_skipped(), o.output);
  for (const auto& [k, v] : reader->counters()) spdlog::info("  input {}: {}", k, v);
  for (const auto& [k, v] : estimator->rejections()) spdlog::info("  rejected {}: {}", k, v);
  for (const auto& [k, v] : estimator->events()) spdlog::info("  event {}: {}", k, v);
  if (samples == 0) {
    spdlog::error("{}: no IMU samples in the file", o.input);
    return cli::kExitRuntime;
  }
  return cli::kExitOk;
}

int run_live(const Options& o) {
  dds::Node node("rate-estimator", o.common);
  auto estimator = make_estimator(o.estimator);
  TickDriver driver(*estimator, o.estimator.tick_hz);
  std::mutex mutex;
  std::uint32_t seq = 0;
  std::atomic<std::int64_t> last_sample_host_ns{0};
  CounterSync rejected;
  dds::Writer<msg::RateEstimate> writer(node.participant(), topics::kRate);
  auto publish = [&](const RateOutput& r) {
    writer.write(to_msg(r, seq++));
    node.health().out();
    node.health().latency_s(ns_to_s(host_now_ns() - r.t_ns));
  };
  ImuMerge merge;
  auto on_sample = [&](const msg::ImuSample& m) {  // under `mutex`
    if (!merge.accept(m)) return;
    node.health().in();
    driver.add(from_msg(m), publish);
  };
  auto after_input = [&] {
    rejected.sync(estimator->rejections(), node.health(), true);
    last_sample_host_ns = host_now_ns();
  };
  using Info = eprosima::fastdds::dds::SampleInfo;
  dds::Reader<msg::ImuSample> reader(node.participant(), topics::kImu, [&](const msg::ImuSample& m, const Info&) {
    std::lock_guard lock(mutex);
    on_sample(m);
    after_input();
  });
  dds::Reader<msg::ImuBatch> batch_reader(node.participant(), topics::kImuBatch,
                                          [&](const msg::ImuBatch& b, const Info&) {
                                            std::lock_guard lock(mutex);
                                            for (const auto& m : b.samples()) on_sample(m);
                                            after_input();
                                          });
  spdlog::info("method {}, tick {} Hz: {} + {} -> {}", to_string(o.estimator.method), o.estimator.tick_hz,
               topics::kImu, topics::kImuBatch, topics::kRate);
  // Without input the ticks (and the "lost" state) keep coming, a little behind real time.
  const std::int64_t lag_ns = 200 * kNsPerMs;
  while (!shutdown::wait_for(50ms)) {
    std::lock_guard lock(mutex);
    const std::int64_t now = host_now_ns();
    if (last_sample_host_ns != 0 && now - last_sample_host_ns > lag_ns) driver.advance_to(now - lag_ns, publish);
  }
  spdlog::info("{} ticks published ({} IMU samples received twice, fed once)", driver.ticks(), merge.duplicates());
  return cli::kExitOk;
}

int run(int argc, char** argv) {
  Options o;
  const auto config_path = cli::find_config_path(argc, argv);
  if (config_path) {
    ConfigMap map = ConfigMap::load_file(*config_path);
    load(map, o.estimator);
    map.finish();
  }
  CLI::App app{"flydar-rate-estimator: spin rate and heading from the saturated gyro and the magnetometer.\n"
               "Live: flydar/imu -> flydar/rate. Offline: --input FILE --output est.csv."};
  cli::add_common(app, o.common);
  app.add_option("--method", o.method, "paper (the ICRA 2020 EKF) or own (default from the config: own)")
      ->check(CLI::IsMember({"paper", "own"}));
  app.add_option("--tick-hz", o.estimator.tick_hz, "output rate, Hz")->capture_default_str()->check(CLI::Range(10.0, 10000.0));
  app.add_option("--input", o.input, "offline: a MAVLink stream (.tlog or raw) or an IMU CSV");
  app.add_option("--output", o.output, "offline: the est.csv to write");
  app.add_flag("--quiet", o.quiet, "offline: no progress bar");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  if (!o.method.empty()) o.estimator.method = *parse_method(o.method);
  if (!o.output.empty() && o.input.empty()) throw cli::UsageError("--output needs --input FILE");
  return o.input.empty() ? run_live(o) : run_offline(o);
}

}  // namespace
}  // namespace flydar::rate

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-rate-estimator", [&] { return flydar::rate::run(argc, argv); });
}
