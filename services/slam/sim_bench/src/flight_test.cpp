// Simulated flights through the SLAM core: an excerpt of the lab survey tracks the simulator's
// truth; the flight is deterministic from the seed; and a recording of its flydar/scan samples
// (written with the recorder's core, as flydar-record writes them) read back by flydar-slam's
// offline MCAP input gives the same kind of trajectory, checked against the truth.
#include "flydar/slam_sim/flight.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "ScanPubSubTypes.h"
#include "flydar/dds/convert.hpp"
#include "flydar/record/cdr.hpp"
#include "flydar/record/recording.hpp"
#include "flydar/slam/config.hpp"
#include "flydar/slam/tum.hpp"
#include "flydar/testing/process.hpp"
#include "offline.hpp"

namespace flydar::slam_sim {
namespace {

// The lab survey: idle, spin-up and climb take 7.5 s, then the path; 45 s flies most of a lap.
constexpr double kExcerptS = 45.0;

slam::SlamConfig shipped_config() {
  return slam::load_slam_config_file(std::string(FLYDAR_SOURCE_DIR) + "/services/slam/config/slam.yaml");
}

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("flydar_slam_flight_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(SlamFlight, LabSurveyExcerptTracksTheTruth) {
  FlightOptions o;
  o.world = "lab";
  o.duration_s = kExcerptS;
  const FlightResult r = run_flight(o, shipped_config());
  std::printf("lab %.0f s, rate from the estimator: %llu scans, %llu accepted, ATE RMS %.4f m, max %.4f m\n",
              kExcerptS, static_cast<unsigned long long>(r.scans),
              static_cast<unsigned long long>(r.counters.scans_accepted), r.ate.rms_m, r.ate.max_m);
  // ~5.8 scans/s once the estimator has locked during spin-up.
  EXPECT_GT(r.scans, 200u);
  EXPECT_GE(r.counters.scans_accepted, r.scans * 95 / 100);
  EXPECT_EQ(r.ate.matched, r.trajectory.size());
  EXPECT_LT(r.ate.rms_m, 0.05);  // issue 6's goal for whole flights
  EXPECT_LT(r.ate.max_m, 0.15);
}

TEST(SlamFlight, DeterministicFromTheSeed) {
  auto first_scans = [](std::uint64_t seed) {
    FlightOptions o;
    o.duration_s = 8.0;
    o.seed = seed;
    std::vector<msg::PlanarScan> scans;
    simulate_scans(o, [&](const msg::PlanarScan& s) { scans.push_back(s); });
    return scans;
  };
  const auto a = first_scans(3), b = first_scans(3), c = first_scans(4);
  ASSERT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(dds::from_msg_time(a[i].end_stamp()), dds::from_msg_time(b[i].end_stamp()));
    EXPECT_EQ(a[i].ranges_m(), b[i].ranges_m());
    EXPECT_EQ(a[i].angles_rad(), b[i].angles_rad());
  }
  ASSERT_FALSE(c.empty());
  EXPECT_NE(a.back().ranges_m(), c.back().ranges_m());
}

TEST(SlamFlight, RecordingThroughTheOfflineMcapInput) {
  FlightOptions o;
  o.world = "lab";
  o.duration_s = kExcerptS;
  o.rate = RateSource::Truth;
  const std::string path = temp("flight.mcap");
  std::uint64_t written = 0;
  FlightInfo info;
  {
    record::RecordingConfig rc;
    rc.output_path = path;
    rc.fsync = false;
    record::Recording rec(rc, {{"source", "flight_test"}});
    rec.add_topic("flydar/scan", "flydar::msg::PlanarScan");
    info = simulate_scans(o, [&](const msg::PlanarScan& s) {
      const std::int64_t t = dds::from_msg_time(s.end_stamp());
      written += rec.push("flydar/scan", record::to_cdr<msg::PlanarScanPubSubType>(s), t + 1'000'000, t);
      rec.drain(t);
    });
    rec.finish();
  }
  ASSERT_GT(written, 200u);
  ASSERT_EQ(written, info.scans);

  slam::Slam core(shipped_config());
  const slam::OfflineResult r = slam::run_offline(path, core);
  EXPECT_EQ(r.scans_read, written);
  EXPECT_EQ(r.undecodable_messages, 0u);
  EXPECT_GE(r.counters.scans_accepted, written * 95 / 100);
  const auto truth = truth_at(info, r.trajectory);
  const auto ate = eval::slam::absolute_trajectory_error(r.trajectory, truth);
  std::printf("lab %.0f s from MCAP (truth ticks): %zu poses, ATE RMS %.4f m, max %.4f m\n", kExcerptS,
              r.trajectory.size(), ate.rms_m, ate.max_m);
  EXPECT_EQ(ate.matched, r.trajectory.size());
  EXPECT_LT(ate.rms_m, 0.05);
  EXPECT_LT(ate.max_m, 0.15);

  // The same file through the executable: exit 0, one TUM pose per accepted scan, the map files.
  const std::string tum = temp("flight.tum"), map = temp("flight-map");
  testing::ChildProcess slam_cli(testing::bin_path("flydar-slam"),
                                 {"--input", path, "--trajectory-out", tum, "--map-out", map, "--quiet"});
  ASSERT_EQ(slam_cli.wait(std::chrono::seconds(60)), 0) << slam_cli.stderr_text();
  EXPECT_EQ(slam::read_tum(tum).size(), r.trajectory.size());
  for (const char* ext : {".pgm", ".yaml", ".png"}) EXPECT_TRUE(std::filesystem::exists(map + ext)) << ext;
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

}  // namespace
}  // namespace flydar::slam_sim
