#include "flydar/slam/pose_graph.hpp"

#include <algorithm>

#include "flydar/slam/refine_matcher.hpp"

namespace flydar::slam {

PoseGraph::PoseGraph(const SlamConfig& config) : config_(config) {}

Rigid2 PoseGraph::global_from_local() const {
  if (nodes_.empty()) return Rigid2::identity();
  const GraphNode& last = nodes_.back();
  return last.global_pose * last.local_pose.inverse();
}

int PoseGraph::submap_index(const Submap* submap) const {
  for (int i = static_cast<int>(submaps_.size()) - 1; i >= 0; --i) {
    if (submaps_[i].submap.get() == submap) return i;
  }
  return -1;
}

bool PoseGraph::sample(GraphSubmap& s) {
  // Deterministic sampler: search whenever the searched fraction falls below the ratio.
  ++s.search_pulses;
  if (static_cast<double>(s.searches) < config_.loop_sampling_ratio * s.search_pulses) {
    ++s.searches;
    return true;
  }
  return false;
}

const LoopGrids& PoseGraph::loop_grids_of(int si) {
  GraphSubmap& gs = submaps_[si];
  gs.last_use = ++use_clock_;
  if (gs.loop_grids) return *gs.loop_grids;
  gs.loop_grids = std::make_unique<LoopGrids>(gs.submap->cells(), config_.branch_depth);
  matcher_bytes_ += gs.loop_grids->memory_bytes();
  ++stats_.matcher_builds;
  const auto budget = static_cast<std::size_t>(config_.loop_matcher_cache_mb * 1024.0 * 1024.0);
  while (matcher_bytes_ > budget) {
    GraphSubmap* oldest = nullptr;
    for (auto& other : submaps_) {
      if (other.loop_grids && &other != &gs && (!oldest || other.last_use < oldest->last_use)) oldest = &other;
    }
    if (!oldest) break;  // only this one: kept even if over budget
    matcher_bytes_ -= oldest->loop_grids->memory_bytes();
    oldest->loop_grids.reset();
  }
  return *gs.loop_grids;
}

std::optional<PoseGraph::LoopMatch> PoseGraph::match_in_submap(int node_index, int si, double window_m,
                                                              double min_score,
                                                              const std::optional<Rigid2>& T_submap_node_guess) {
  GraphSubmap& gs = submaps_[static_cast<std::size_t>(si)];
  const GraphNode& node = nodes_[static_cast<std::size_t>(node_index)];
  const Rigid2 submap_local = gs.submap->local_pose();
  const Rigid2 guess =
      submap_local * (T_submap_node_guess ? *T_submap_node_guess : gs.global_pose.inverse() * node.global_pose);  // T_grid_node
  FastMatchOptions fo;
  fo.linear_window_m = window_m;
  fo.angular_window_rad = config_.loop_angular_window_rad;
  fo.min_score = min_score;
  fo.min_angular_step_rad = config_.loop_min_angular_step_rad;
  const LoopGrids& grids = loop_grids_of(si);
  const MatchResult coarse = grids.matcher.match(guess, node.loop_points, fo);
  if (!coarse.ok) return std::nullopt;
  RefineOptions ro;
  ro.occupied_weight = 20.0;
  ro.translation_weight = 10.0;
  ro.rotation_weight = 1.0;
  ro.max_iterations = config_.refine_max_iterations;
  const MatchResult fine = refine_match(grids.grid, coarse.pose, coarse.pose, node.loop_points, ro);
  return LoopMatch{submap_local.inverse() * fine.pose, coarse.score};
}

void PoseGraph::add_loop_constraint(int si, int node_index, const LoopMatch& match, bool wide) {
  RelativeConstraint c;
  c.kind = RelativeConstraint::Kind::SubmapNode;
  c.a = si;
  c.b = node_index;
  c.T_a_b = match.T_submap_node;
  c.translation_weight = config_.loop_translation_weight;
  c.rotation_weight = config_.loop_rotation_weight;
  c.huber_scale = wide ? config_.loop_wide_huber_scale : config_.loop_huber_scale;
  constraints_.push_back(c);
  loops_.push_back({node_index, si, wide, match.score, match.T_submap_node, constraints_.size() - 1, false});
  ++stats_.loop_closures;
}

Rigid2 PoseGraph::loop_residual(const LoopClosureRecord& loop) const {
  const Rigid2 estimate = submaps_[static_cast<std::size_t>(loop.submap)].global_pose.inverse() *
                          nodes_[static_cast<std::size_t>(loop.node)].global_pose;  // T_submap_node
  return estimate.inverse() * loop.T_submap_node;
}

bool PoseGraph::search(int node_index, int submap_index_) {
  GraphSubmap& gs = submaps_[submap_index_];
  const GraphNode& node = nodes_[node_index];
  if (!gs.submap->finished) return false;
  if ((gs.global_pose.inverse() * node.global_pose).norm() > config_.loop_max_distance_m) return false;
  if (!sample(gs)) return false;
  ++stats_.loop_searches;
  const std::optional<LoopMatch> match =
      match_in_submap(node_index, submap_index_, config_.loop_linear_window_m, config_.loop_min_score);
  if (!match) return false;
  add_loop_constraint(submap_index_, node_index, *match, false);
  loops_since_optimization_ = true;
  return true;
}

Rigid2 wide_search_estimate(const Rigid2& T_global_submap, const Rigid2& T_global_last_node,
                            const std::optional<Rigid2>& last_node_odometry, const Rigid2& T_global_node,
                            const std::optional<Rigid2>& node_odometry, bool from_odometry) {
  if (from_odometry && last_node_odometry && node_odometry)
    return T_global_submap.inverse() * T_global_last_node * (last_node_odometry->inverse() * *node_odometry);
  return T_global_submap.inverse() * T_global_node;
}

bool wide_search_due(const SlamConfig& config, int index, int last_closure_node, bool has_odometry) {
  if (config.loop_wide_window_m <= 0.0 || index % std::max(config.loop_wide_every_n_nodes, 1) != 0) return false;
  const int open_nodes =
      has_odometry && config.loop_wide_from_odometry ? config.loop_wide_open_nodes_odometry : config.loop_wide_open_nodes;
  return index - last_closure_node >= open_nodes;
}

std::vector<std::size_t> agreeing_candidates(const std::vector<WideLoopCandidate>& pool, const WideLoopCandidate& c,
                                             double max_m, double max_rad) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < pool.size(); ++k) {
    const WideLoopCandidate& o = pool[k];
    if (o.submap != c.submap || o.node == c.node) continue;
    const Rigid2 diff = o.correction.inverse() * c.correction;
    if (diff.norm() <= max_m && std::abs(diff.theta) <= max_rad) out.push_back(k);
  }
  return out;
}

