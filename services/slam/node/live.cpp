// Live mode of flydar-slam: flydar/scan in; flydar/pose per scan and flydar/map about once a second
// out (transient local), health at 1 Hz. Scans are queued by the DDS listener thread and processed
// in order by the main thread; a full queue drops the oldest scan (counted).
#include <spdlog/spdlog.h>

#include <condition_variable>
#include <deque>
#include <mutex>

#include "Scan.h"
#include "ScanPubSubTypes.h"
#include "Slam.h"
#include "SlamPubSubTypes.h"
#include "convert.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/eval/slam/map_picture.hpp"
#include "flydar/slam/map_io.hpp"
#include "flydar/slam/tum.hpp"
#include "live.hpp"
#include "offline.hpp"

namespace flydar::slam {

int run_live(const SlamConfig& config, const cli::CommonOptions& common, const std::string& map_out,
             const std::string& trajectory_out) {
  dds::Node node("slam", common);
  Slam core(config);
  dds::Writer<msg::Pose2DStamped> pose_writer(node.participant(), topics::kPose);
  dds::Writer<msg::OccupancyGrid> map_writer(node.participant(), topics::kMap);

  constexpr std::size_t kQueue = 32;
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<msg::PlanarScan> queue;
  dds::Reader<msg::PlanarScan> reader(node.participant(), topics::kScan,
                                      [&](const msg::PlanarScan& s, const eprosima::fastdds::dds::SampleInfo&) {
                                        std::lock_guard<std::mutex> lock(mutex);
                                        if (queue.size() >= kQueue) {
                                          queue.pop_front();
                                          node.health().drop("queue_full");
                                        }
                                        queue.push_back(s);
                                        ready.notify_one();
                                      });
  spdlog::info("waiting for scans on {}", topics::kScan);
  std::uint32_t pose_seq = 0, map_seq = 0;
  std::int64_t last_map_ns = 0;
  bool map_dirty = false;
  while (!shutdown::requested()) {
    msg::PlanarScan scan;
    {
      std::unique_lock<std::mutex> lock(mutex);
      if (!ready.wait_for(lock, std::chrono::milliseconds(100), [&] { return !queue.empty(); })) {
        scan = msg::PlanarScan{};
      } else {
        scan = std::move(queue.front());
        queue.pop_front();
      }
    }
    if (!scan.angles_rad().empty() || !scan.ranges_m().empty()) {
      node.health().in();
      const Scan input = from_msg(scan);
      const ScanResult r = core.add_scan(input);
      if (!r.accepted) {
        node.health().reject(r.reject_reason);
      } else {
        pose_writer.write(to_pose_msg(r, input.stamp_ns, pose_seq++, scan.revolution()));
        node.health().out();
        node.health().latency_s(ns_to_s(host_now_ns() - input.stamp_ns));
        map_dirty = true;
      }
    }
    const std::int64_t now = monotonic_now_ns();
    if (map_dirty && now - last_map_ns >= kNsPerSec) {
      map_writer.write(to_map_msg(core.map(), host_now_ns(), map_seq++));
      last_map_ns = now;
      map_dirty = false;
    }
  }
  core.finish();
  const auto map = core.map();
  map_writer.write(to_map_msg(map, host_now_ns(), map_seq++));
  if (!map_out.empty() && map.width > 0) {
    write_map_pgm_yaml(map_out, map);
    std::vector<Rigid2> path;
    for (const auto& p : core.trajectory()) path.push_back(p.pose);
    eval::slam::write_map_picture(map_out + ".png", map, {{path, "trajectory", plot::colors::cycle(1)}}, "flydar-slam (live)");
    spdlog::info("map: {}.pgm/.yaml/.png", map_out);
  }
  if (!trajectory_out.empty()) {
    const auto poses = to_stamped(core.trajectory());
    write_tum(trajectory_out, poses);
    spdlog::info("trajectory: {} ({} poses)", trajectory_out, poses.size());
  }
  return cli::kExitOk;
}

}  // namespace flydar::slam
