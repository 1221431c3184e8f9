// An MCAP file written by flydar-record's core (flydar_mcap underneath), read by an independent
// implementation: the MCAP project's TypeScript reader (@mcap/core) and Foxglove's OMG IDL CDR
// decoder (@foxglove/omgidl-parser, @foxglove/omgidl-serialization), installed by this test's
// set-up with npm into the build tree.
// The file holds CDR samples serialised by Fast DDS's generated types and the embedded IDL
// schemas; the reader must decode every field of the checked messages to the values written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "HealthPubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "LaserPubSubTypes.h"
#include "RatePubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "SlamPubSubTypes.h"
#include "flydar/record/cdr.hpp"
#include "flydar/record/recording.hpp"
#include "json.hpp"

namespace flydar {
namespace {

namespace fs = std::filesystem;
using namespace test_json;

const fs::path kReaderDir = FLYDAR_MCAP_READER_DIR;  // package.json, lock and script, copied at configure

bool have(const std::string& program) {
  return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

// Installs the npm packages (npm ci from the committed lock file) unless the installed ones came
// from the same lock file. Test processes may run this at once (ctest -j): flock serialises them.
// Empty string: ready.
std::string install_reader() {
  const fs::path log = kReaderDir / ("npm-install." + std::to_string(::getpid()) + ".log");
  const std::string cmd = "cd '" + kReaderDir.string() +
                          "' && flock .install.lock sh -c 'cmp -s package-lock.json node_modules/.flydar-lock || "
                          "(npm ci --no-audit --no-fund && cp package-lock.json node_modules/.flydar-lock)' > '" +
                          log.string() + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream f(log);
    return "npm ci failed in " + kReaderDir.string() + ":\n" + std::string(std::istreambuf_iterator<char>(f), {});
  }
  return "";
}

msg::Time t(std::int32_t sec, std::uint32_t ns) {
  msg::Time x;
  x.sec(sec);
  x.nanosec(ns);
  return x;
}
Json time_json(const msg::Time& x) { return obj({{"sec", num(x.sec())}, {"nanosec", num(x.nanosec())}}); }
Json vec_json(const msg::Vector3& v) { return obj({{"x", num(v.x())}, {"y", num(v.y())}, {"z", num(v.z())}}); }
msg::Vector3 vec(double x, double y, double z) {
  msg::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

msg::ImuSample imu(std::uint32_t i) {
  msg::ImuSample s;
  s.stamp(t(1'700'000'000 + static_cast<std::int32_t>(i / 200), (i % 200) * 5'000'000u));
  s.device_time_us(123'456'789'012ull + i * 5000ull);
  s.seq(i);
  s.link_seq(static_cast<std::uint8_t>(i % 256));
  s.source(i % 2 ? msg::IMU_SOURCE_SIMULATOR : msg::IMU_SOURCE_HIGHRES_IMU);
  s.gyro(vec(0.01 * i, -34.9, 34.9 + 1e-9 * i));
  s.accel(vec(0.1, -0.2, -9.80665));
  s.mag(vec(0.45 * std::cos(0.3 * i), 0.45 * std::sin(0.3 * i), -0.3));
  s.fresh(static_cast<std::uint16_t>(i % 5 == 0 ? 0x01FF : 0x003F));
  s.gyro_clipping(static_cast<std::uint8_t>(i % 8));
  s.gyro_range_rad_s(34.906585);
  s.temperature_c(21.5f + 0.25f * static_cast<float>(i % 4));
  return s;
}
Json imu_json(const msg::ImuSample& s) {
  return obj({{"stamp", time_json(s.stamp())},
              {"device_time_us", u64(s.device_time_us())},
              {"seq", num(s.seq())},
              {"link_seq", num(s.link_seq())},
              {"source", num(static_cast<std::uint32_t>(s.source()))},
              {"gyro", vec_json(s.gyro())},
              {"accel", vec_json(s.accel())},
              {"mag", vec_json(s.mag())},
              {"fresh", num(s.fresh())},
              {"gyro_clipping", num(s.gyro_clipping())},
              {"gyro_range_rad_s", num(s.gyro_range_rad_s())},
              {"temperature_c", num(s.temperature_c())}});
}

msg::RangeBatch laser(std::uint32_t i) {
  msg::RangeBatch b;
  b.first_stamp(t(1'700'000'000, i * 1'000'000u));
  b.first_index(i * 16ull);
  b.seq(i);
  b.sample_period_s(1.0 / 16000.0);
  if (i % 2) b.time_offsets_s({1e-6f, -2e-6f, 0.f});
  std::vector<float> r;
  std::vector<std::uint8_t> q;
  for (std::uint32_t k = 0; k < 16; ++k) {
    r.push_back(k % 5 ? 0.5f + 0.37f * static_cast<float>(k + i) : 0.f);
    q.push_back(static_cast<std::uint8_t>(k % 5 ? 200 + k : 0));
  }
  b.ranges_m(r);
  b.quality(q);
  b.range_min_m(0.15f);
  b.range_max_m(12.f);
  return b;
}
Json laser_json(const msg::RangeBatch& b) {
  return obj({{"first_stamp", time_json(b.first_stamp())},
              {"first_index", u64(b.first_index())},
              {"seq", num(b.seq())},
              {"sample_period_s", num(b.sample_period_s())},
              {"time_offsets_s", arr_of(b.time_offsets_s())},
              {"ranges_m", arr_of(b.ranges_m())},
              {"quality", arr_of(b.quality())},
              {"range_min_m", num(b.range_min_m())},
              {"range_max_m", num(b.range_max_m())}});
}

msg::RateEstimate rate(std::uint32_t i) {
  msg::RateEstimate r;
  r.stamp(t(1'700'000'001, i * 1000u));
  r.seq(i);
  r.method(i % 2 ? msg::ESTIMATOR_METHOD_OWN : msg::ESTIMATOR_METHOD_PAPER);
  r.state(static_cast<msg::EstimatorState>(i % 3));
  r.rate_rad_s(-62.8 - 0.001 * i);
  r.rate_hz(r.rate_rad_s() / (2 * M_PI));
  r.heading_rad(std::fmod(0.7 * i, 2 * M_PI));
  r.heading_valid(i % 3 != 0);
  r.gyro_bias_rad_s(-27.9);
  r.rate_variance(1e-6);
  r.heading_variance(2.5e-4);
  r.gyro_saturated(true);
  r.revolution(i / 10);
  return r;
}
Json rate_json(const msg::RateEstimate& r) {
  return obj({{"stamp", time_json(r.stamp())},
              {"seq", num(r.seq())},
              {"method", num(static_cast<std::uint32_t>(r.method()))},
              {"state", num(static_cast<std::uint32_t>(r.state()))},
              {"rate_rad_s", num(r.rate_rad_s())},
              {"rate_hz", num(r.rate_hz())},
              {"heading_rad", num(r.heading_rad())},
              {"heading_valid", boolean(r.heading_valid())},
              {"gyro_bias_rad_s", num(r.gyro_bias_rad_s())},
              {"rate_variance", num(r.rate_variance())},
              {"heading_variance", num(r.heading_variance())},
              {"gyro_saturated", boolean(r.gyro_saturated())},
              {"revolution", num(r.revolution())}});
}

msg::Pose2DStamped pose(std::uint32_t i) {
  msg::Pose2DStamped p;
  p.stamp(t(1'700'000'002, i));
  p.seq(i);
  p.scan_revolution(i + 3);
  msg::Pose2D q;
  q.x(1.25 * i);
  q.y(-0.5 * i);
  q.yaw(0.01 * i - 3.0);
  p.pose(q);
  std::array<double, 9> cov{};
  for (std::size_t k = 0; k < 9; ++k)
    cov[k] = k % 4 == 0 ? 1e-3 * static_cast<double>(k + 1) : 1e-7 * static_cast<double>(i);
  p.covariance(cov);
  p.loop_closed(i % 4 == 3);
  return p;
}
Json pose_json(const msg::Pose2DStamped& p) {
  return obj({{"stamp", time_json(p.stamp())},
              {"seq", num(p.seq())},
              {"scan_revolution", num(p.scan_revolution())},
              {"pose", obj({{"x", num(p.pose().x())}, {"y", num(p.pose().y())}, {"yaw", num(p.pose().yaw())}})},
              {"covariance", arr_of(p.covariance())},
              {"loop_closed", boolean(p.loop_closed())}});
}

msg::OccupancyGrid grid(std::uint32_t i) {
  msg::OccupancyGrid g;
  g.stamp(t(1'700'000'003, i));
  g.seq(i);
  g.resolution_m(0.05f);
  g.width(7);
  g.height(3);
  msg::Pose2D o;
  o.x(-10.0);
  o.y(-5.5);
  o.yaw(0.0);
  g.origin(o);
  std::vector<std::int8_t> d;
  for (int k = 0; k < 21; ++k)
    d.push_back(static_cast<std::int8_t>(k % 3 == 0 ? -1 : (k * 7 + static_cast<int>(i)) % 101));
  g.data(d);
  return g;
}
Json grid_json(const msg::OccupancyGrid& g) {
  return obj({{"stamp", time_json(g.stamp())},
              {"seq", num(g.seq())},
              {"resolution_m", num(g.resolution_m())},
              {"width", num(g.width())},
              {"height", num(g.height())},
              {"origin", obj({{"x", num(g.origin().x())}, {"y", num(g.origin().y())}, {"yaw", num(g.origin().yaw())}})},
              {"data", arr_of(g.data())}});
}

msg::Health health(std::uint32_t i) {
  msg::Health h;
  h.service("rate-estimator");
  h.stamp(t(1'700'000'004, i));
  h.host("onboard \"pi\"");
  h.pid(4242);
  h.level(static_cast<msg::HealthLevel>(i % 3));
  h.message(i % 2 ? "" : "lost lock");
  h.uptime_s(12.5 * i);
  h.samples_in(10'000'000'000ull + i);
  h.samples_out(99);
  h.rejected(3);
  h.dropped(0);
  msg::Counter c1;
  c1.name("nan_gyro");
  c1.value(2);
  msg::Counter c2;
  c2.name("time_backwards");
  c2.value(1);
  h.rejected_by_reason({c1, c2});
  h.latency_p50_ms(0.4);
  h.latency_p99_ms(1.9);
  h.latency_max_ms(3.25);
  h.cpu_percent(7.5);
  h.rss_mb(24.0);
  return h;
}
Json counters_json(const std::vector<msg::Counter>& cs) {
  std::vector<Json> items;
  for (const auto& c : cs) items.push_back(obj({{"name", str(c.name().to_string())}, {"value", u64(c.value())}}));
  return arr(items);
}
Json health_json(const msg::Health& h) {
  return obj({{"service", str(h.service().to_string())},
              {"stamp", time_json(h.stamp())},
              {"host", str(h.host().to_string())},
              {"pid", num(h.pid())},
              {"level", num(static_cast<std::uint32_t>(h.level()))},
              {"message", str(h.message().to_string())},
              {"uptime_s", num(h.uptime_s())},
              {"samples_in", u64(h.samples_in())},
              {"samples_out", u64(h.samples_out())},
              {"rejected", u64(h.rejected())},
              {"dropped", u64(h.dropped())},
              {"rejected_by_reason", counters_json(h.rejected_by_reason())},
              {"dropped_by_reason", counters_json(h.dropped_by_reason())},
              {"latency_p50_ms", num(h.latency_p50_ms())},
              {"latency_p99_ms", num(h.latency_p99_ms())},
              {"latency_max_ms", num(h.latency_max_ms())},
              {"cpu_percent", num(h.cpu_percent())},
              {"rss_mb", num(h.rss_mb())}});
}

// Writes a recording of every kind above through flydar-record's core (the same schemas,
// channels, chunking, queue and metadata as the recorder); returns the expected-values JSON.
Json write_recording(const std::string& path, mcap::Compression compression) {
  record::RecordingConfig config;
  config.output_path = path;
  config.compression = compression;
  config.chunk_size_kib = 4;
  config.fsync = false;
  record::Recording rec(config, {{"host", "test-host"}, {"command_line", "independent_reader_test"}});
  std::map<std::string, int> counts;
  std::vector<Json> checked;
  std::uint64_t log_time = 1'700'000'000'000'000'000ull;

  auto add = [&](const std::string& topic, const std::string& type, int n, auto make, auto to_json, auto serialise,
                 std::vector<int> check) {
    rec.add_topic(topic, type);
    for (int i = 0; i < n; ++i) {
      const auto sample = make(static_cast<std::uint32_t>(i));
      const auto bytes = serialise(sample);
      ASSERT_FALSE(bytes.empty());
      ASSERT_EQ(bytes[1], 0x01) << "CDR little-endian encapsulation";
      log_time += 1'000'000;
      ASSERT_TRUE(
          rec.push(topic, bytes, static_cast<std::int64_t>(log_time), static_cast<std::int64_t>(log_time - 500)));
      if (i % 16 == 15) rec.drain(static_cast<std::int64_t>(log_time));
      if (std::find(check.begin(), check.end(), i) != check.end()) {
        checked.push_back(obj({{"topic", str(topic)},
                               {"index", num(static_cast<std::int64_t>(i))},
                               {"log_time", u64(log_time)},
                               {"fields", to_json(sample)}}));
      }
    }
    counts[topic] = n;
  };
  add("flydar/imu", "flydar::msg::ImuSample", 400, imu, imu_json,
      [](const auto& s) { return record::to_cdr<msg::ImuSamplePubSubType>(s); }, {0, 1, 5, 399});
  add("flydar/laser", "flydar::msg::RangeBatch", 60, laser, laser_json,
      [](const auto& s) { return record::to_cdr<msg::RangeBatchPubSubType>(s); }, {0, 1, 59});
  add("flydar/rate", "flydar::msg::RateEstimate", 50, rate, rate_json,
      [](const auto& s) { return record::to_cdr<msg::RateEstimatePubSubType>(s); }, {0, 1, 2, 49});
  add("flydar/pose", "flydar::msg::Pose2DStamped", 20, pose, pose_json,
      [](const auto& s) { return record::to_cdr<msg::Pose2DStampedPubSubType>(s); }, {0, 3, 19});
  add("flydar/map", "flydar::msg::OccupancyGrid", 5, grid, grid_json,
      [](const auto& s) { return record::to_cdr<msg::OccupancyGridPubSubType>(s); }, {0, 4});
  add("flydar/health", "flydar::msg::Health", 6, health, health_json,
      [](const auto& s) { return record::to_cdr<msg::HealthPubSubType>(s); }, {0, 1});
  rec.finish();

  std::vector<std::pair<std::string, Json>> topics;
  int total = 0;
  for (const auto& [topic, n] : counts) {
    topics.emplace_back(topic, num(static_cast<std::int64_t>(n)));
    total += n;
  }
  return obj({{"message_count", num(static_cast<std::int64_t>(total))},
              {"topics", obj(topics)},
              {"metadata",
               obj({{"flydar.recording", obj({{"host", str("test-host")}})},
                    {"flydar.counters", obj({{"flydar/imu.written", str("400")}, {"flydar/map.dropped", str("0")}})}})},
              {"messages", arr(checked)}});
}

class IndependentReader : public ::testing::TestWithParam<mcap::Compression> {
 protected:
  static void SetUpTestSuite() {
    if (!have("node") || !have("npm")) {
      skip_reason_ = "node and npm are not installed (Debian packages nodejs, npm; tools/setup.sh installs them)";
      return;
    }
    install_error_ = install_reader();
  }
  static std::string skip_reason_;
  static std::string install_error_;
};
std::string IndependentReader::skip_reason_;
std::string IndependentReader::install_error_;

TEST_P(IndependentReader, DecodesEveryFieldOfFlydarMessages) {
  if (!skip_reason_.empty()) {
    std::printf("SKIPPED: independent MCAP reader test not run: %s\n", skip_reason_.c_str());
    GTEST_SKIP() << skip_reason_;
  }
  ASSERT_TRUE(install_error_.empty()) << install_error_;
  const fs::path dir = fs::path(FLYDAR_BINARY_DIR) / "test-output" / "mcap";
  fs::create_directories(dir);
  const std::string name = GetParam() == mcap::Compression::Zstd ? "zstd" : "none";
  const fs::path file = dir / ("independent_" + name + ".mcap");
  const fs::path expected = dir / ("independent_" + name + ".expected.json");
  const Json json = write_recording(file.string(), GetParam());
  if (HasFatalFailure()) return;
  std::ofstream(expected) << json;
  const fs::path out = dir / ("independent_" + name + ".out");
  const std::string cmd = "node '" + (kReaderDir / "read_mcap.cjs").string() + "' '" + file.string() + "' '" +
                          expected.string() + "' > '" + out.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream f(out);
  const std::string output(std::istreambuf_iterator<char>(f), {});
  std::printf("%s", output.c_str());
  EXPECT_EQ(rc, 0) << output;
  EXPECT_NE(output.find("ok: 541 messages"), std::string::npos) << output;
}

INSTANTIATE_TEST_SUITE_P(Compressions, IndependentReader,
                         ::testing::Values(mcap::Compression::None, mcap::Compression::Zstd),
                         [](const auto& param_info) {
                           return param_info.param == mcap::Compression::Zstd ? "zstd" : "none";
                         });

}  // namespace
}  // namespace flydar
