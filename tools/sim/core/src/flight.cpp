#include "flight.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "flydar/common/frames.hpp"

namespace flydar::sim {
namespace {

constexpr double kGravity = 9.80665;

// Quintic smootherstep on [0, 1] with its first and second derivatives (zero at both ends).
void smootherstep(double u, double& s, double& ds, double& dds) {
  if (u <= 0.0 || u >= 1.0) {
    s = u <= 0.0 ? 0.0 : 1.0;
    ds = dds = 0.0;
    return;
  }
  s = u * u * u * (u * (6 * u - 15) + 10);
  ds = 30 * u * u * (u - 1) * (u - 1);
  dds = 60 * u * (2 * u * u - 3 * u + 1);
}

Eigen::Matrix3d rot_z(double psi) {
  const double c = std::cos(psi), s = std::sin(psi);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, v / a).toRotationMatrix();
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

}  // namespace

FlightModel::FlightModel(const SimConfig& config, const World& world)
    : cfg_(config), rng_(config.seed, Stream::Flight) {
  const FlightConfig& f = cfg_.flight;
  if (!f.rate_csv.empty()) rate_profile_ = RateProfile::load_csv(f.rate_csv);
  if (!f.path_csv.empty()) {
    path_ = PathProfile::load_csv(f.path_csv);
  } else if (cfg_.scenario == Scenario::Survey) {
    if (!world.survey_path()) {
      throw std::invalid_argument("survey needs a path: world '" + world.name() +
                                  "' has no <name>_path.csv beside its YAML; give flight.path_csv (--path)");
    }
    path_ = *world.survey_path();
  }
  if (cfg_.scenario == Scenario::Custom && !rate_profile_) {
    throw std::invalid_argument("scenario custom needs a rate profile (flight.rate_csv, --rate-profile)");
  }
  tau_s_ = f.rate_time_constant_s;

  // Timeline.
  switch (cfg_.scenario) {
    case Scenario::Rig: {
      const RigConfig& r = cfg_.rig;
      duration_s_ = r.settle_s + r.steps * r.step_s + r.spindown_s;
      break;
    }
    case Scenario::Hover:
    case Scenario::Survey: {
      liftoff_s_ = f.idle_s + f.spinup_s;
      hover_start_s_ = liftoff_s_ + f.climb_s;
      const double at_altitude = cfg_.scenario == Scenario::Hover ? f.hover_s : path_->duration_s();
      descent_start_s_ = hover_start_s_ + at_altitude;
      landing_s_ = descent_start_s_ + f.descent_s;
      duration_s_ = landing_s_ + f.spindown_s;
      if (path_ && cfg_.scenario == Scenario::Survey) path_offset_s_ = hover_start_s_ - path_->start_s();
      break;
    }
    case Scenario::Custom:
      duration_s_ = std::max(rate_profile_->end_s(), path_ ? path_->end_s() : 0.0);
      break;
  }
  if (cfg_.duration_s > 0) duration_s_ = cfg_.duration_s;
  if (!(duration_s_ > 0)) throw std::invalid_argument("the flight has no duration: set duration_s (--duration)");

  // Start point.
  if (std::isfinite(f.start_x_m) && std::isfinite(f.start_y_m)) {
    start_xy_ = {f.start_x_m, f.start_y_m};
  } else if (path_) {
    start_xy_ = path_->position(path_->start_s());
  } else if (world.survey_path()) {
    start_xy_ = world.survey_path()->position(world.survey_path()->start_s());
  } else {
    world.centre(start_xy_.x(), start_xy_.y());
  }

  // Noise processes (drawn in a fixed order from the flight stream).
  rate_noise_ = SmoothNoise(f.rate_noise_rms_hz, f.rate_noise_time_s, rng_);
  drift_x_ = SmoothNoise(f.drift_rms_m, f.drift_time_s, rng_);
  drift_y_ = SmoothNoise(f.drift_rms_m, f.drift_time_s, rng_);
  const double tilt_rms = deg_to_rad(f.tilt_rms_deg);
  tilt_n_ = SmoothNoise(tilt_rms, f.tilt_time_s, rng_);
  tilt_e_ = SmoothNoise(tilt_rms, f.tilt_time_s, rng_);
  const double heading0_mag =
      std::isfinite(f.initial_heading_deg) ? deg_to_rad(f.initial_heading_deg) : rng_.uniform(0.0, kTwoPi);
  psi0_ = heading0_mag + deg_to_rad(cfg_.earth.declination_deg);
  w0_ = w1_ = hz_to_rad_s(command_hz(0.0));
  if (cfg_.scenario != Scenario::Custom && cfg_.scenario != Scenario::Rig) w0_ = w1_ = 0.0;
  t0_ = 0.0;
  slow0_ = slow_at(0.0);
  step();  // fills w1_ and slow1_ for [0, kStepS]

  check_positions(world);
}

double FlightModel::command_hz(double t) const {
  if (rate_profile_) return rate_profile_->at(t);
  const FlightConfig& f = cfg_.flight;
  switch (cfg_.scenario) {
    case Scenario::Rig: {
      const RigConfig& r = cfg_.rig;
      if (t < r.settle_s) return 0.0;
      const int k = static_cast<int>(std::floor((t - r.settle_s) / r.step_s));
      if (k >= r.steps) return 0.0;
      return r.steps == 1 ? r.first_hz : r.first_hz + k * (r.last_hz - r.first_hz) / (r.steps - 1);
    }
    case Scenario::Hover:
    case Scenario::Survey:
      if (t < f.idle_s || t >= landing_s_) return 0.0;
      if (t < hover_start_s_) return f.hover_rate_hz + f.climb_rate_delta_hz;
      if (t >= descent_start_s_) return f.hover_rate_hz - f.climb_rate_delta_hz;
      return f.hover_rate_hz + rate_noise_.value(t);
    case Scenario::Custom:
      return 0.0;
  }
  return 0.0;
}

double FlightModel::envelope(double t) const {
  if (cfg_.scenario == Scenario::Rig || cfg_.scenario == Scenario::Custom) return 1.0;
  double s, ds, dds;
  if (t < descent_start_s_) {
    smootherstep((t - liftoff_s_) / cfg_.flight.climb_s, s, ds, dds);
  } else {
    smootherstep(1.0 - (t - descent_start_s_) / cfg_.flight.descent_s, s, ds, dds);
  }
  return s;
}

void FlightModel::translation(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a,
                              bool& airborne) const {
  const FlightConfig& f = cfg_.flight;
  p = Eigen::Vector3d(start_xy_.x(), start_xy_.y(), 0.0);
  v.setZero();
  a.setZero();
  airborne = false;
  switch (cfg_.scenario) {
    case Scenario::Rig:
      p.z() = cfg_.rig.height_m;
      return;
    case Scenario::Custom: {
      p.z() = std::max(f.altitude_m, f.ground_height_m);
      airborne = f.altitude_m > f.ground_height_m;
      if (path_) {
        Eigen::Vector2d pp, vv, aa;
        path_->at(t, pp, vv, aa);
        p.head<2>() = pp;
        v.head<2>() = vv;
        a.head<2>() = aa;
      }
      return;
    }
    case Scenario::Hover:
    case Scenario::Survey:
      break;
  }
  // Vertical profile: smootherstep climb and descent between ground height and altitude.
  double s, ds, dds, u_rate;
  if (t < descent_start_s_) {
    u_rate = 1.0 / f.climb_s;
    smootherstep((t - liftoff_s_) * u_rate, s, ds, dds);
  } else {
    u_rate = -1.0 / f.descent_s;
    smootherstep(1.0 + (t - descent_start_s_) * u_rate, s, ds, dds);
  }
  const double dz = f.altitude_m - f.ground_height_m;
  p.z() = f.ground_height_m + dz * s;
  v.z() = dz * ds * u_rate;
  a.z() = dz * dds * u_rate * u_rate;
  airborne = t > liftoff_s_ && t < landing_s_;

  if (cfg_.scenario == Scenario::Survey) {
    Eigen::Vector2d pp, vv, aa;
    path_->at(t - path_offset_s_, pp, vv, aa);
    p.head<2>() = pp;
    v.head<2>() = vv;
    a.head<2>() = aa;
  } else {
    // Hover drift, faded in and out with the altitude envelope (product rule for v and a).
    const double e = s, de = ds * u_rate, dde = dds * u_rate * u_rate;
    const SmoothNoise* d[2] = {&drift_x_, &drift_y_};
    for (int k = 0; k < 2; ++k) {
      const double n = d[k]->value(t), dn = d[k]->rate(t), ddn = d[k]->accel(t);
      p[k] += e * n;
      v[k] = de * n + e * dn;
      a[k] = dde * n + 2 * de * dn + e * ddn;
    }
  }
}

void FlightModel::step() {
  const double h = kStepS;
  const double c = hz_to_rad_s(command_hz(t0_ + 0.5 * h));
  w1_ = c + (w0_ - c) * std::exp(-h / tau_s_);
  slow1_ = slow_at(t0_ + h);
}

FlightModel::Slow FlightModel::slow_at(double t) const {
  Slow s;
  bool air = false;
  translation(t, s.p, s.v, s.a, air);
  s.command_hz = command_hz(t);
  // Tilt: wobble (faded with the envelope) plus the tilt that the horizontal acceleration needs.
  const double e = envelope(t);
  auto tilt_of_accel = [&](double tt) {
    Eigen::Vector3d p, v, a;
    bool airborne;
    translation(tt, p, v, a, airborne);
    const Eigen::Vector3d a_ned = enu_to_ned(a);
    return Eigen::Vector3d(a_ned.y() / kGravity, -a_ned.x() / kGravity, 0.0);
  };
  const double hd = 0.005;
  const Eigen::Vector3d ta_p = tilt_of_accel(t + hd), ta_m = tilt_of_accel(t - hd);
  const Eigen::Vector3d a_ned = enu_to_ned(s.a);
  const Eigen::Vector3d ta(a_ned.y() / kGravity, -a_ned.x() / kGravity, 0.0);
  s.theta = ta + e * Eigen::Vector3d(tilt_n_.value(t), tilt_e_.value(t), 0.0);
  s.theta_dot = (ta_p - ta_m) / (2 * hd) + e * Eigen::Vector3d(tilt_n_.rate(t), tilt_e_.rate(t), 0.0);
  s.theta_ddot = (ta_p - 2 * ta + ta_m) / (hd * hd) + e * Eigen::Vector3d(tilt_n_.accel(t), tilt_e_.accel(t), 0.0);
  return s;
}

FlightState FlightModel::state_at(double t) {
  const double h = kStepS;
  while (t > t0_ + h) {
    psi0_ += 0.5 * h * (w0_ + w1_);
    w0_ = w1_;
    slow0_ = slow1_;
    t0_ += h;
    step();
  }
  const double tau = std::max(0.0, t - t0_);
  const double f = tau / h;
  FlightState st;
  st.t_s = t;
  st.rate_dot = (w1_ - w0_) / h;
  st.rate = w0_ + st.rate_dot * tau;
  st.psi = psi0_ + w0_ * tau + 0.5 * st.rate_dot * tau * tau;
  st.rate_command_hz = slow0_.command_hz + f * (slow1_.command_hz - slow0_.command_hz);
  const double rate_hz = rad_s_to_hz(st.rate);
  const double r = rate_hz / cfg_.flight.full_throttle_rate_hz;
  st.throttle = std::clamp(r * r, 0.0, 1.0);
  auto lerp = [f](const Eigen::Vector3d& a, const Eigen::Vector3d& b) -> Eigen::Vector3d { return a + f * (b - a); };
  st.pos_enu = lerp(slow0_.p, slow1_.p);
  st.vel_enu = lerp(slow0_.v, slow1_.v);
  st.acc_enu = lerp(slow0_.a, slow1_.a);
  st.airborne = (cfg_.scenario == Scenario::Hover || cfg_.scenario == Scenario::Survey)
                    ? (t > liftoff_s_ && t < landing_s_)
                    : (cfg_.scenario == Scenario::Custom && cfg_.flight.altitude_m > cfg_.flight.ground_height_m);
  const Eigen::Vector3d theta = lerp(slow0_.theta, slow1_.theta);
  const Eigen::Vector3d theta_dot = lerp(slow0_.theta_dot, slow1_.theta_dot);
  const Eigen::Vector3d theta_ddot = lerp(slow0_.theta_ddot, slow1_.theta_ddot);

  const Eigen::Matrix3d Rt = exp_so3(theta);
  const Eigen::Matrix3d Rz = rot_z(st.psi);
  st.R_nb = Rt * Rz;
  const Eigen::Vector3d ez(0, 0, 1);
  const Eigen::Vector3d tilt_w = Rt.transpose() * (theta_dot + 0.5 * theta.cross(theta_dot));
  st.omega_b = Rz.transpose() * tilt_w + st.rate * ez;
  st.omega_dot_b = Rz.transpose() * theta_ddot - st.rate * ez.cross(Rz.transpose() * theta_dot) + st.rate_dot * ez;
  return st;
}

void FlightModel::check_positions(const World& world) const {
  const OccupancyMap& map = world.map();
  const double need = cfg_.flight.path_clearance_m;
  for (double t = 0.0; t <= duration_s_; t += 0.05) {
    Eigen::Vector3d p, v, a;
    bool air;
    translation(t, p, v, a, air);
    const std::string where = "at t = " + fmt(t) + " s, (" + fmt(p.x()) + ", " + fmt(p.y()) + ") m";
    const auto cell = map.cell_of(p.x(), p.y());
    if (!cell || map.at(cell->col, cell->row) < 0 || world.occupied(cell->col, cell->row)) {
      throw std::invalid_argument("the flight leaves the world's known free space " + where);
    }
    const double clear = world.clearance_m(p.x(), p.y(), need);
    if (clear < need) {
      throw std::invalid_argument("the flight comes within " + fmt(clear) + " m of a wall " + where +
                                  " (flight.path_clearance_m = " + fmt(need) + ")");
    }
    const double speed = v.norm();
    if (speed > cfg_.flight.max_speed_m_s + 1e-9) {
      throw std::invalid_argument("the flight moves at " + fmt(speed) + " m/s " + where +
                                  " (flight.max_speed_m_s = " + fmt(cfg_.flight.max_speed_m_s) + ")");
    }
  }
}

}  // namespace flydar::sim
