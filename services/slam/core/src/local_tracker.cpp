#include "flydar/slam/local_tracker.hpp"

#include <cmath>

#include "flydar/common/time.hpp"
#include "flydar/slam/correlative_matcher.hpp"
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

LocalTracker::LocalTracker(const SlamConfig& config)
    : config_(config),
      submaps_(config.resolution_m, config.scans_per_submap, static_cast<float>(config.hit_probability),
               static_cast<float>(config.miss_probability), config.branch_depth) {}

Rigid2 LocalTracker::predict(std::int64_t stamp_ns, const std::optional<Rigid2>& odometry) const {
  if (!have_pose_) return Rigid2::identity();
  if (odometry && last_odometry_) return last_pose_ * (last_odometry_->inverse() * *odometry);
  if (!have_prev_) return last_pose_;
  // Constant velocity over short gaps; hold the pose over long ones.
  const double dt_prev = ns_to_s(last_stamp_ns_ - prev_stamp_ns_), dt = ns_to_s(stamp_ns - last_stamp_ns_);
  if (dt_prev <= 1e-4 || dt > 0.5 || dt_prev > 0.5) return last_pose_;
  const Rigid2 delta = prev_pose_.inverse() * last_pose_;
  const double k = dt / dt_prev;
  return last_pose_ * Rigid2{delta.x * k, delta.y * k, delta.theta * k};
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
  const Rigid2 prediction = predict(stamp_ns, odometry);
  Rigid2 pose = prediction;
  if (const Submap* target = submaps_.target()) {
    const PointCloud points = adaptive_voxel_filter(data.returns, config_.match_points_min,
                                                    static_cast<float>(config_.match_voxel_max_m));
    CorrelativeOptions co;
    co.linear_window_m = config_.correlative_linear_window_m;
    co.angular_window_rad = config_.correlative_angular_window_rad;
    co.min_angular_step_rad = config_.correlative_min_angular_step_rad;
    co.translation_cost = config_.correlative_translation_cost;
    co.rotation_cost = config_.correlative_rotation_cost;
    Rigid2 start = prediction;
    if (co.linear_window_m > 0.0 || co.angular_window_rad > 0.0) {
      start = correlative_match(target->grid, prediction, points, co).pose;
    }
    RefineOptions ro;
    ro.occupied_weight = config_.refine_occupied_weight;
    ro.translation_weight = config_.refine_translation_weight;
    ro.rotation_weight = config_.refine_rotation_weight;
    ro.max_iterations = config_.refine_max_iterations;
    const MatchResult refined = refine_match(target->grid, start, start, points, ro);
    pose = refined.pose;
    result.score = refined.score;
    if (have_pose_) {
      // A match implying an impossible speed is a wrong match: reject the scan.
      const double dt = std::max(ns_to_s(stamp_ns - last_stamp_ns_), 0.05);
      const Rigid2 jump = prediction.inverse() * pose;
      if (jump.norm() > config_.max_speed_m_s * dt + config_.correlative_linear_window_m + 0.5 ||
          std::abs(jump.theta) > config_.max_turn_rate_rad_s * dt + config_.correlative_angular_window_rad) {
        result.reject_reason = "huge_jump";
        return result;
      }
    }
  }
  result.ok = true;
  result.local_pose = pose;

  if (have_pose_) {
    prev_stamp_ns_ = last_stamp_ns_;
    prev_pose_ = last_pose_;
    have_prev_ = true;
  }
  last_stamp_ns_ = stamp_ns;
  last_pose_ = pose;
  last_odometry_ = odometry;
  have_pose_ = true;

  if (!motion_filter_passes(stamp_ns, pose)) return result;
  have_node_ = true;
  node_stamp_ns_ = stamp_ns;
  node_pose_ = pose;
  NodeInfo node;
  node.local_pose = pose;
  node.returns = data.returns;
  node.misses = data.misses;
  node.loop_points = adaptive_voxel_filter(data.returns, config_.loop_points_min,
                                           static_cast<float>(config_.loop_voxel_max_m));
  node.finished = submaps_.insert(pose.translation().cast<float>(), transform(pose, data.returns),
                                  transform(pose, data.misses));
  node.submaps = submaps_.last_inserted();
  result.node = std::move(node);
  return result;
}

}  // namespace flydar::slam