bool PoseGraph::wide_search(int node_index) {
  const GraphNode& node = nodes_[static_cast<std::size_t>(node_index)];
  // The nearest finished submaps far enough along the path.
  std::vector<std::pair<double, int>> near;
  // Where the node is in a submap's frame: from the graph's estimates, or (loop_wide_from_odometry)
  // from the submap's last node and the odometry since it.
  const auto estimate_in = [&](const GraphSubmap& gs) {
    const GraphNode& last = nodes_[static_cast<std::size_t>(gs.nodes.back())];
    return wide_search_estimate(gs.global_pose, last.global_pose, last.odometry, node.global_pose, node.odometry,
                                config_.loop_wide_from_odometry);
  };
  for (int si = 0; si < static_cast<int>(submaps_.size()); ++si) {
    const GraphSubmap& gs = submaps_[static_cast<std::size_t>(si)];
    if (!gs.submap->finished || gs.nodes.empty()) continue;
    if (node.path_m - nodes_[static_cast<std::size_t>(gs.nodes.back())].path_m < config_.loop_wide_min_path_m) continue;
    const double d = estimate_in(gs).norm();
    if (d > config_.loop_max_distance_m + config_.loop_wide_window_m) continue;
    near.emplace_back(d, si);
  }
  std::sort(near.begin(), near.end());
  if (static_cast<int>(near.size()) > config_.loop_wide_submaps) near.resize(static_cast<std::size_t>(config_.loop_wide_submaps));
  // Forget candidates of nodes long past.
  std::erase_if(wide_candidates_, [&](const WideLoopCandidate& c) { return node_index - c.node > config_.loop_wide_memory_nodes; });
  bool closed = false;
  for (const auto& [d, si] : near) {
    ++stats_.wide_loop_searches;
    const GraphSubmap& gs = submaps_[static_cast<std::size_t>(si)];
    const Rigid2 estimate = gs.global_pose.inverse() * node.global_pose;  // T_submap_node
    const std::optional<LoopMatch> match =
        match_in_submap(node_index, si, config_.loop_wide_window_m, config_.loop_wide_min_score, estimate_in(gs));
    if (!match) continue;
    WideLoopCandidate c;
    c.node = node_index;
    c.submap = si;
    c.T_submap_node = match->T_submap_node;
    c.score = match->score;
    c.correction = c.T_submap_node * estimate.inverse();
    ++stats_.wide_loop_candidates;
    const std::vector<std::size_t> agreeing =
        agreeing_candidates(wide_candidates_, c, config_.loop_wide_agree_m, config_.loop_wide_agree_rad);
    if (static_cast<int>(agreeing.size()) + 1 >= config_.loop_wide_agree) {
      const auto add = [&](const WideLoopCandidate& w) {
        add_loop_constraint(w.submap, w.node, {w.T_submap_node, w.score}, true);
        ++stats_.wide_loop_closures;
      };
      add(c);
      for (auto it = agreeing.rbegin(); it != agreeing.rend(); ++it) {
        add(wide_candidates_[*it]);
        wide_candidates_.erase(wide_candidates_.begin() + static_cast<std::ptrdiff_t>(*it));
      }
      loops_since_optimization_ = true;
      closed = true;
    } else {
      wide_candidates_.push_back(c);
    }
  }
  return closed;
}

