#include "imu_model.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::sim {
namespace {
constexpr double kGravity = 9.80665;
}

GyroModel::GyroModel(const GyroConfig& config, std::uint64_t seed) : cfg_(config), rng_(seed, Stream::Gyro) {
  const double b = deg_to_rad(cfg_.bias_sigma_dps);
  bias_ = Eigen::Vector3d(rng_.normal(b), rng_.normal(b), rng_.normal(b));
  limit_counts_ = std::min(32767L, std::lround(cfg_.range_dps / cfg_.lsb_dps));
}

double GyroModel::range_rad_s() const { return deg_to_rad(static_cast<double>(limit_counts_) * cfg_.lsb_dps); }

long GyroModel::range_limit(long counts, long limit, GyroOverRange mode, bool& flagged) {
  if (mode == GyroOverRange::Clip) {
    const long out = std::clamp(counts, -limit, limit);
    flagged = std::abs(out) >= limit;
    return out;
  }
  // Two's-complement wrap of a (limit+1)-magnitude register: +limit+1 reads as -(limit+1).
  const long span = 2 * (limit + 1);
  long out = (counts + limit + 1) % span;
  if (out < 0) out += span;
  out -= limit + 1;
  flagged = std::abs(out) >= limit;
  return out;
}

void GyroModel::raw_sample(double t, const Eigen::Vector3d& omega_b) {
  const double dt = std::max(0.0, t - last_t_);
  last_t_ = t;
  const double walk = deg_to_rad(cfg_.bias_walk_dps_rts) * std::sqrt(dt);
  const double sigma = deg_to_rad(cfg_.noise_density_dps_rthz) * std::sqrt(cfg_.raw_rate_hz);
  for (int k = 0; k < 3; ++k) {
    bias_[k] += rng_.normal(walk);
    const double dps = rad_to_deg(omega_b[k] + bias_[k] + rng_.normal(sigma));
    const double c = dps / cfg_.lsb_dps;
    const long counts = std::isfinite(c) ? std::lround(std::clamp(c, -1e9, 1e9)) : 0;
    bool flagged = false;
    const long out = range_limit(counts, limit_counts_, cfg_.over_range, flagged);
    if (flagged) clip_ |= static_cast<std::uint8_t>(1u << k);
    sum_[k] += deg_to_rad(static_cast<double>(out) * cfg_.lsb_dps);
  }
  ++count_;
}

void GyroModel::take(Eigen::Vector3d& mean, std::uint8_t& clipping) {
  if (count_ > 0) last_ = sum_ / count_;
  mean = last_;
  clipping = clip_;
  sum_.setZero();
  count_ = 0;
  clip_ = 0;
}

AccelModel::AccelModel(const AccelConfig& config, double imu_rate_hz, std::uint64_t seed)
    : cfg_(config), rng_(seed, Stream::Accel) {
  bias_ = Eigen::Vector3d(rng_.normal(cfg_.bias_sigma_m_s2), rng_.normal(cfg_.bias_sigma_m_s2),
                          rng_.normal(cfg_.bias_sigma_m_s2));
  sigma_ = cfg_.noise_density_ug_rthz * 1e-6 * kGravity * std::sqrt(imu_rate_hz);
}

Eigen::Vector3d AccelModel::specific_force(const FlightState& s, const Eigen::Vector3d& r) {
  const Eigen::Vector3d g_n(0, 0, kGravity);
  const Eigen::Vector3d a_hub_b = s.R_nb.transpose() * (enu_to_ned(s.acc_enu) - g_n);
  return a_hub_b + s.omega_dot_b.cross(r) + s.omega_b.cross(s.omega_b.cross(r));
}

Eigen::Vector3d AccelModel::measure(const FlightState& s, const Eigen::Vector3d& offset_b) {
  const Eigen::Vector3d f = specific_force(s, offset_b);
  const double lsb = cfg_.lsb_g * kGravity;
  const double limit = std::min(cfg_.range_g * kGravity, 32767.0 * lsb);
  Eigen::Vector3d out;
  for (int k = 0; k < 3; ++k) {
    const double v = std::clamp(f[k] + bias_[k] + rng_.normal(sigma_), -limit, limit);
    out[k] = std::round(v / lsb) * lsb;
  }
  return out;
}

double isa_pressure_hpa(double h) { return 1013.25 * std::pow(1.0 - 2.25577e-5 * h, 5.25588); }
double isa_altitude_m(double p) { return (1.0 - std::pow(p / 1013.25, 1.0 / 5.25588)) / 2.25577e-5; }

}  // namespace flydar::sim
