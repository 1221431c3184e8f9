#include "flydar/sim/recording.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::sim {

Recording simulate(SimConfig config, std::shared_ptr<const World> world, bool laser) {
  if (!laser) config.laser.enabled = false;
  Simulation sim(config, std::move(world));
  Recording rec;
  sim.run(rec);
  return rec;
}

TruthTrack::TruthTrack(std::vector<TruthState> samples) : samples_(std::move(samples)) {
  if (samples_.empty()) throw std::invalid_argument("TruthTrack needs at least one sample");
  unwrapped_heading_.resize(samples_.size());
  unwrapped_heading_[0] = samples_[0].heading_rad;
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    // Unwrap with the rate's prediction, so sparse samples of a fast spin unwrap correctly.
    const double dt = ns_to_s(samples_[i].t_ns - samples_[i - 1].t_ns);
    const double predicted = 0.5 * (samples_[i].rate_rad_s + samples_[i - 1].rate_rad_s) * dt;
    const double diff = samples_[i].heading_rad - samples_[i - 1].heading_rad;
    unwrapped_heading_[i] = unwrapped_heading_[i - 1] + predicted + wrap_pi(diff - predicted);
  }
}

std::size_t TruthTrack::segment(std::int64_t t, double& frac) const {
  if (samples_.size() == 1 || t <= samples_.front().t_ns) {
    frac = 0.0;
    return 0;
  }
  if (t >= samples_.back().t_ns) {
    frac = 1.0;
    return samples_.size() - 2;
  }
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](std::int64_t v, const TruthState& s) { return v < s.t_ns; });
  const std::size_t i = static_cast<std::size_t>(it - samples_.begin()) - 1;
  frac = static_cast<double>(t - samples_[i].t_ns) / static_cast<double>(samples_[i + 1].t_ns - samples_[i].t_ns);
  return i;
}

double TruthTrack::rate_rad_s(std::int64_t t) const {
  if (samples_.size() == 1) return samples_[0].rate_rad_s;
  double f = 0.0;
  const std::size_t i = segment(t, f);
  return samples_[i].rate_rad_s + f * (samples_[i + 1].rate_rad_s - samples_[i].rate_rad_s);
}

double TruthTrack::rate_hz(std::int64_t t) const { return rad_s_to_hz(rate_rad_s(t)); }

double TruthTrack::heading_rad(std::int64_t t) const {
  if (samples_.size() == 1) return samples_[0].heading_rad;
  double f = 0.0;
  const std::size_t i = segment(t, f);
  // Integral of the linearly interpolated rate (exact for the simulator's piecewise-linear rate),
  // corrected to meet both end samples.
  const double dt = ns_to_s(samples_[i + 1].t_ns - samples_[i].t_ns);
  const double w0 = samples_[i].rate_rad_s, w1 = samples_[i + 1].rate_rad_s;
  const double predicted = w0 * dt + 0.5 * (w1 - w0) * dt;
  const double actual = unwrapped_heading_[i + 1] - unwrapped_heading_[i];
  const double tau = f * dt;
  return wrap_2pi(unwrapped_heading_[i] + w0 * tau + 0.5 * (w1 - w0) * f * tau + f * (actual - predicted));
}

Eigen::Vector3d TruthTrack::position_m(std::int64_t t) const {
  if (samples_.size() == 1) return samples_[0].position_m;
  double f = 0.0;
  const std::size_t i = segment(t, f);
  return samples_[i].position_m + f * (samples_[i + 1].position_m - samples_[i].position_m);
}

}  // namespace flydar::sim