int PoseGraph::add_node(std::int64_t stamp_ns, NodeInfo&& info, const std::optional<Rigid2>& odometry,
                        bool* loop_closed) {
  const Rigid2 global_from_local_now = global_from_local();
  GraphNode node;
  node.stamp_ns = stamp_ns;
  node.local_pose = info.local_pose;
  node.global_pose = global_from_local_now * info.local_pose;
  node.odometry = odometry;
  if (!nodes_.empty())
    node.path_m = nodes_.back().path_m + (nodes_.back().local_pose.inverse() * info.local_pose).norm();
  node.returns = std::move(info.returns);
  node.misses = std::move(info.misses);
  node.loop_points = std::move(info.loop_points);
  const int index = static_cast<int>(nodes_.size());

  // Consecutive-node constraints: local matching and odometry.
  if (index > 0) {
    const GraphNode& prev = nodes_.back();
    RelativeConstraint c;
    c.kind = RelativeConstraint::Kind::NodeNode;
    c.a = index - 1;
    c.b = index;
    c.T_a_b = prev.local_pose.inverse() * node.local_pose;
    c.translation_weight = config_.local_translation_weight;
    c.rotation_weight = config_.local_rotation_weight;
    c.translation_sqrt_information =
        normalised_sqrt_information(info.translation_information, prev.local_pose.theta, config_.local_information_floor);
    constraints_.push_back(c);
    if (prev.odometry && node.odometry) {
      c.translation_sqrt_information = {1.0, 0.0, 1.0};
      c.T_a_b = prev.odometry->inverse() * *node.odometry;
      c.translation_weight = config_.odometry_translation_weight;
      c.rotation_weight = config_.odometry_rotation_weight;
      constraints_.push_back(c);
    }
  }
  nodes_.push_back(std::move(node));

  // The node in the submaps it went into (new submaps get their global pose now).
  std::vector<int> own_submaps;
  for (const auto& submap : info.submaps) {
    int si = submap_index(submap.get());
    if (si < 0) {
      GraphSubmap gs;
      gs.submap = submap;
      gs.global_pose = global_from_local_now * submap->local_pose();
      submaps_.push_back(std::move(gs));
      si = static_cast<int>(submaps_.size()) - 1;
    }
    submaps_[si].nodes.push_back(index);
    own_submaps.push_back(si);
    RelativeConstraint c;
    c.kind = RelativeConstraint::Kind::SubmapNode;
    c.a = si;
    c.b = index;
    c.T_a_b = submap->local_pose().inverse() * nodes_[index].local_pose;
    c.translation_weight = config_.intra_translation_weight;
    c.rotation_weight = config_.intra_rotation_weight;
    c.huber_scale = config_.intra_huber_scale;
    // The submaps' frames are the local frame's orientation (Submap::local_pose).
    c.translation_sqrt_information =
        normalised_sqrt_information(info.translation_information, submap->local_pose().theta, config_.local_information_floor);
    constraints_.push_back(c);
  }

  // Loop closure: this node against the finished submaps, a newly finished submap against old nodes.
  bool closed = false;
  for (int si = 0; si < static_cast<int>(submaps_.size()); ++si) {
    if (std::find(own_submaps.begin(), own_submaps.end(), si) != own_submaps.end()) continue;
    closed |= search(index, si);
  }
  if (info.finished) {
    const int si = submap_index(info.finished.get());
    if (si >= 0) {
      const auto& own = submaps_[si].nodes;
      for (int ni = 0; ni < index; ++ni) {
        if (std::binary_search(own.begin(), own.end(), ni)) continue;
        closed |= search(ni, si);
      }
    }
  }
  if (closed) last_closure_node_ = index;
  if (wide_search_due(config_, index, last_closure_node_, nodes_[static_cast<std::size_t>(index)].odometry.has_value())) {
    if (wide_search(index)) {
      closed = true;
      last_closure_node_ = index;
    }
  }
  if (loop_closed) *loop_closed = closed;

  ++nodes_since_optimization_;
  if (config_.optimize_every_n_nodes > 0 && nodes_since_optimization_ >= config_.optimize_every_n_nodes &&
      loops_since_optimization_) {
    optimize();
  }
  return index;
}

