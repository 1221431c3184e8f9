#include "flydar/eval_scan/sim_rate.hpp"

namespace flydar::eval_scan {

rate::RateEstimatorConfig estimator_config_for(const sim::SimConfig& sim, rate::Method method, double tick_hz) {
  rate::RateEstimatorConfig c;
  c.method = method;
  c.tick_hz = tick_hz;
  c.own.gyro_sample_hz = sim.gyro.raw_rate_hz;
  return c;
}

rate::RateOutput ideal_rate_output(std::int64_t t_ns, double rate_rad_s, double heading_rad) {
  rate::RateOutput o;
  o.t_ns = t_ns;
  o.state = rate::State::Tracking;
  o.heading_valid = true;
  o.rate_rad_s = rate_rad_s;
  o.heading_rad = heading_rad;
  return o;
}

}  // namespace flydar::eval_scan
