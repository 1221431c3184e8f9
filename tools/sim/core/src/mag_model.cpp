#include "mag_model.hpp"

#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::sim {

MagModel::MagModel(const SimConfig& config, std::uint64_t seed)
    : cfg_(config.mag), noise_rng_(seed, Stream::Mag), timing_rng_(seed, Stream::MagTiming) {
  const double D = deg_to_rad(config.earth.declination_deg);
  const double I = deg_to_rad(config.earth.inclination_deg);
  const double F = config.earth.intensity_gauss;
  field_n_ = F * Eigen::Vector3d(std::cos(I) * std::cos(D), std::cos(I) * std::sin(D), std::sin(I));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) soft_(r, c) = cfg_.soft_iron[static_cast<std::size_t>(r * 3 + c)];
  }
  period_s_ = 1.0 / cfg_.sample_rate_hz;
  phase_s_ = timing_rng_.uniform(0.0, period_s_);
  next_s_ = phase_s_ + timing_rng_.uniform(-1.0, 1.0) * cfg_.jitter_us * 1e-6;
  if (next_s_ < 0) next_s_ += period_s_;
}

void MagModel::sample(const FlightState& s) {
  Eigen::Vector3d m = soft_ * earth_field_body(s.R_nb) + cfg_.hard_iron_gauss + cfg_.interference_gauss * s.throttle;
  for (int k = 0; k < 3; ++k) {
    m[k] += noise_rng_.normal(cfg_.noise_gauss);
    if (cfg_.lsb_gauss > 0) m[k] = std::round(m[k] / cfg_.lsb_gauss) * cfg_.lsb_gauss;
  }
  pending_.push_back({next_s_ + cfg_.latency_us * 1e-6, next_s_, m});
  ++samples_;
  ++k_;
  next_s_ = phase_s_ + static_cast<double>(k_) * period_s_ + timing_rng_.uniform(-1.0, 1.0) * cfg_.jitter_us * 1e-6;
}

MagModel::Delivery MagModel::deliver(double t) {
  bool fresh = false;
  const double interval = cfg_.publish_max_hz > 0 ? 1.0 / cfg_.publish_max_hz : 0.0;
  while (!pending_.empty() && pending_.front().available_s <= t) {
    const Pending& p = pending_.front();
    if (p.available_s - last_publish_s_ >= interval) {
      if (fresh) ++lost_;  // an earlier published sample is overwritten before the message
      last_.value = p.value;
      last_.measured_s = p.measured_s;
      last_publish_s_ = p.available_s;
      fresh = true;
    } else {
      ++lost_;  // skipped by the publication cap
    }
    pending_.pop_front();
  }
  Delivery d = last_;
  d.fresh = fresh;
  d.lost = lost_;
  lost_ = 0;
  return d;
}

}  // namespace flydar::sim
