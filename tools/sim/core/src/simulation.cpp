#include "flydar/sim/simulation.hpp"

#include <cmath>
#include <limits>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flight.hpp"
#include "imu_model.hpp"
#include "laser_model.hpp"
#include "mag_model.hpp"

namespace flydar::sim {
namespace {

// A periodic event source: event k at start + offset + k * period (ns, rounded).
struct Ticker {
  double offset_ns = 0.0;
  double period_ns = 0.0;
  std::uint64_t k = 0;
  bool enabled = true;
  std::int64_t start_ns = 0;
  std::int64_t next() const {
    if (!enabled) return std::numeric_limits<std::int64_t>::max();
    return start_ns + std::llround(offset_ns + static_cast<double>(k) * period_ns);
  }
};

}  // namespace

struct Simulation::Impl {
  SimConfig cfg;
  std::shared_ptr<const World> world;
  FlightModel flight;
  GyroModel gyro;
  AccelModel accel;
  MagModel mag;
  LaserModel laser;
  Rng baro_rng;
  double declination;
  std::int64_t start_ns;
  std::int64_t end_ns;
  std::int64_t now_ns;
  Ticker raw, imu, truth, laser_tick, baro;
  bool baro_fresh = false;
  float pressure_hpa = 0.0f, pressure_alt_m = 0.0f;
  SimStats stats;

  Impl(const SimConfig& c, std::shared_ptr<const World> w)
      : cfg(c),
        world(std::move(w)),
        flight(cfg, *world),
        gyro(cfg.gyro, cfg.seed),
        accel(cfg.accel, cfg.imu.rate_hz, cfg.seed),
        mag(cfg, cfg.seed),
        laser(cfg.laser, deg_to_rad(cfg.earth.declination_deg), cfg.seed),
        baro_rng(cfg.seed, Stream::Baro),
        declination(deg_to_rad(cfg.earth.declination_deg)),
        start_ns(cfg.start_ns),
        end_ns(cfg.start_ns + s_to_ns(flight.duration_s())),
        now_ns(cfg.start_ns - 1) {
    auto setup = [&](Ticker& t, double hz, double first_offset_periods) {
      t.start_ns = start_ns;
      t.enabled = hz > 0;
      t.period_ns = hz > 0 ? 1e9 / hz : 0.0;
      t.offset_ns = first_offset_periods * t.period_ns;
    };
    setup(raw, cfg.gyro.raw_rate_hz, 1.0);
    setup(imu, cfg.imu.rate_hz, 1.0);
    setup(truth, cfg.truth_rate_hz > 0 ? cfg.truth_rate_hz : cfg.imu.rate_hz, 0.0);
    setup(baro, cfg.imu.baro_rate_hz, 1.0);
    // The laser's sample clock runs clock_drift_ppm fast.
    setup(laser_tick, cfg.laser.enabled ? cfg.laser.rate_hz * (1.0 + cfg.laser.clock_drift_ppm * 1e-6) : 0.0, 0.0);
  }

  double secs(std::int64_t t_ns) const { return ns_to_s(t_ns - start_ns); }

  TruthState make_truth(std::int64_t t_ns, const FlightState& s) const {
    TruthState t;
    t.t_ns = t_ns;
    t.rate_rad_s = s.rate;
    t.rate_hz = rad_s_to_hz(s.rate);
    t.heading_rad = wrap_2pi(s.psi - declination);
    t.rate_command_hz = s.rate_command_hz;
    t.position_m = s.pos_enu;
    t.velocity_m_s = s.vel_enu;
    const Eigen::Matrix3d& R = s.R_nb;
    const double yaw_ned = std::atan2(R(1, 0), R(0, 0));
    t.pitch_rad = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
    t.roll_rad = std::atan2(R(2, 1), R(2, 2));
    t.yaw_rad = compass_to_enu(yaw_ned);
    t.throttle = s.throttle;
    t.airborne = s.airborne;
    return t;
  }

