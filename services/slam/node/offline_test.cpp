// CI-sized run on the first minutes of the Intel Research Lab log (read from ../shared), with an
// error ceiling on the benchmark's relations that fall inside those minutes. Skipped, saying so,
// when the data folder is absent. Also: the offline runner's error paths.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "flydar/carmen/reader.hpp"
#include "flydar/eval/slam/metrics.hpp"
#include "offline.hpp"

namespace flydar::slam {
namespace {

std::string data_dir() {
  if (const char* env = std::getenv("FLYDAR_DATA")) return env;
  for (const char* rel : {"/../shared/data/slam-benchmark", "/../../shared/data/slam-benchmark"}) {
    const std::string p = std::string(FLYDAR_SOURCE_DIR) + rel;
    if (std::filesystem::exists(p + "/intel.clf.gz")) return p;
  }
  return "";
}

TEST(OfflineIntel, FirstThreeMinutesStayUnderTheCeiling) {
  const std::string dir = data_dir();
  if (dir.empty()) {
    GTEST_SKIP() << "SKIPPED: benchmark data folder not found (set FLYDAR_DATA or provide ../shared/data/slam-benchmark)";
  }
  constexpr double kMinutes = 3.0;
  Slam slam;
  carmen::Reader reader(dir + "/intel.clf.gz");
  carmen::LaserRecord r;
  std::int64_t first = -1, last = 0;
  while (reader.next(r)) {
    if (first < 0) first = r.stamp_ns;
    if (r.stamp_ns - first > static_cast<std::int64_t>(kMinutes * 60e9)) break;
    Scan s;
    s.stamp_ns = r.stamp_ns;
    s.ranges_m = r.ranges_m;
    s.angles_rad = r.angles_rad;
    s.range_max_m = r.range_max_m;
    slam.add_scan(s);
    last = r.stamp_ns;
  }
  slam.finish();
  const auto trajectory = to_stamped(slam.trajectory());
  auto relations = eval::slam::read_relations(dir + "/intel.relations");
  std::erase_if(relations, [&](const eval::slam::Relation& x) {
    return x.t1_ns > last + 1'000'000 || x.t2_ns > last + 1'000'000;
  });
  const auto m = eval::slam::relation_metric(trajectory, relations);
  std::printf("Intel, first %.0f min: %zu scans, %zu relations, translational error %.4f +- %.4f m, rotational %.3f deg\n",
              kMinutes, trajectory.size(), m.relations, m.translation_m.mean, m.translation_m.std, m.rotation_deg.mean);
  EXPECT_EQ(m.missing, 0u);
  EXPECT_GT(m.relations, 50u);
  EXPECT_LT(m.translation_m.mean, 0.08);  // ceiling: measured 0.054 on this excerpt (2026-12-15)
  EXPECT_LT(m.rotation_deg.mean, 1.5);
}

TEST(Offline, RejectsUnknownFormatsAndMissingFiles) {
  Slam slam;
  EXPECT_THROW(run_offline("/tmp/whatever.bag", slam), std::runtime_error);
  EXPECT_THROW(run_offline("/nonexistent/log.clf.gz", slam), std::runtime_error);
}

}  // namespace
}  // namespace flydar::slam
