#include "flydar/rate_estimator/config.hpp"

#include <stdexcept>

#include "flydar/rate_estimator/isa.hpp"

namespace flydar::rate {

std::optional<Method> parse_method(const std::string& name) {
  if (name == "paper") return Method::Paper;
  if (name == "own") return Method::Own;
  return std::nullopt;
}

void load(ConfigMap& map, RateEstimatorConfig& c) {
  map.get_enum("method", c.method, {{"paper", Method::Paper}, {"own", Method::Own}});
  map.get("tick_hz", c.tick_hz, 10.0, 10000.0);
  map.get("gyro_range_rad_s", c.gyro_range_rad_s, 1.0, 1000.0);

  ConfigMap p = map.section("paper");
  p.get("q_bias", c.paper.q_bias, 0.0, 1e3)
      .get("q_y", c.paper.q_y, 0.0, 1.0)
      .get("r", c.paper.r, 1e-12, 1.0)
      .get("initial_bias_rad_s", c.paper.initial_bias_rad_s, -1e3, 1e3)
      .get("initial_bias_var", c.paper.initial_bias_var, 0.0, 1e6)
      .get("gap_s", c.paper.gap_s, 0.01, 60.0)
      .get("lock_s", c.paper.lock_s, 0.0, 60.0)
      .get("cos_floor", c.paper.cos_floor, 1e-6, 0.5)
      .get("centre_magnetometer", c.paper.centre_magnetometer)
      .get("centre_time_s", c.paper.centre_time_s, 0.01, 1000.0)
      .get("start_rate_hz", c.paper.start_rate_hz, 0.0, 100.0);

  ConfigMap o = map.section("own");
  auto& q = c.own;
  o.get("gyro_margin", q.gyro_margin, 0.0, 0.5)
      .get("gyro_noise_rad_s", q.gyro_noise_rad_s, 1e-6, 10.0)
      .get("gyro_bias_prior", q.gyro_bias_prior, 1e-6, 10.0)
      .get("gyro_averaged", q.gyro_averaged)
      .get("gyro_sample_hz", q.gyro_sample_hz, 0.0, 1e6)
      .get("gyro_bias_walk", q.gyro_bias_walk, 0.0, 10.0)
      .get("rate_time_constant_s", q.rate_time_constant_s, 0.01, 100.0)
      .get("target_walk", q.target_walk, 0.0, 1e4)
      .get("target_walk_manoeuvre", q.target_walk_manoeuvre, 0.0, 1e6)
      .get("manoeuvre_nis", q.manoeuvre_nis, 1.0, 1e3)
      .get("manoeuvre_hold_s", q.manoeuvre_hold_s, 0.0, 10.0)
      .get("phase_noise_floor_rad", q.phase_noise_floor_rad, 0.0, 1.0)
      .get("timing_walk", q.timing_walk, 0.0, 1.0)
      .get("mag_latency_sd_s", q.mag_latency_sd_s, 0.0, 0.1)
      .get("timing_max_rate_change", q.timing_max_rate_change, 0.0, 1e6)
      .get("estimate_timing", q.estimate_timing)
      .get("use_centripetal", q.use_centripetal)
      .get("accel_range_m_s2", q.accel_range_m_s2, 1.0, 1e4)
      .get("accel_noise_m_s2", q.accel_noise_m_s2, 1e-6, 100.0)
      .get("centripetal_walk", q.centripetal_walk, 0.0, 100.0)
      .get("tilt_walk", q.tilt_walk, 0.0, 100.0)
      .get("gate_sigma", q.gate_sigma, 1.0, 100.0)
      .get("max_outliers", q.max_outliers, 1, 1000)
      .get("lock_updates", q.lock_updates, 1, 10000)
      .get("gap_s", q.gap_s, 0.01, 60.0)
      .get("min_spin_hz", q.min_spin_hz, 0.0, 100.0);
  ConfigMap iron = o.section("iron");
  iron.get("memory_samples", q.iron.memory_samples, 10.0, 1e7)
      .get("refit_every", q.iron.refit_every, 1, 100000)
      .get("min_samples", q.iron.min_samples, 6, 64)
      .get("coverage_bins", q.iron.coverage_bins, 4, 64)
      .get("min_coverage", q.iron.min_coverage, 0.0, 1.0)
      .get("min_radius_g", q.iron.min_radius_g, 0.0, 10.0)
      .get("max_scatter", q.iron.max_scatter, 0.0, 10.0);
  ConfigMap timing = o.section("timing");
  timing.get("min_events", q.timing.min_events, 3, 100000)
      .get("period_span", q.timing.period_span, 1e-6, 0.5)
      .get("dense_fraction", q.timing.dense_fraction, 0.0, 1.0)
      .get("max_history_s", q.timing.max_history_s, 1.0, 1e6)
      .get("jitter_s", q.timing.jitter_s, 0.0, 0.1);
  ConfigMap cen = o.section("centripetal");
  cen.get("memory_samples", q.centripetal.memory_samples, 10.0, 1e9)
      .get("min_radius_m", q.centripetal.min_radius_m, 0.0, 10.0)
      .get("min_spread_rad2_s2", q.centripetal.min_spread_rad2_s2, 0.0, 1e6)
      .get("min_samples", q.centripetal.min_samples, 2, 100000000);
}

std::unique_ptr<Estimator> make_estimator(const RateEstimatorConfig& c) {
  std::string why;
  if (!build_isa_supported(&why)) throw std::runtime_error(why);
  if (c.method == Method::Paper) {
    PaperEkfConfig p = c.paper;
    p.tick_hz = c.tick_hz;
    return std::make_unique<PaperEkf>(p);
  }
  QuadratureTrackerConfig q = c.own;
  q.gyro_range_rad_s = c.gyro_range_rad_s;
  return std::make_unique<QuadratureTracker>(q);
}

}  // namespace flydar::rate
