#include "flydar/slam/local_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/slam/fast_matcher.hpp"
#include "flydar/slam/point_filter.hpp"
#include "flydar/slam/refine_matcher.hpp"

namespace flydar::slam {
namespace {

PointCloud transform(const Rigid2& T, const PointCloud& points) {
  PointCloud out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back((T * p.cast<double>()).cast<float>());
  return out;
}

}  // namespace

Rigid2 median_motion(const std::vector<Rigid2>& poses) {
  std::vector<double> xs, ys, ts;
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    const Rigid2 d = poses[i].inverse() * poses[i + 1];
    xs.push_back(d.x);
    ys.push_back(d.y);
    ts.push_back(d.theta);
  }
  const auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    const auto mid = static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    const double upper = v[static_cast<std::size_t>(mid)];
    if (v.size() % 2 == 1) return upper;
    return 0.5 * (*std::max_element(v.begin(), v.begin() + mid) + upper);
  };
  return Rigid2{median(xs), median(ys), median(ts)};
}

LocalTracker::LocalTracker(const SlamConfig& config)
    : config_(config),
      submaps_(config.resolution_m, config.scans_per_submap, static_cast<float>(config.hit_probability),
               static_cast<float>(config.miss_probability)) {}

std::optional<std::size_t> LocalTracker::velocity_window(std::int64_t stamp_ns, int scans) const {
  if (scans <= 0 || history_.size() < 2) return std::nullopt;
  const double dt = ns_to_s(stamp_ns - last_stamp_ns_);
  if (dt > config_.velocity_max_gap_s) return std::nullopt;
  const std::size_t k = std::min(history_.size() - 1, static_cast<std::size_t>(scans));
  const std::size_t first = history_.size() - 1 - k;
  const double span = ns_to_s(last_stamp_ns_ - history_[first].first);
  if (span > config_.velocity_max_gap_s * static_cast<double>(k)) return std::nullopt;
  return first;
}

int LocalTracker::median_scans(bool with_odometry) const {
  return !with_odometry && config_.velocity_median_scans_without_odometry > 0
             ? config_.velocity_median_scans_without_odometry
             : config_.velocity_median_scans;
}

std::optional<Rigid2> LocalTracker::extrapolate(std::int64_t stamp_ns, bool timed_scan, bool with_odometry) const {
  // Constant velocity per scan (some logs stamp their scans in bursts, Intel: several a millisecond
  // apart then a gap, while the scans themselves come at a steady rate): for scans without point
  // times the median motion between consecutive scans over the last `velocity_median_scans`, else
  // the mean over the last `velocity_scans`; with `velocity_per_time` per elapsed time when the
  // stamps are regular. No extrapolation across a gap in the data.
  const int median_count = median_scans(with_odometry);
  const bool median = median_count > 0 && !timed_scan;
  const std::optional<std::size_t> window = velocity_window(stamp_ns, median ? median_count : config_.velocity_scans);
  if (!window) return std::nullopt;
  const std::size_t first = *window;
  const std::size_t k = history_.size() - 1 - first;
  const double dt = ns_to_s(stamp_ns - last_stamp_ns_);
  const double span = ns_to_s(last_stamp_ns_ - history_[first].first);
  double f = 1.0 / static_cast<double>(k);
  if (config_.velocity_per_time && span > 0.0) {
    bool burst = dt < config_.velocity_burst_s;
    for (std::size_t i = first; i + 1 < history_.size(); ++i) {
      burst |= ns_to_s(history_[i + 1].first - history_[i].first) < config_.velocity_burst_s;
    }
    if (!burst) {
      const double ratio = std::clamp(dt * static_cast<double>(k) / span, 1.0 / config_.velocity_time_ratio_max,
                                      config_.velocity_time_ratio_max);
      f *= ratio;
    }
  }
  f *= config_.velocity_gain;
  if (median) {
    // Per scan, robust: the median of the scan-to-scan motions (f * k: the elapsed-time ratio and
    // the gain, as for the mean).
    std::vector<Rigid2> poses;
    for (std::size_t i = first; i < history_.size(); ++i) poses.push_back(history_[i].second);
    const Rigid2 m = median_motion(poses);
    const double g = f * static_cast<double>(k);
    return last_pose_ * Rigid2{m.x * g, m.y * g, m.theta * g};
  }
  const Rigid2 delta = history_[first].second.inverse() * last_pose_;
  return last_pose_ * Rigid2{delta.x * f, delta.y * f, delta.theta * f};
}

