// Quick tuning harness on synthetic signals (temporary: replaced by the simulator benchmark).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/eval_rate/crb.hpp"
#include "flydar/eval_rate/metrics.hpp"
#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "synthetic.hpp"

using namespace flydar;
using namespace flydar::rate;

int main(int argc, char** argv) {
  testing::SyntheticConfig sc;
  sc.duration_s = 90;
  sc.command.clear();
  for (int i = 0; i < 15; ++i) sc.command.push_back({i * 6.0, 3.0 + i * (8.0 / 14.0)});
  if (const char* e = std::getenv("CONST")) {
    sc.command = {{0.0, std::atof(e)}};
    if (const char* e2 = std::getenv("CONST2")) sc.command.push_back({45.0, std::atof(e2)});
  }
  if (argc > 1) sc.imu_hz = std::atof(argv[1]);
  if (argc > 2) sc.mag_hz = std::atof(argv[2]);
  if (argc > 3) sc.mag_noise_g = std::atof(argv[3]);
  // As the simulator's defaults (tools/sim): commensurate 200/100 Hz, 0.5 ms latency, jitter.
  if (std::getenv("SIMLIKE")) {
    sc.imu_hz = 200; sc.mag_hz = 100; sc.mag_clock_ppm = 0; sc.mag_latency_s = 5e-4; sc.mag_jitter_s = 1e-4;
    sc.mag_noise_g = 0.002; sc.field_h_g = 0.399; sc.tau_s = 0.4; sc.gyro_noise_rad_s = 0.0025;
  }
  auto run = testing::generate(sc);
  std::vector<double> tt, tr, th, tc;
  for (std::size_t i = 0; i < run.truth.t_s.size(); i += 10) {
    tt.push_back(run.truth.t_s[i]);
    tr.push_back(rad_s_to_hz(run.truth.rate_rad_s[i]));
    th.push_back(run.truth.heading_rad[i]);
    double cmd = sc.command.front().rate_hz;
    for (auto& s : sc.command)
      if (tt.back() >= s.t_s) cmd = s.rate_hz;
    tc.push_back(cmd);
  }
  eval::TruthSeries truth(tt, tr, th, tc);
  FILE* dump = std::getenv("DUMP") ? std::fopen(std::getenv("DUMP"), "w") : nullptr;
  for (Method m : {Method::Paper, Method::Own}) {
    RateEstimatorConfig c;
    c.method = m;
    auto env = [](const char* n, double& v) { if (const char* e = std::getenv(n)) v = std::atof(e); };
    env("TW", c.own.target_walk);
    env("TWM", c.own.target_walk_manoeuvre);
    env("TAU", c.own.rate_time_constant_s);
    env("MLSD", c.own.mag_latency_sd_s);
    env("TWALK", c.own.timing_walk);
    env("JIT", c.own.timing.jitter_s);
    double uc = 1; env("UC", uc); c.own.use_centripetal = uc != 0;
    env("MNIS", c.own.manoeuvre_nis);
    env("HOLD", c.own.manoeuvre_hold_s);
    env("QB", c.paper.q_bias);
    env("QY", c.paper.q_y);
    env("PR", c.paper.r);
    auto est = make_estimator(c);
    TickDriver d(*est, c.tick_hz);
    eval::EstimateSeries es;
    double man = 0, nis = 0, locked = 0; int cnt = 0;
    for (const auto& s : run.samples) {
      if (m == Method::Own) {
        auto* q = static_cast<QuadratureTracker*>(est.get());
        man += q->manoeuvring(); nis += q->nis_mean(); locked += q->timing().locked(); ++cnt;
      }
      d.add(s, [&](const RateOutput& o) {
        es.t_s.push_back(ns_to_s(o.t_ns));
        es.rate_hz.push_back(rad_s_to_hz(o.rate_rad_s));
        es.heading_rad.push_back(o.heading_rad);
        es.tracking.push_back(o.state == State::Tracking);
        es.heading_valid.push_back(o.heading_valid);
        if (dump) std::fprintf(dump, "%s,%.6f,%.6f,%.6f,%d,%d\n", to_string(m), ns_to_s(o.t_ns), rad_s_to_hz(o.rate_rad_s),
                               truth.rate_hz(ns_to_s(o.t_ns)), o.gyro_saturated, m == Method::Own ? int(static_cast<QuadratureTracker*>(est.get())->manoeuvring()) : 0);
        if (dump && m == Method::Own) { auto* q = static_cast<QuadratureTracker*>(est.get());
          std::fprintf(dump, "dbg,%.4f,%.6f,%.6f,%.4f,%d,%.5f,%.5f\n", ns_to_s(o.t_ns), q->state(4), std::sqrt(q->covariance(4,4)), q->state(5), int(o.state), q->state(3), wrap_pi(o.heading_rad - truth.heading_rad(ns_to_s(o.t_ns)))); }
      });
    }
    auto r = eval::compute_metrics(es, truth);
    std::printf("%-6s rms %.5f Hz  max %.4f  steady rms %.5f std %.5f bias %.5f (%zu)  heading %.3f deg (bias %.3f)  settle %.3f s lock %.2f trk %.3f\n",
                to_string(m), r.rms_rate_hz, r.max_abs_rate_hz, r.steady_rms_hz, r.steady_std_hz, r.steady_bias_hz,
                r.steady_ticks, r.heading_rms_deg, r.heading_bias_deg, r.settling_median_s, r.first_lock_s,
                r.tracking_fraction);
    if (m == Method::Own) {
      auto* q = static_cast<QuadratureTracker*>(est.get());
      std::printf("   manoeuvre %.3f nis %.2f timing locked %.3f restarts %llu period %.6f phase noise %.4f\n", man / cnt, nis / cnt,
                  locked / cnt, static_cast<unsigned long long>(q->timing().restarts()), q->timing().period_s(), q->phase_noise_rad());
    }
    for (auto& [k, v] : est->events()) std::printf("   event %s %llu\n", k.c_str(), static_cast<unsigned long long>(v));
  }
  std::printf("CRB 1 s: one axis %.5f Hz, two %.5f Hz\n",
              eval::crb_frequency_std_hz(sc.field_h_g, sc.mag_noise_g, sc.mag_hz, 1.0, 1),
              eval::crb_frequency_std_hz(sc.field_h_g, sc.mag_noise_g, sc.mag_hz, 1.0, 2));
}
