// bench-slam-loop-probe: what would loop closure score at the true pose? Runs the SLAM core over a
// log, then, for reference relations whose two stamps are both graph nodes, places the second
// node's loop-closure points where the relation says it is in the oldest finished submap that
// holds the first node and not the second, and prints the branch-and-bound score there (and the best score within a small
// window around it) beside loop_min_score, and how far the SLAM's own estimate of that pose is
// from it. Tells a loop that was never searched (the estimate too far off) from one whose
// correct match scores too low. "self" is what the submap's own nodes score at their own poses
// (every 10th node): the most a match against that submap can expect, set by how often its cells
// were hit.
//
//   bench-slam-loop-probe --log LOG.clf.gz --relations LOG.relations [--odometry] [--config FILE]
//                         [--t1 A:B] [--t2 C:D] [--max-pairs N]
//   --t1, --t2: seconds after the first scan of the relations' stamps to probe.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "flydar/common/cli.hpp"
#include "flydar/common/log.hpp"
#include "flydar/eval/slam/metrics.hpp"
#include "flydar/slam/config.hpp"
#include "offline.hpp"
#include "flydar/slam/pose_graph.hpp"

using namespace flydar;
namespace fs = std::filesystem;

namespace {

struct Range {
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  bool contains(double t) const { return t >= from && t < to; }
};

Range parse_range(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  Range r;
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    if (colon > 0) r.from = std::stod(text.substr(0, colon));
    if (colon + 1 < text.size()) r.to = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw cli::UsageError(option + " '" + text + "': expected FROM:TO in seconds (either may be empty)");
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("bench-slam-loop-probe", [&] {
    CLI::App app{"bench-slam-loop-probe: loop-closure scores at the true relative poses of a benchmark log"};
    std::string log_path, relations_path, config_path, t1_text = ":", t2_text = ":";
    bool odometry = false;
    int max_pairs = 30;
    double window_m = 0.5;
    double search_window_m = 0.0, search_min_score = 0.35;
    app.add_option("--log", log_path, "CARMEN log (.clf / .clf.gz)")->required();
    app.add_option("--relations", relations_path, "the log's reference relations")->required();
    app.add_flag("--odometry", odometry, "use the log's odometry");
    app.add_option("--config", config_path, "SLAM configuration YAML (default: built-in defaults)");
    app.add_option("--t1", t1_text, "FROM:TO, seconds after the first scan, of the first stamps to probe");
    app.add_option("--t2", t2_text, "FROM:TO of the second stamps");
    app.add_option("--max-pairs", max_pairs, "at most this many relations")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--window-m", window_m, "window around the true pose for the best nearby score")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--search-window-m", search_window_m,
                   "also search from the SLAM's estimate with this linear window (0: no search) and print what it finds")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--search-min-score", search_min_score, "the minimum score of that search")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    log::init("slam-loop-probe");
    const Range r1 = parse_range(t1_text, "--t1"), r2 = parse_range(t2_text, "--t2");
    for (const auto& p : {log_path, relations_path}) {
      if (!fs::exists(p)) throw cli::UsageError("no such file: '" + p + "'");
    }
    slam::SlamConfig config;
    if (!config_path.empty()) config = slam::load_slam_config_file(config_path);
    config.use_odometry = odometry;
    std::vector<eval::slam::Relation> relations;
    try {
      relations = eval::slam::read_relations(relations_path);
    } catch (const std::runtime_error& e) {
      throw cli::UsageError(e.what());
    }

    slam::Slam slam(config);
    std::fprintf(stderr, "running the SLAM over %s ...\n", log_path.c_str());
    const slam::OfflineResult run = slam::run_offline(log_path, slam);
    const slam::PoseGraph& graph = slam.graph();
    const auto& nodes = graph.nodes();
    if (nodes.empty()) {
      std::printf("no graph nodes: nothing to probe\n");
      return 1;
    }
    const std::int64_t origin = run.trajectory.empty() ? nodes.front().stamp_ns : run.trajectory.front().stamp_ns;
    std::map<std::int64_t, int> node_at;  // stamp -> node index
    for (int i = 0; i < static_cast<int>(nodes.size()); ++i) node_at[nodes[static_cast<std::size_t>(i)].stamp_ns] = i;
    const auto find_node = [&](std::int64_t t) -> int {
      auto it = node_at.lower_bound(t - 1'000'000);
      if (it == node_at.end() || std::llabs(it->first - t) > 1'000'000) return -1;
      return it->second;
    };
    std::map<int, std::unique_ptr<slam::LoopGrids>> grids;  // by submap
    std::map<int, double> self_score;                        // by submap
    const auto& submaps = graph.submaps();
    std::printf("loop_min_score %.2f; score: at the true pose; best: within %.2f m / 5 deg of it; "
                "estimate off: the SLAM's pose of the second node in the submap's frame against the true one\n",
                config.loop_min_score, window_m);
    if (search_window_m > 0.0)
      std::printf("found: the best match within %.1f m / %.2f rad of the estimate (min score %.2f), its score "
                  "and distance from the truth\n",
                  search_window_m, config.loop_angular_window_rad, search_min_score);
    std::printf("%9s %9s %7s %8s %8s %8s %14s %12s", "t1 s", "t2 s", "submap", "self", "score", "best",
                "estimate off m", "off deg");
    if (search_window_m > 0.0) std::printf(" %8s %10s %9s %7s", "found", "found off m", "off deg", "ms");
    std::printf("\n");
    int printed = 0;
    for (const auto& rel : relations) {
      if (printed >= max_pairs) break;
      const double t1 = static_cast<double>(rel.t1_ns - origin) * 1e-9, t2 = static_cast<double>(rel.t2_ns - origin) * 1e-9;
      if (!r1.contains(t1) || !r2.contains(t2)) continue;
      const int n1 = find_node(rel.t1_ns), n2 = find_node(rel.t2_ns);
      if (n1 < 0 || n2 < 0) continue;
      const slam::GraphNode& a = nodes[static_cast<std::size_t>(n1)];
      const slam::GraphNode& b = nodes[static_cast<std::size_t>(n2)];
      for (int si = 0; si < static_cast<int>(submaps.size()); ++si) {
        const slam::GraphSubmap& gs = submaps[static_cast<std::size_t>(si)];
        if (!gs.submap->finished) continue;
        if (!std::binary_search(gs.nodes.begin(), gs.nodes.end(), n1)) continue;
        if (std::binary_search(gs.nodes.begin(), gs.nodes.end(), n2)) continue;  // not a loop
        auto& g = grids[si];
        if (!g) g = std::make_unique<slam::LoopGrids>(gs.submap->cells(), config.branch_depth);
        // The grid frame is the local frame the submap was built in.
        const slam::Rigid2 truth = a.local_pose * rel.delta;
        const slam::Rigid2 estimate = gs.submap->local_pose() * (gs.global_pose.inverse() * b.global_pose);
        slam::FastMatchOptions at;
        at.linear_window_m = 0.0;
        at.angular_window_rad = 0.0;
        at.min_score = 0.0;
        const slam::MatchResult exact = g->matcher.match(truth, b.loop_points, at);
        slam::FastMatchOptions near = at;
        near.linear_window_m = window_m;
        near.angular_window_rad = 5.0 * std::numbers::pi / 180.0;
        near.min_angular_step_rad = config.loop_min_angular_step_rad;
        const slam::MatchResult best = g->matcher.match(truth, b.loop_points, near);
        if (!self_score.count(si)) {
          double sum = 0.0;
          int count = 0;
          for (std::size_t k = 0; k < gs.nodes.size(); k += 10) {
            const slam::GraphNode& own = nodes[static_cast<std::size_t>(gs.nodes[k])];
            const slam::MatchResult m = g->matcher.match(own.local_pose, own.loop_points, at);
            sum += m.ok ? m.score : 0.0;
            ++count;
          }
          self_score[si] = count > 0 ? sum / count : 0.0;
        }
        const slam::Rigid2 off = truth.inverse() * estimate;
        std::printf("%9.1f %9.1f %7d %8.3f %8.3f %8.3f %14.2f %12.1f", t1, t2, si, self_score[si],
                    exact.ok ? exact.score : 0.0,
                    best.ok ? best.score : 0.0, off.norm(), std::abs(off.theta) * 180.0 / std::numbers::pi);
        if (search_window_m > 0.0) {
          slam::FastMatchOptions wide;
          wide.linear_window_m = search_window_m;
          wide.angular_window_rad = config.loop_angular_window_rad;
          wide.min_score = search_min_score;
          wide.min_angular_step_rad = config.loop_min_angular_step_rad;
          const auto start = std::chrono::steady_clock::now();
          const slam::MatchResult found = g->matcher.match(estimate, b.loop_points, wide);
          const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
          if (found.ok) {
            const slam::Rigid2 err = truth.inverse() * found.pose;
            std::printf(" %8.3f %10.2f %9.1f %7.1f", found.score, err.norm(), std::abs(err.theta) * 180.0 / std::numbers::pi, ms);
          } else {
            std::printf(" %8s %10s %9s %7.1f", "none", "-", "-", ms);
          }
        }
        std::printf("\n");
        ++printed;
        break;  // the first (oldest) finished submap holding the first node
      }
    }
    if (printed == 0) std::printf("no relation in the ranges has both stamps as graph nodes in a finished submap\n");
    return 0;
  });
}