  ImuMeasurement make_imu(std::int64_t t_ns, const FlightState& s) {
    ImuMeasurement m;
    m.t_ns = t_ns;
    m.seq = static_cast<std::uint32_t>(imu.k);
    const double t = secs(t_ns);
    const double device_s = cfg.imu.boot_time_s + t * (1.0 + cfg.imu.clock_drift_ppm * 1e-6);
    m.time_usec = static_cast<std::uint64_t>(std::llround(device_s * 1e6));
    gyro.take(m.gyro_rad_s, m.gyro_clipping);
    m.gyro_range_rad_s = gyro.range_rad_s();
    m.accel_m_s2 = accel.measure(s, cfg.imu.offset_m);
    const MagModel::Delivery d = mag.deliver(t);
    m.mag_gauss = d.value;
    m.mag_sample_ns = d.measured_s >= 0 ? start_ns + s_to_ns(d.measured_s) : 0;
    m.mag_samples_lost = d.lost;
    m.fields_updated = kUpdatedAccel | kUpdatedGyro;
    if (d.fresh) {
      m.fields_updated |= kUpdatedMag;
      ++stats.mag_delivered;
    }
    if (baro_fresh) {
      m.fields_updated |= kUpdatedAbsPressure | kUpdatedPressureAlt | kUpdatedTemperature;
      baro_fresh = false;
    }
    m.abs_pressure_hpa = pressure_hpa;
    m.pressure_alt_m = pressure_alt_m;
    m.temperature_c = static_cast<float>(cfg.imu.temperature_c);
    if (m.gyro_clipping) ++stats.gyro_clipped;
    return m;
  }

  std::size_t run_until(std::int64_t limit, Sink& sink) {
    limit = std::min(limit, end_ns);
    std::size_t emitted = 0;
    for (;;) {
      // Sources in tie order: internal (raw gyro, magnetometer, barometer), truth, IMU, laser.
      const std::int64_t mag_ns = start_ns + s_to_ns(mag.next_sample_s());
      std::int64_t best = raw.next();
      int which = 0;
      const std::int64_t cand[5] = {mag_ns, baro.next(), truth.next(), imu.next(), laser_tick.next()};
      for (int i = 0; i < 5; ++i) {
        if (cand[i] < best) {
          best = cand[i];
          which = i + 1;
        }
      }
      if (best > limit) break;
      const FlightState s = flight.state_at(secs(best));
      switch (which) {
        case 0:
          gyro.raw_sample(s.t_s, s.omega_b);
          ++raw.k;
          break;
        case 1:
          mag.sample(s);
          ++stats.mag_samples;
          break;
        case 2: {
          const double p = isa_pressure_hpa(s.pos_enu.z()) + baro_rng.normal(cfg.imu.baro_noise_hpa);
          pressure_hpa = static_cast<float>(p);
          pressure_alt_m = static_cast<float>(isa_altitude_m(p));
          baro_fresh = true;
          ++baro.k;
          break;
        }
        case 3:
          sink.on_truth(make_truth(best, s));
          ++truth.k;
          ++stats.truth;
          ++emitted;
          break;
        case 4:
          sink.on_imu(make_imu(best, s));
          ++imu.k;
          ++stats.imu;
          ++emitted;
          break;
        default: {
          const LaserSample ls = laser.measure(laser_tick.k, best, s, *world);
          if (ls.quality == 0) ++stats.laser_no_return;
          sink.on_laser(ls);
          ++laser_tick.k;
          ++stats.laser;
          ++emitted;
          break;
        }
      }
    }
    now_ns = std::max(now_ns, limit);
    return emitted;
  }
};

Simulation::Simulation(const SimConfig& config, std::shared_ptr<const World> world) {
  if (!world) throw std::invalid_argument("Simulation needs a world");
  validate(config);
  impl_ = std::make_unique<Impl>(config, std::move(world));
}
Simulation::~Simulation() = default;

std::int64_t Simulation::start_ns() const { return impl_->start_ns; }
std::int64_t Simulation::end_ns() const { return impl_->end_ns; }
std::int64_t Simulation::now_ns() const { return impl_->now_ns; }
double Simulation::duration_s() const { return impl_->flight.duration_s(); }
std::size_t Simulation::run_until(std::int64_t t_ns, Sink& sink) { return impl_->run_until(t_ns, sink); }
const SimConfig& Simulation::config() const { return impl_->cfg; }
const World& Simulation::world() const { return *impl_->world; }
const SimStats& Simulation::stats() const { return impl_->stats; }
double Simulation::declination_rad() const { return impl_->declination; }

}  // namespace flydar::sim
