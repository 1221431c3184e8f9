// flydar-slam as a real process on DDS (its own domain): a test publisher sends simulated Flydar
// scans on flydar/scan; the node must publish one Pose2DStamped per accepted scan (stamp, seq and
// revolution of that scan) and the map on flydar/map, transient local, so that a subscriber that
// joins after the last scan still receives the latest map. SIGTERM: exit 0, the map files and the
// trajectory (TUM).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <csignal>
#include <filesystem>
#include <map>
#include <thread>

#include "ScanPubSubTypes.h"
#include "SlamPubSubTypes.h"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/match_log.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/slam/tum.hpp"
#include "flydar/slam_sim/flight.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {

using namespace std::chrono_literals;

std::vector<msg::PlanarScan> simulated_scans(double seconds, slam_sim::FlightInfo& info) {
  slam_sim::FlightOptions o;
  o.world = "lab";
  o.duration_s = seconds;
  std::vector<msg::PlanarScan> scans;
  info = slam_sim::simulate_scans(o, [&](const msg::PlanarScan& s) { scans.push_back(s); });
  return scans;
}

TEST(SlamLive, PosePerScanAndTransientLocalMapForALateSubscriber) {
  slam_sim::FlightInfo flight;
  const std::vector<msg::PlanarScan> scans = simulated_scans(22.0, flight);
  ASSERT_GT(scans.size(), 80u);

  const int domain = testing::unique_domain();
  const std::string dir = testing::temp_dir("slam_live");
  testing::ChildProcess node(testing::bin_path("flydar-slam"), {"--map-out", dir + "/map", "--trajectory-out", dir + "/live.tum", "--log-level", "debug"},
                             {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)}});

  dds::ParticipantOptions po;
  po.name = "slam-live-test";
  po.domain = domain;
  dds::Participant participant(po);
  dds::Writer<msg::PlanarScan> scan_writer(participant, topics::kScan);
  dds::Reader<msg::Pose2DStamped> pose_reader(participant, topics::kPose);
  ASSERT_TRUE(scan_writer.wait_for_matched(1, 15s)) << "flydar-slam did not subscribe flydar/scan\n" << node.stderr_text();
  ASSERT_TRUE(pose_reader.wait_for_matched(1, 10s)) << "flydar-slam did not offer flydar/pose";
  // Matching is two-sided and flydar/pose is volatile: poses published before the node's writer has
  // matched this reader are never delivered (seen under load: poses from seq 2). Wait for the
  // node's side too (its debug log line).
  ASSERT_TRUE(node.wait_for_stderr(dds::writer_match_line(topics::kPose, 1), 15s))
      << node.stderr_text();

  // Publish with at most 6 scans waiting for their pose (the node's queue holds 32), so a loaded
  // machine slows the test down instead of making the node drop scans.
  std::vector<msg::Pose2DStamped> poses;
  std::map<std::int64_t, std::uint32_t> revolution_of;  // end stamp -> revolution
  auto collect = [&] { pose_reader.take(poses); };
  // Each scan waits at most 10 s for the node, all of them together at most 90 s (a node that
  // answers nothing would otherwise hold the test for 119 x 10 s; seen once under load).
  const auto give_up = std::chrono::steady_clock::now() + 90s;
  for (const auto& s : scans) {
    revolution_of[dds::from_msg_time(s.end_stamp())] = s.revolution();
    ASSERT_TRUE(scan_writer.write(s));
    const std::size_t sent = revolution_of.size();
    const auto deadline = std::min(std::chrono::steady_clock::now() + 10s, give_up);
    while (poses.size() + 6 < sent && std::chrono::steady_clock::now() < deadline) {
      pose_reader.wait(100ms);
      collect();
    }
  }
  // Rejected scans get no pose: wait until no pose arrived for 1.5 s.
  for (std::size_t before = 0; before != poses.size() || before == 0;) {
    before = poses.size();
    pose_reader.wait(1500ms);
    collect();
    if (before == poses.size()) break;
  }
  ASSERT_TRUE(node.running()) << node.stderr_text();

  // One pose per scan (a few early ones may be rejected, e.g. too few returns on the ground),
  // in order, each carrying the stamp and revolution of its scan.
  EXPECT_GE(poses.size(), scans.size() * 9 / 10);
  EXPECT_LE(poses.size(), scans.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].seq(), i);
    const auto it = revolution_of.find(dds::from_msg_time(poses[i].stamp()));
    ASSERT_NE(it, revolution_of.end()) << "pose " << i << " has the stamp of no scan";
    EXPECT_EQ(poses[i].scan_revolution(), it->second);
    if (i > 0) {
      EXPECT_GT(dds::from_msg_time(poses[i].stamp()), dds::from_msg_time(poses[i - 1].stamp()));
    }
  }
  // The lab is 8 x 6 m: every pose inside it, relative to the first.
  for (const auto& p : poses) {
    EXPECT_LT(std::abs(p.pose().x() - poses.front().pose().x()), 8.0);
    EXPECT_LT(std::abs(p.pose().y() - poses.front().pose().y()), 6.0);
  }

  // A late subscriber (joins after the last scan and after the node's last map update).
  std::this_thread::sleep_for(1200ms);
  dds::Reader<msg::OccupancyGrid> map_reader(participant, topics::kMap);
  std::vector<msg::OccupancyGrid> maps;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (maps.empty() && std::chrono::steady_clock::now() < deadline) {
    map_reader.wait(200ms);
    map_reader.take(maps);
  }
  ASSERT_FALSE(maps.empty()) << "a late subscriber got no map (flydar/map must be transient local)";
  const msg::OccupancyGrid& map = maps.back();
  EXPECT_NEAR(map.resolution_m(), 0.05f, 1e-6);
  ASSERT_EQ(map.data().size(), static_cast<std::size_t>(map.width()) * map.height());
  const double w_m = static_cast<double>(map.width()) * static_cast<double>(map.resolution_m());
  const double h_m = static_cast<double>(map.height()) * static_cast<double>(map.resolution_m());
  EXPECT_GT(w_m, 6.0);  // the lab's walls seen from inside: about 8 x 6 m, plus what shows through
  EXPECT_GT(h_m, 4.5);
  EXPECT_LT(w_m, 40.0);
  EXPECT_LT(h_m, 40.0);
  std::size_t occupied = 0, free = 0;
  // Probabilities 0..100. Occupied: map_saver's 0.65. Free: below 0.4, not map_saver's 0.25: after
  // 22 s (one young submap, ~20-40 misses per floor cell at a 0.49 miss update) the floor sits at
  // 0.2-0.3 and a small change in the scans moves most of it across 0.25.
  for (const auto v : map.data()) {
    occupied += v >= 65;
    free += v >= 0 && v < 40;
  }
  // Walls of 28 m perimeter at 5 cm: ~560 cells; free floor of ~40 m^2: ~16000 cells.
  EXPECT_GT(occupied, 300u);
  EXPECT_GT(free, 5000u);
  EXPECT_GT(free, 5 * occupied);
  std::printf("%zu scans published, %zu poses; late subscriber: map %u x %u cells, %zu occupied, %zu free\n",
              scans.size(), poses.size(), map.width(), map.height(), occupied, free);

  EXPECT_EQ(node.stop(5000ms), 0) << node.stderr_text();
  for (const char* ext : {".pgm", ".yaml", ".png"}) EXPECT_TRUE(std::filesystem::exists(dir + "/map" + ext)) << ext;
  // The trajectory after the final optimisation: one pose per published pose, the same stamps.
  const auto tum = slam::read_tum(dir + "/live.tum");
  ASSERT_EQ(tum.size(), poses.size());
  for (std::size_t i = 0; i < tum.size(); ++i) EXPECT_EQ(tum[i].stamp_ns, dds::from_msg_time(poses[i].stamp()));
  const auto ate = eval::slam::absolute_trajectory_error(tum, slam_sim::truth_at(flight, tum));
  std::printf("live trajectory against the simulator's truth: ATE RMS %.4f m, max %.4f m\n", ate.rms_m, ate.max_m);
  EXPECT_EQ(ate.matched, tum.size());
  EXPECT_LT(ate.rms_m, 0.05);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flydar
