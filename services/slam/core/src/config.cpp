#include "flydar/slam/config.hpp"

namespace flydar::slam {

void load_slam_config(ConfigMap& m, SlamConfig& c) {
  m.get("hit_range_max_m", c.hit_range_max_m, 0.1, 1e4)
      .get("hit_range_min_m", c.hit_range_min_m, 0.0, 100.0)
      .get("free_ray_length_m", c.free_ray_length_m, 0.0, 1e3)
      .get("voxel_m", c.voxel_m, 1e-4, 1.0)
      .get("match_points_min", c.match_points_min, 1, 100000)
      .get("match_voxel_max_m", c.match_voxel_max_m, 1e-3, 10.0)
      .get("loop_points_min", c.loop_points_min, 1, 100000)
      .get("loop_voxel_max_m", c.loop_voxel_max_m, 1e-3, 10.0)
      .get("scan_points_min", c.scan_points_min, 1, 100000)
      .get("scan_time_offset_max_s", c.scan_time_offset_max_s, 0.0, 1e3)
      .get("deskew", c.deskew)
      .get("deskew_refinements", c.deskew_refinements, 0, 10)
      .get("resolution_m", c.resolution_m, 0.005, 1.0)
      .get("scans_per_submap", c.scans_per_submap, 1, 100000)
      .get("hit_probability", c.hit_probability, 0.5, 0.99)
      .get("miss_probability", c.miss_probability, 0.01, 0.5)
      .get("motion_max_time_s", c.motion_max_time_s, 0.0, 1e6)
      .get("motion_max_distance_m", c.motion_max_distance_m, 0.0, 1e3)
      .get("motion_max_angle_rad", c.motion_max_angle_rad, 0.0, 7.0)
      .get("velocity_scans", c.velocity_scans, 0, 100)
      .get("velocity_max_gap_s", c.velocity_max_gap_s, 0.0, 1e3)
      .get("velocity_per_time", c.velocity_per_time)
      .get("velocity_burst_s", c.velocity_burst_s, 0.0, 1e3)
      .get("velocity_time_ratio_max", c.velocity_time_ratio_max, 1.0, 1e3)
      .get("velocity_gain", c.velocity_gain, 0.0, 2.0)
      .get("velocity_median_scans", c.velocity_median_scans, 0, 100)
      .get("odometry_max_disagreement_m", c.odometry_max_disagreement_m, 0.0, 1e3)
      .get("odometry_max_disagreement_rad", c.odometry_max_disagreement_rad, 0.0, 7.0)
      .get("odometry_disagreement_prior_scale", c.odometry_disagreement_prior_scale, 0.0, 1e3)
      .get("odometry_disagreement_match_both", c.odometry_disagreement_match_both)
      .get("odometry_trust_rotation_rad", c.odometry_trust_rotation_rad, 0.0, 1.0)
      .get("odometry_trust_scans", c.odometry_trust_scans, 1, 100000)
      .get("odometry_trust_scale", c.odometry_trust_scale, 0.0, 1e4)
      .get("correlative_linear_window_m", c.correlative_linear_window_m, 0.0, 10.0)
      .get("correlative_angular_window_rad", c.correlative_angular_window_rad, 0.0, 3.15)
      .get("correlative_linear_rate_m_s", c.correlative_linear_rate_m_s, 0.0, 100.0)
      .get("correlative_linear_window_max_m", c.correlative_linear_window_max_m, 0.0, 10.0)
      .get("correlative_angular_rate_rad_s", c.correlative_angular_rate_rad_s, 0.0, 100.0)
      .get("correlative_angular_window_max_rad", c.correlative_angular_window_max_rad, 0.0, 3.15)
      .get("correlative_min_angular_step_rad", c.correlative_min_angular_step_rad, 0.0, 0.5)
      .get("correlative_translation_cost", c.correlative_translation_cost, 0.0, 1e3)
      .get("correlative_rotation_cost", c.correlative_rotation_cost, 0.0, 1e3)
      .get("local_branch_depth", c.local_branch_depth, 1, 12)
      .get("local_matcher_rebuild_nodes", c.local_matcher_rebuild_nodes, 1, 100000)
      .get("local_score_floor", c.local_score_floor, 0.1, 0.85)
      .get("local_unknown_probability", c.local_unknown_probability, 0.1, 0.9)
      .get("refine_occupied_weight", c.refine_occupied_weight, 0.0, 1e6)
      .get("refine_translation_weight", c.refine_translation_weight, 0.0, 1e6)
      .get("refine_rotation_weight", c.refine_rotation_weight, 0.0, 1e6)
      .get("refine_max_iterations", c.refine_max_iterations, 0, 1000)
      .get("max_speed_m_s", c.max_speed_m_s, 0.01, 1e4)
      .get("max_turn_rate_rad_s", c.max_turn_rate_rad_s, 0.01, 1e4)
      .get("branch_depth", c.branch_depth, 1, 12)
      .get("loop_max_distance_m", c.loop_max_distance_m, 0.0, 1e4)
      .get("loop_linear_window_m", c.loop_linear_window_m, 0.0, 1e3)
      .get("loop_min_angular_step_rad", c.loop_min_angular_step_rad, 0.0, 0.5)
      .get("loop_angular_window_rad", c.loop_angular_window_rad, 0.0, 3.15)
      .get("loop_min_score", c.loop_min_score, 0.1, 0.9)
      .get("loop_sampling_ratio", c.loop_sampling_ratio, 0.0, 1.0)
      .get("loop_translation_weight", c.loop_translation_weight, 0.0, 1e12)
      .get("loop_rotation_weight", c.loop_rotation_weight, 0.0, 1e12)
      .get("loop_huber_scale", c.loop_huber_scale, 0.0, 1e12)
      .get("loop_matcher_cache_mb", c.loop_matcher_cache_mb, 0.0, 1e6)
      .get("optimize_every_n_nodes", c.optimize_every_n_nodes, 0, 1000000)
      .get("optimizer_max_iterations", c.optimizer_max_iterations, 1, 10000)
      .get("intra_translation_weight", c.intra_translation_weight, 0.0, 1e12)
      .get("intra_rotation_weight", c.intra_rotation_weight, 0.0, 1e12)
      .get("local_translation_weight", c.local_translation_weight, 0.0, 1e12)
      .get("local_rotation_weight", c.local_rotation_weight, 0.0, 1e12)
      .get("odometry_translation_weight", c.odometry_translation_weight, 0.0, 1e12)
      .get("odometry_rotation_weight", c.odometry_rotation_weight, 0.0, 1e12)
      .get("map_max_cells", c.map_max_cells, 1e4, 1e10)
      .get("use_odometry", c.use_odometry);
}

SlamConfig load_slam_config_file(const std::string& path) {
  ConfigMap m = ConfigMap::load_file(path);
  SlamConfig c;
  load_slam_config(m, c);
  m.finish();
  return c;
}

}  // namespace flydar::slam
