#pragma once
// Global SLAM (Hess et al., ICRA 2016, section V): nodes (scans that passed the motion filter) and
// submaps with global poses; constraints from local matching (node in the submaps it was inserted
// into, consecutive nodes, odometry) and from loop closure: each new node is searched for in the
// finished submaps near it, and each newly finished submap for the older nodes near it, with the
// branch-and-bound matcher then the continuous refinement. Every `optimize_every_n_nodes` nodes the
// whole graph is optimised (sparse pose adjustment). Runs in the caller's thread, deterministic.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "flydar/slam/config.hpp"
#include "flydar/slam/local_tracker.hpp"
#include "flydar/slam/pose_graph_optimizer.hpp"

namespace flydar::slam {

struct GraphNode {
  std::int64_t stamp_ns = 0;
  Rigid2 local_pose;   // T_local_sensor
  Rigid2 global_pose;  // T_global_sensor
  std::optional<Rigid2> odometry;
  double path_m = 0.0;  // local path length from the first node
  PointCloud returns;  // sensor frame
  PointCloud misses;
  PointCloud loop_points;
};

// What the loop-closure search needs of a finished submap: its grid, decompressed, and the
// branch-and-bound grids built from it. Cached (pose graph, least recently used first out).
struct LoopGrids {
  LoopGrids(ProbabilityGrid g, int depth) : grid(std::move(g)), matcher(grid, depth) {}
  std::size_t memory_bytes() const { return grid.memory_bytes() + matcher.memory_bytes(); }
  ProbabilityGrid grid;
  FastMatcher matcher;
};

struct GraphSubmap {
  std::shared_ptr<Submap> submap;
  Rigid2 global_pose;  // T_global_submap
  std::vector<int> nodes;  // nodes inserted into it
  int search_pulses = 0;   // loop-closure sampling
  int searches = 0;
  std::unique_ptr<LoopGrids> loop_grids;  // while cached
  std::uint64_t last_use = 0;
};

// A match of the wide loop search (loop_wide_*, config.hpp): a candidate until enough candidates
// from other nodes agree with it.
struct WideLoopCandidate {
  int node = 0;
  int submap = 0;
  Rigid2 T_submap_node;  // the match
  double score = 0.0;
  Rigid2 correction;     // the match times the estimate's inverse, in the submap's frame
};

// Indices of the candidates in `pool` that agree with `c`: the same submap, another node, and a
// correction within `max_m` and `max_rad` of c's.
std::vector<std::size_t> agreeing_candidates(const std::vector<WideLoopCandidate>& pool, const WideLoopCandidate& c,
                                             double max_m, double max_rad);

// Where the wide loop search looks for a node in a finished submap (T_submap_node): the graph's
// estimate, or, with `from_odometry` and odometry at both, the pose of the submap's last node
// (its estimate) moved by the odometry since it. Over a long loop the odometry's heading can
// drift less than the scan matching's (Freiburg hospital: 0.5-8.5 deg against up to 30 in the
// shipped run, 35 with normals on scans with odometry).
Rigid2 wide_search_estimate(const Rigid2& T_global_submap, const Rigid2& T_global_last_node,
                            const std::optional<Rigid2>& last_node_odometry, const Rigid2& T_global_node,
                            const std::optional<Rigid2>& node_odometry, bool from_odometry);

// Whether the wide loop search looks for node `index` (loop_wide_*, config.hpp): every
// loop_wide_every_n_nodes-th node, once loop_wide_open_nodes nodes have passed since the last loop
// closure, or loop_wide_open_nodes_odometry for a node with odometry (with loop_wide_from_odometry:
// it is looked for where the odometry puts it). Never with loop_wide_window_m 0.
bool wide_search_due(const SlamConfig& config, int index, int last_closure_node, bool has_odometry);

struct PoseGraphStats {
  std::uint64_t loop_searches = 0;
  std::uint64_t loop_closures = 0;
  std::uint64_t optimizations = 0;
  std::uint64_t matcher_builds = 0;  // loop grids decompressed and built (again, after eviction)
  std::uint64_t wide_loop_searches = 0;    // loop_wide_*: wide searches,
  std::uint64_t wide_loop_candidates = 0;  // matches found by them,
  std::uint64_t wide_loop_closures = 0;    // and confirmed (also counted in loop_closures)
  std::uint64_t loops_dropped = 0;         // loop closures dropped by prune_loops
};

// One loop closure: node `node` matched in finished submap `submap` at T_submap_node (refined),
// with the branch-and-bound score it was accepted at (mean probability of its points' cells,
// loop_min_score or loop_wide_min_score); `wide` when the wide search closed it.
struct LoopClosureRecord {
  int node = 0;
  int submap = 0;
  bool wide = false;
  double score = 0.0;
  Rigid2 T_submap_node;
  std::size_t constraint = 0;  // its index among the graph's constraints
  bool dropped = false;        // by prune_loops: no longer part of the graph
};

class PoseGraph {
 public:
  explicit PoseGraph(const SlamConfig& config);
  // Adds a node from local SLAM; returns its index. True in *loop_closed when this call closed a loop.
  int add_node(std::int64_t stamp_ns, NodeInfo&& info, const std::optional<Rigid2>& odometry, bool* loop_closed);
  // Optimises the whole graph now.
  void optimize();
  // Drops the loop closures whose residual (loop_residual) is longer than `max_m` from the graph,
  // except those of the wide search (loop_prune_residual_m, config.hpp); returns how many. Call
  // optimize() afterwards.
  int prune_loops(double max_m);