std::optional<Twist2> LocalTracker::velocity(std::int64_t stamp_ns) const {
  const std::optional<std::size_t> window = velocity_window(stamp_ns, config_.velocity_scans);
  if (!window) return std::nullopt;
  const double span = ns_to_s(last_stamp_ns_ - history_[*window].first);
  if (span <= 0.0) return std::nullopt;
  return twist_between(history_[*window].second, last_pose_, span);
}

LocalTracker::Prediction LocalTracker::predict(std::int64_t stamp_ns, const std::optional<Rigid2>& odometry,
                                               bool timed_scan) const {
  Prediction p;
  p.search.min_angular_step_rad = config_.correlative_min_angular_step_rad;
  p.search.min_score = kMinProbability;
  const std::optional<Rigid2> extrapolation = have_pose_ ? extrapolate(stamp_ns, timed_scan, odometry.has_value()) : std::nullopt;
  const Rigid2 extrapolated = extrapolation ? *extrapolation : (have_pose_ ? last_pose_ : Rigid2::identity());
  double odometry_gap_m = 0.0;
  if (have_pose_ && odometry && last_odometry_) {
    const Rigid2 d = last_odometry_->inverse() * *odometry;
    const Rigid2 from_odometry = last_pose_ * d;
    const Rigid2 disagreement = extrapolated.inverse() * from_odometry;
    // Without an extrapolation (after a gap) there is nothing to disagree with.
    if (!extrapolation || (disagreement.norm() <= config_.odometry_max_disagreement_m &&
                           std::abs(disagreement.theta) <= config_.odometry_max_disagreement_rad)) {
      p.pose = from_odometry;  // the odometry delta, trusted
      p.trusted_odometry = true;
    } else {
      // Not trusted: search around the extrapolation, in a window that reaches the odometry's pose.
      p.odometry_distrusted = true;
      p.odometry_pose = from_odometry;
      odometry_gap_m = disagreement.norm() + config_.correlative_linear_window_m;
    }
  }
  if (!p.trusted_odometry) p.pose = extrapolated;
  // The window grows with the time since the previous scan.
  const double dt = have_pose_ ? ns_to_s(stamp_ns - last_stamp_ns_) : 1.0;
  p.search.linear_window_m =
      std::min(std::max(config_.correlative_linear_window_m + config_.correlative_linear_rate_m_s * dt, odometry_gap_m),
               config_.correlative_linear_window_max_m);
  p.search.angular_window_rad =
      std::min(config_.correlative_angular_window_rad + config_.correlative_angular_rate_rad_s * dt,
               config_.correlative_angular_window_max_rad);
  // Odometry and extrapolation disagreeing: either may be right; the prior may be scaled down.
  const double prior_scale = p.odometry_distrusted ? config_.odometry_disagreement_prior_scale : 1.0;
  p.odometry_proven = p.trusted_odometry && config_.odometry_trust_scale > 0.0 && odometry_proven();
  const double translation_scale = p.odometry_proven ? config_.odometry_trust_scale : 1.0;
  // Proven odometry bounds the rotation search (odometry_proven_angular_window_rad).
  if (p.odometry_proven && config_.odometry_proven_angular_window_rad > 0.0)
    p.search.angular_window_rad = std::min(p.search.angular_window_rad, config_.odometry_proven_angular_window_rad);
  p.search.translation_cost = prior_scale * translation_scale * config_.correlative_translation_cost;
  p.search.rotation_cost = prior_scale * config_.correlative_rotation_cost;
  p.refine_translation_weight = prior_scale * translation_scale * config_.refine_translation_weight;
  p.refine_rotation_weight = prior_scale * config_.refine_rotation_weight;
  p.after_gap = have_pose_ && !extrapolation && !p.trusted_odometry && dt > config_.velocity_max_gap_s;
  return p;
}

