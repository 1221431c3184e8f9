#include "laser_model.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::sim {

LaserModel::LaserModel(const LaserConfig& config, double declination_rad, std::uint64_t seed)
    : cfg_(config), declination_(declination_rad), rng_(seed, Stream::Laser) {
  const double yaw = deg_to_rad(cfg_.yaw_deg);
  dir_b_ = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
}

LaserSample LaserModel::measure(std::uint64_t index, std::int64_t t_ns, const FlightState& s, const World& world) {
  LaserSample out;
  out.index = index;
  out.t_ns = t_ns;
  const Eigen::Vector3d origin = s.pos_enu + ned_to_enu(s.R_nb * cfg_.offset_m);
  const Eigen::Vector3d dir = ned_to_enu(s.R_nb * dir_b_);
  out.origin_m = origin.head<2>();
  const double horizontal = dir.head<2>().norm();
  const double alpha_world = std::atan2(dir.y(), dir.x());
  out.beam_angle_rad = wrap_pi(alpha_world + declination_);
  out.beam_heading_rad = enu_to_compass(out.beam_angle_rad);

  // Draw every random number every sample, so the stream stays aligned whatever happens.
  const double u_drop = rng_.uniform();
  const double n_range = rng_.normal();
  const double n_quality = rng_.normal();

  double range = 0.0;
  double incidence = 0.0;
  bool hit = false;
  if (horizontal > 1e-9) {
    const RayHit h = world.cast(origin.x(), origin.y(), dir.x() / horizontal, dir.y() / horizontal,
                                cfg_.range_max_m * horizontal);
    if (h.hit) {
      hit = true;
      range = h.distance_m / horizontal;
      incidence = h.incidence_rad;
    }
  }
  // Floor (z = 0) or ceiling.
  double plane = 0.0;
  if (dir.z() < -1e-12) {
    plane = origin.z() / -dir.z();
  } else if (dir.z() > 1e-12 && cfg_.ceiling_m > 0) {
    plane = (cfg_.ceiling_m - origin.z()) / dir.z();
  }
  if (plane > 0 && plane <= cfg_.range_max_m && (!hit || plane < range)) {
    hit = true;
    range = plane;
    incidence = std::acos(std::min(1.0, std::abs(dir.z())));
    out.hit_floor_or_ceiling = true;
  }
  if (!hit || range > cfg_.range_max_m) return out;
  out.true_range_m = static_cast<float>(range);
  if (range < cfg_.range_min_m) return out;

  double p_drop = cfg_.dropout_probability;
  if (incidence > deg_to_rad(cfg_.grazing_deg)) p_drop = std::max(p_drop, cfg_.grazing_dropout_probability);
  const double far_start = cfg_.far_fraction * cfg_.range_max_m;
  if (range > far_start && cfg_.range_max_m > far_start) {
    p_drop = std::max(p_drop, cfg_.far_dropout_probability * (range - far_start) / (cfg_.range_max_m - far_start));
  }
  if (u_drop < p_drop) return out;

  const double sigma = std::max(cfg_.noise_min_m, cfg_.noise_fraction * range);
  out.range_m = static_cast<float>(std::max(cfg_.range_min_m, range + sigma * n_range));
  const double q = 255.0 * std::sqrt(std::cos(incidence)) * (1.0 - 0.8 * range / cfg_.range_max_m) + 6.0 * n_quality;
  out.quality = static_cast<std::uint8_t>(std::clamp(std::lround(q), 1L, 255L));
  return out;
}

}  // namespace flydar::sim