  const std::vector<GraphNode>& nodes() const { return nodes_; }
  const std::vector<GraphSubmap>& submaps() const { return submaps_; }
  // T_global_local: maps the newest local poses into the global frame.
  Rigid2 global_from_local() const;
  const PoseGraphStats& stats() const { return stats_; }
  // Every loop closure so far, in the order they were added.
  const std::vector<LoopClosureRecord>& loop_closures() const { return loops_; }
  // Where the loop closure puts its node, in the frame of the node's current estimate: identity
  // when the graph agrees with it. After the optimisation, a large residual is a closure the
  // others outvoted (a wrong match, or a right one the graph could not follow).
  Rigid2 loop_residual(const LoopClosureRecord& loop) const;
  std::size_t memory_bytes() const;

 private:
  int submap_index(const Submap* submap) const;
  bool sample(GraphSubmap& s);
  bool search(int node, int submap);
  // Branch and bound within `window_m` of the node's estimate in the submap, then the refinement:
  // T_submap_node, or nothing below `min_score`.
  struct LoopMatch {
    Rigid2 T_submap_node;
    double score = 0.0;
  };
  std::optional<LoopMatch> match_in_submap(int node, int submap, double window_m, double min_score,
                                           const std::optional<Rigid2>& T_submap_node_guess = std::nullopt);
  void add_loop_constraint(int submap, int node, const LoopMatch& match, bool wide);
  // Loop closure across a long loop (loop_wide_*, config.hpp); true if it closed one.
  bool wide_search(int node);
  // The grid and branch-and-bound grids of a finished submap, from the bounded cache.
  const LoopGrids& loop_grids_of(int submap);

  SlamConfig config_;
  std::vector<GraphNode> nodes_;
  std::vector<GraphSubmap> submaps_;
  std::vector<RelativeConstraint> constraints_;
  std::vector<LoopClosureRecord> loops_;
  int nodes_since_optimization_ = 0;
  bool loops_since_optimization_ = false;
  PoseGraphStats stats_;
  std::size_t matcher_bytes_ = 0;
  std::uint64_t use_clock_ = 0;
  std::vector<WideLoopCandidate> wide_candidates_;  // not yet confirmed
  int last_closure_node_ = 0;
};

}  // namespace flydar::slam