const FastMatcher& LocalTracker::target_matcher(const Submap& target) {
  // Rebuilt when the target changes or has taken `local_matcher_rebuild_nodes` more scans: between
  // rebuilds the search misses the newest few scans of a submap of 90 or more; the refinement
  // always runs on the current grid.
  if (!matcher_ || matcher_target_ != &target ||
      target.num_scans - matcher_scans_ >= std::max(config_.local_matcher_rebuild_nodes, 1)) {
    matcher_.reset();  // before building the next: never two at a time
    matcher_ = std::make_unique<FastMatcher>(target.grid, config_.local_branch_depth,
                                             static_cast<float>(config_.local_score_floor),
                                             static_cast<float>(unknown_for(target)));
    matcher_target_ = &target;
    matcher_scans_ = target.num_scans;
  }
  return *matcher_;
}

double LocalTracker::unknown_for(const Submap& target) const {
  // A young target (the log's first submap, its first scans): never-observed cells neutral.
  return target.num_scans < config_.local_unknown_young_scans ? 0.5 : config_.local_unknown_probability;
}

bool LocalTracker::odometry_proven() const {
  const std::size_t n = odometry_rotation_errors_.size();
  if (config_.odometry_trust_rotation_rad <= 0.0 || n < static_cast<std::size_t>(config_.odometry_trust_scans / 2 + 1))
    return false;
  std::vector<double> v(odometry_rotation_errors_.begin(), odometry_rotation_errors_.end());
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid < config_.odometry_trust_rotation_rad;
}

bool LocalTracker::score_is_poor(double score) const {
  if (config_.node_min_score_ratio <= 0.0) return false;
  if (recent_scores_.size() < static_cast<std::size_t>(std::max(config_.node_score_window / 2, 1))) return false;
  std::vector<double> sorted(recent_scores_.begin(), recent_scores_.end());
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  return score < config_.node_min_score_ratio * *middle;
}

bool LocalTracker::motion_filter_passes(std::int64_t stamp_ns, const Rigid2& pose) const {
  if (!have_node_) return true;
  if (ns_to_s(stamp_ns - node_stamp_ns_) > config_.motion_max_time_s) return true;
  const Rigid2 d = node_pose_.inverse() * pose;
  return d.norm() > config_.motion_max_distance_m || std::abs(d.theta) > config_.motion_max_angle_rad;
}