int PoseGraph::prune_loops(double max_m) {
  int dropped = 0;
  for (auto& loop : loops_) {
    // Closures across long loops stay: several agreeing matches confirmed them (loop_wide_agree),
    // and right after a long loop the graph can still be metres from them.
    if (loop.dropped || loop.wide || loop_residual(loop).norm() <= max_m) continue;
    RelativeConstraint& c = constraints_[loop.constraint];
    c.translation_weight = 0.0;
    c.rotation_weight = 0.0;
    loop.dropped = true;
    ++dropped;
  }
  stats_.loops_dropped += static_cast<std::uint64_t>(dropped);
  return dropped;
}

void PoseGraph::optimize() {
  std::vector<Rigid2> s(submaps_.size()), n(nodes_.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = submaps_[i].global_pose;
  for (std::size_t i = 0; i < n.size(); ++i) n[i] = nodes_[i].global_pose;
  optimize_pose_graph(s, n, constraints_, config_.optimizer_max_iterations);
  for (std::size_t i = 0; i < s.size(); ++i) submaps_[i].global_pose = s[i];
  for (std::size_t i = 0; i < n.size(); ++i) nodes_[i].global_pose = n[i];
  nodes_since_optimization_ = 0;
  loops_since_optimization_ = false;
  wide_candidates_.clear();  // their corrections were relative to the estimates before
  ++stats_.optimizations;
}

std::size_t PoseGraph::memory_bytes() const {
  std::size_t bytes = constraints_.capacity() * sizeof(RelativeConstraint);
  for (const auto& n : nodes_) {
    bytes += sizeof(GraphNode) + (n.returns.capacity() + n.misses.capacity() + n.loop_points.capacity()) *
                                     sizeof(Eigen::Vector2f);
  }
  for (const auto& s : submaps_) {
    bytes += s.submap->memory_bytes() + (s.loop_grids ? s.loop_grids->memory_bytes() : 0);
  }
  return bytes;
}

}  // namespace flydar::slam
