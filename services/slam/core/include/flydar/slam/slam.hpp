#pragma once
// The SLAM core's entry point: feed scans in time order, get a pose per scan; ask for the
// trajectory (every accepted scan, with the latest corrections) and the occupancy map at any time.
//
//   flydar::slam::Slam slam(config);
//   for (const Scan& s : scans) { auto r = slam.add_scan(s); if (r.accepted) use(r.pose); }
//   slam.finish();                       // final optimisation
//   auto trajectory = slam.trajectory(); // one pose per accepted scan
//   auto map = slam.map();
//
// Bad input is rejected and counted, never fatal: empty or malformed scans, NaN ranges (dropped
// point by point), time not increasing, scans with too few returns, odometry that jumps (ignored
// for that scan), matches implying an impossible motion. Deterministic; no clock is read.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flydar/slam/config.hpp"
#include "flydar/slam/local_tracker.hpp"
#include "flydar/slam/occupancy_map.hpp"
#include "flydar/slam/pose_graph.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

struct ScanResult {
  bool accepted = false;
  std::string reject_reason;  // when !accepted
  Rigid2 pose;                // T_global_sensor at the time of the scan
  double match_score = 0.0;
  bool node_added = false;
  bool loop_closed = false;
  // The local tracker's view, for per-scan traces (local frame: before any loop closure).
  Rigid2 local_pose;
  Rigid2 predicted_local_pose;
  double search_window_m = 0.0;
  // What the prediction was: "extrapolation" (no odometry), "odometry", "odometry_proven",
  // "distrusted" (odometry disagreeing, matched around the extrapolation), "vindicated" (the
  // odometry's match scored higher and was taken).
  const char* prediction_source = "extrapolation";
};

struct TrajectoryPose {
  std::int64_t stamp_ns = 0;
  Rigid2 pose;  // T_global_sensor
};

struct SlamCounters {
  std::uint64_t scans_in = 0;
  std::uint64_t scans_accepted = 0;
  std::map<std::string, std::uint64_t> rejected;  // by reason
  std::map<std::string, std::uint64_t> points_dropped;  // non_finite, too_near, too_far, bad_time
  std::uint64_t odometry_ignored = 0;  // invalid or jumping odometry
  std::uint64_t time_gaps = 0;         // gaps over 10 s (accepted)
  std::uint64_t odometry_distrusted = 0;  // odometry disagreeing with the motion so far: not used
  std::uint64_t odometry_vindicated = 0;  // disagreeing, but its match scored higher: used
  std::uint64_t odometry_proven = 0;      // scans predicted from odometry proven good (stronger prior)
  std::uint64_t gap_turns = 0;  // scans after a gap matched by the full-circle search (gap_search_margin)
  std::uint64_t low_score_scans = 0;  // matched far worse than the scans before: no node (node_min_score_ratio)
  std::uint64_t nodes = 0;
  std::uint64_t submaps = 0;
  std::uint64_t loop_searches = 0;
  std::uint64_t loop_closures = 0;
  std::uint64_t wide_loop_searches = 0;  // across long loops (loop_wide_*); their closures are in
  std::uint64_t wide_loop_closures = 0;  // loop_closures too
  std::uint64_t loops_dropped = 0;  // loop closures dropped after the final optimisation (loop_prune_residual_m)
  std::uint64_t optimizations = 0;
};

class Slam {
 public:
  explicit Slam(const SlamConfig& config = {});
  ScanResult add_scan(const Scan& scan);
  // Final optimisation of the pose graph; then the loop closures it outvoted are dropped and it is
  // solved again (loop_prune_residual_m).
  void finish();
  std::vector<TrajectoryPose> trajectory() const;
  // Occupancy map of every node at its optimised pose.
  // 0: the submap resolution; coarser when the extent needs more than `map_max_cells` cells.
  OccupancyMap map(double resolution_m = 0.0) const;
  SlamCounters counters() const;
  const PoseGraph& graph() const { return graph_; }
  std::size_t memory_bytes() const { return graph_.memory_bytes(); }

 private:
  ScanResult reject(const std::string& reason);
  std::optional<Rigid2> checked_odometry(const Scan& scan);

  SlamConfig config_;
  LocalTracker tracker_;
  PoseGraph graph_;
  SlamCounters counters_;
  bool have_stamp_ = false;
  std::int64_t last_stamp_ns_ = 0;
  std::optional<Rigid2> last_odometry_;
  std::int64_t last_odometry_stamp_ns_ = 0;
  struct Entry {
    std::int64_t stamp_ns;
    int node;             // newest node at the time of the scan
    Rigid2 T_node_scan;   // from local matching
  };
  std::vector<Entry> entries_;
};

}  // namespace flydar::slam