LocalResult LocalTracker::add(std::int64_t stamp_ns, const RangeData& data, const std::optional<Rigid2>& odometry) {
  LocalResult result;
  if (static_cast<int>(data.returns.size()) < config_.scan_points_min) {
    result.reject_reason = "too_few_points";
    return result;
  }
  const bool has_times = !data.return_times_s.empty() || !data.miss_times_s.empty();
  const Prediction predicted = predict(stamp_ns, odometry, has_times);
  const Rigid2& prediction = predicted.pose;
  Rigid2 pose = prediction;
  result.prediction = prediction;
  result.linear_window_m = predicted.search.linear_window_m;
  result.odometry_trusted = predicted.trusted_odometry;
  // De-skew with the velocity so far (scans with per-point times only).
  const bool timed = config_.deskew && has_times;
  const std::optional<Twist2> twist = timed && have_pose_ ? velocity(stamp_ns) : std::nullopt;
  RangeData deskewed;
  if (twist) deskewed = deskew(data, *twist);
  const RangeData* scan = twist ? &deskewed : &data;
  const auto match_points = [&](const RangeData& d) {
    if (config_.match_max_incidence_rad > 0.0) {
      const PointCloud kept = drop_grazing(d.returns, static_cast<float>(config_.match_max_incidence_rad),
                                           static_cast<float>(config_.surface_fill_tolerance_m));
      if (static_cast<int>(kept.size()) >= config_.scan_points_min)
        return adaptive_voxel_filter(kept, config_.match_points_min, static_cast<float>(config_.match_voxel_max_m));
    }
    return adaptive_voxel_filter(d.returns, config_.match_points_min, static_cast<float>(config_.match_voxel_max_m));
  };
  bool vindicated = false;
  bool scored = false;  // matched against a submap (the first scan of a log has none)
  std::array<double, 3> information{};  // the match's, when matched with normals
  if (const Submap* target = submaps_.target()) {
    scored = true;
    const PointCloud points = match_points(*scan);
    // Scans with odometry leave the normals and the floor out: the odometry predicts the
    // translation along walls (with `surface_normals_with_odometry` only while it is proven, where
    // they would only take rotation information away).
    const bool use_normals =
        config_.refine_surface_normals &&
        (config_.surface_normals_with_odometry ? !predicted.odometry_proven : !odometry.has_value());
    const PointCloud normals =
        use_normals
            ? surface_normals(points, scan->returns, config_.normal_neighbours, static_cast<float>(config_.normal_radius_m),
                              static_cast<float>(config_.normal_max_flatness))
            : PointCloud{};
    const PointCloud* normals_or_none = use_normals ? &normals : nullptr;
    const FastMatchOptions& co = predicted.search;
    const double dt = ns_to_s(stamp_ns - last_stamp_ns_);
    // Correlative search around `centre`, then the refinement (prior: the centre's translation,
    // the correlative angle), then optionally de-skewed again with the velocity the match implies.
    struct Match {
      MatchResult refined;
      std::optional<RangeData> deskewed;  // when de-skewed again
    };
    const auto match_from = [&](const Rigid2& centre, const FastMatchOptions& search) {
      Match m;
      Rigid2 start = centre;
      if (search.linear_window_m > 0.0 || search.angular_window_rad > 0.0) {
        const MatchResult coarse = target_matcher(*target).match(centre, points, search);
        if (coarse.ok) start = coarse.pose;
      }
      RefineOptions ro;
      ro.occupied_weight = config_.refine_occupied_weight;
      ro.translation_weight = predicted.refine_translation_weight;
      ro.rotation_weight = predicted.refine_rotation_weight;
      ro.max_iterations = config_.refine_max_iterations;
      ro.unknown_probability = static_cast<float>(unknown_for(*target));
      ro.free_direction_floor = use_normals ? config_.refine_free_direction_floor : 0.0;
      // Not on scans with point times (Flydar's): their de-skew refinements run without normals,
      // and with the balance the moving-room test drifted (de-skewed 0.017 -> 0.062 m RMS).
      ro.normal_balance_max = has_times ? 0.0 : config_.refine_normal_balance_max;
      const Rigid2 prior{centre.x, centre.y, start.theta};
      m.refined = refine_match(target->grid, prior, start, points, ro, normals_or_none);
      for (int i = 0; timed && have_pose_ && dt > 0.0 && dt <= config_.velocity_max_gap_s && i < config_.deskew_refinements;
           ++i) {
        m.deskewed = deskew(data, twist_between(last_pose_, m.refined.pose, dt));
        m.refined = refine_match(target->grid, prior, m.refined.pose, match_points(*m.deskewed), ro);
      }
      return m;
    };
    Match match = match_from(prediction, co);
    Rigid2 centre = prediction;
    double angular_window_rad = co.angular_window_rad;
    if (predicted.after_gap && config_.gap_search_margin >= 0.0) {
      // The sensor may have turned any amount during the gap (gap_search_margin, config.hpp).
      FastMatchOptions circle = co;
      circle.angular_window_rad = std::numbers::pi;
      circle.translation_cost = 0.0;
      circle.rotation_cost = 0.0;
      Match turned = match_from(prediction, circle);
      if (turned.refined.score >= match.refined.score + config_.gap_search_margin) {
        match = std::move(turned);
        angular_window_rad = circle.angular_window_rad;
        result.gap_turn = true;
      }
    }
    if (predicted.odometry_distrusted && config_.odometry_disagreement_match_both) {
      // Either may be right (a turn that ends between two scans leaves the extrapolation turning):
      // the better-scoring match decides.
      Match other = match_from(predicted.odometry_pose, co);
      if (other.refined.score > match.refined.score) {
        match = std::move(other);
        centre = predicted.odometry_pose;
        vindicated = true;
      }
    }
    if (match.deskewed) {
      deskewed = std::move(*match.deskewed);
      scan = &deskewed;
    }
    pose = match.refined.pose;
    result.score = match.refined.score;
    // Not for scans with point times (Flydar's): on the simulated office flights the weighting
    // measured 0.001-0.002 m worse over three seeds (local_information_floor, config.hpp).
    if (use_normals && !has_times)
      information = {match.refined.information_xx, match.refined.information_xy, match.refined.information_yy};
    if (have_pose_) {
      // A match implying an impossible speed is a wrong match: reject the scan.
      const double dt_jump = std::max(dt, 0.05);
      const Rigid2 jump = centre.inverse() * pose;
      if (jump.norm() > config_.max_speed_m_s * dt_jump + co.linear_window_m + 0.5 ||
          std::abs(jump.theta) > config_.max_turn_rate_rad_s * dt_jump + angular_window_rad) {
        result.reject_reason = "huge_jump";
        return result;
      }
    }
  }
  result.ok = true;
  result.local_pose = pose;
  result.odometry_distrusted = predicted.odometry_distrusted && !vindicated;
  result.odometry_vindicated = vindicated;
  result.odometry_proven = predicted.odometry_proven;

  if (predicted.trusted_odometry && have_pose_ && odometry && last_odometry_) {
    const double matched = pose.theta - last_pose_.theta;
    const double odometered = odometry->theta - last_odometry_->theta;
    odometry_rotation_errors_.push_back(std::abs(wrap_pi(matched - odometered)));
    while (odometry_rotation_errors_.size() > static_cast<std::size_t>(std::max(config_.odometry_trust_scans, 1)))
      odometry_rotation_errors_.pop_front();
  }
  history_.emplace_back(stamp_ns, pose);
  const int kept = std::max(
      {config_.velocity_scans, config_.velocity_median_scans, config_.velocity_median_scans_without_odometry, 1});
  while (history_.size() > static_cast<std::size_t>(kept) + 1) history_.pop_front();
  last_stamp_ns_ = stamp_ns;
  last_pose_ = pose;
  last_odometry_ = odometry;
  have_pose_ = true;

  // Judged against the scores before this one, then remembered (node_min_score_ratio, config.hpp).
  const bool poorly_matched = scored && score_is_poor(result.score);
  if (scored) {
    recent_scores_.push_back(result.score);
    while (recent_scores_.size() > static_cast<std::size_t>(config_.node_score_window)) recent_scores_.pop_front();
  }
  if (!motion_filter_passes(stamp_ns, pose)) return result;
  if (poorly_matched) {
    result.low_score = true;
    return result;
  }
  have_node_ = true;
  node_stamp_ns_ = stamp_ns;
  node_pose_ = pose;
  NodeInfo node;
  node.local_pose = pose;
  node.translation_information = information;
  node.returns = scan->returns;
  node.misses = scan->misses;
  node.loop_points = adaptive_voxel_filter(scan->returns, config_.loop_points_min,
                                           static_cast<float>(config_.loop_voxel_max_m));
  const PointCloud surface =
      config_.surface_fill_max_gap_m > 0.0
          ? fill_surfaces(scan->returns, static_cast<float>(config_.surface_fill_max_gap_m),
                          static_cast<float>(config_.surface_fill_tolerance_m), static_cast<float>(0.5 * config_.resolution_m))
          : PointCloud{};
  node.finished = submaps_.insert(pose.translation().cast<float>(), transform(pose, scan->returns),
                                  transform(pose, scan->misses), transform(pose, surface));
  node.submaps = submaps_.last_inserted();
  result.node = std::move(node);
  return result;
}

}  // namespace flydar::slam
