#include "flydar/slam/slam.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include "flydar/common/time.hpp"
#include "flydar/slam/scan_preparation.hpp"

namespace flydar::slam {
namespace {

bool finite(const Rigid2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

}  // namespace

Slam::Slam(const SlamConfig& config) : config_(config), tracker_(config), graph_(config) {}

ScanResult Slam::reject(const std::string& reason) {
  ++counters_.rejected[reason];
  ScanResult r;
  r.reject_reason = reason;
  return r;
}

std::optional<Rigid2> Slam::checked_odometry(const Scan& scan) {
  if (!config_.use_odometry || !scan.odometry) return std::nullopt;
  if (!finite(*scan.odometry)) {
    ++counters_.odometry_ignored;
    last_odometry_.reset();
    return std::nullopt;
  }
  if (last_odometry_) {
    const double dt = std::max(ns_to_s(scan.stamp_ns - last_odometry_stamp_ns_), 0.05);
    const Rigid2 d = last_odometry_->inverse() * *scan.odometry;
    const bool jump = (d.norm() > config_.max_speed_m_s * dt && d.norm() >= config_.odometry_jump_min_m) ||
                      std::abs(d.theta) > config_.max_turn_rate_rad_s * dt;
    if (jump) {
      ++counters_.odometry_ignored;  // a jump: restart odometry deltas from here
      last_odometry_ = scan.odometry;
      last_odometry_stamp_ns_ = scan.stamp_ns;
      return std::nullopt;
    }
  }
  last_odometry_ = scan.odometry;
  last_odometry_stamp_ns_ = scan.stamp_ns;
  return scan.odometry;
}

ScanResult Slam::add_scan(const Scan& scan) {
  ++counters_.scans_in;
  if (scan.ranges_m.empty()) return reject("empty");
  if (scan.ranges_m.size() != scan.angles_rad.size()) return reject("malformed");
  if (!scan.time_offsets_s.empty() && scan.time_offsets_s.size() != scan.ranges_m.size()) return reject("malformed");
  if (have_stamp_ && scan.stamp_ns <= last_stamp_ns_) return reject("time_not_increasing");

  const PreparedScan prepared = prepare_scan(scan, config_);
  if (prepared.non_finite) counters_.points_dropped["non_finite"] += prepared.non_finite;
  if (prepared.too_near) counters_.points_dropped["too_near"] += prepared.too_near;
  if (prepared.too_far) counters_.points_dropped["too_far"] += prepared.too_far;
  if (prepared.bad_time) counters_.points_dropped["bad_time"] += prepared.bad_time;
  if (static_cast<int>(prepared.data.returns.size()) < config_.scan_points_min) return reject("too_few_points");

  if (have_stamp_ && ns_to_s(scan.stamp_ns - last_stamp_ns_) > 10.0) ++counters_.time_gaps;
  std::optional<Rigid2> odometry = checked_odometry(scan);
  LocalResult local = tracker_.add(scan.stamp_ns, prepared.data, odometry);
  if (!local.ok) return reject(local.reject_reason);
  if (local.odometry_proven) ++counters_.odometry_proven;
  if (local.odometry_vindicated) ++counters_.odometry_vindicated;
  if (local.gap_turn) ++counters_.gap_turns;
  if (local.low_score) ++counters_.low_score_scans;
  if (local.odometry_distrusted) {
    ++counters_.odometry_distrusted;
    odometry.reset();  // no odometry constraint across it in the graph
  }
  have_stamp_ = true;
  last_stamp_ns_ = scan.stamp_ns;

  ScanResult result;
  result.accepted = true;
  result.match_score = local.score;
  result.local_pose = local.local_pose;
  result.predicted_local_pose = local.prediction;
  result.search_window_m = local.linear_window_m;
  if (local.odometry_vindicated) {
    result.prediction_source = "vindicated";
  } else if (local.odometry_distrusted) {
    result.prediction_source = "distrusted";
  } else if (local.odometry_proven) {
    result.prediction_source = "odometry_proven";
  } else if (local.odometry_trusted) {
    result.prediction_source = "odometry";
  }
  if (local.node) {
    result.node_added = true;
    graph_.add_node(scan.stamp_ns, std::move(*local.node), odometry, &result.loop_closed);
  }
  const int node = static_cast<int>(graph_.nodes().size()) - 1;
  const GraphNode& ref = graph_.nodes()[static_cast<std::size_t>(node)];
  const Rigid2 T_node_scan = ref.local_pose.inverse() * local.local_pose;
  entries_.push_back({scan.stamp_ns, node, T_node_scan});
  result.pose = ref.global_pose * T_node_scan;
  ++counters_.scans_accepted;
  return result;
}

void Slam::finish() {
  if (graph_.nodes().empty()) return;
  graph_.optimize();
  // The closures the optimised graph outvoted are dropped, and the graph solved without them
  // (loop_prune_residual_m, config.hpp).
  if (config_.loop_prune_residual_m > 0.0 && graph_.prune_loops(config_.loop_prune_residual_m) > 0) graph_.optimize();
}

std::vector<TrajectoryPose> Slam::trajectory() const {
  std::vector<TrajectoryPose> out;
  out.reserve(entries_.size());
  const auto& nodes = graph_.nodes();
  for (const auto& e : entries_) {
    out.push_back({e.stamp_ns, nodes[static_cast<std::size_t>(e.node)].global_pose * e.T_node_scan});
  }
  return out;
}

OccupancyMap Slam::map(double resolution_m) const {
  double res = resolution_m > 0.0 ? resolution_m : config_.resolution_m;
  const auto& nodes = graph_.nodes();
  // Sized once to the bounds of every point (growing by doubling could need four times the memory).
  Eigen::AlignedBox2d bounds;
  std::vector<PointCloud> returns(nodes.size()), misses(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const GraphNode& n = nodes[i];
    bounds.extend(n.global_pose.translation());
    returns[i].reserve(n.returns.size());
    misses[i].reserve(n.misses.size());
    for (const auto& p : n.returns) returns[i].push_back((n.global_pose * p.cast<double>()).cast<float>());
    for (const auto& p : n.misses) misses[i].push_back((n.global_pose * p.cast<double>()).cast<float>());
    for (const auto& p : returns[i]) bounds.extend(p.cast<double>());
    for (const auto& p : misses[i]) bounds.extend(p.cast<double>());
  }
  if (bounds.isEmpty()) bounds.extend(Eigen::Vector2d(0.0, 0.0));
  // A rectangle of cells at resolution r, a margin of 4 around the points, the corner on a multiple
  // of r (grids of one resolution share cell edges; a square of the longer side would cost up to
  // twice the memory on long buildings). Coarsened by whole factors to fit map_max_cells.
  const auto corner = [&](double r) {
    return Eigen::Vector2d((std::floor(bounds.min().x() / r) - 4.0) * r, (std::floor(bounds.min().y() / r) - 4.0) * r);
  };
  const auto cells = [&](double r, int* w, int* h) {
    const Eigen::Vector2d o = corner(r);
    *w = static_cast<int>(std::ceil((bounds.max().x() - o.x()) / r)) + 5;
    *h = static_cast<int>(std::ceil((bounds.max().y() - o.y()) / r)) + 5;
    return static_cast<double>(*w) * static_cast<double>(*h);
  };
  int width = 0, height = 0;
  const double base = res;
  for (int k = 2; cells(res, &width, &height) > config_.map_max_cells && k <= 100000; ++k) res = base * k;
  const Eigen::Vector2d origin = corner(res);
  ProbabilityGrid grid(res, origin, width, height);
  const RangeInserter inserter(static_cast<float>(config_.hit_probability),
                               static_cast<float>(config_.miss_probability));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    inserter.insert(nodes[i].global_pose.translation().cast<float>(), returns[i], misses[i], grid);
  }
  return to_occupancy_map(grid);
}

SlamCounters Slam::counters() const {
  SlamCounters c = counters_;
  c.nodes = graph_.nodes().size();
  c.submaps = graph_.submaps().size();
  c.loop_searches = graph_.stats().loop_searches;
  c.loop_closures = graph_.stats().loop_closures;
  c.wide_loop_searches = graph_.stats().wide_loop_searches;
  c.wide_loop_closures = graph_.stats().wide_loop_closures;
  c.loops_dropped = graph_.stats().loops_dropped;
  c.optimizations = graph_.stats().optimizations;
  return c;
}

}  // namespace flydar::slam
