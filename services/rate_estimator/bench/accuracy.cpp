// bench-rate-accuracy: both estimators on the rig, hover and survey scenarios, measured against
// truth and against the Cramér-Rao bound, plus a sweep of magnetometer rate and noise.
//
//   bench-rate-accuracy [--synthetic] [--seeds N] [--first-seed K] [--write DIR] [--no-sweep] [--transport-ms MS]
//                       [--link-latency-ms MS]
//
// The estimator is told how the simulator's gyro averages (own.gyro_sample_hz = its raw rate), as
// a user configures it for the autopilot, unless the --config YAML sets it.
//
// --write DIR leaves imu.csv, rate.csv (truth) and est_<method>.csv per scenario in DIR/<scenario>/
// for flydar-eval-rate (the figures).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/eval_rate/crb.hpp"
#include "flydar/eval_rate/metrics.hpp"
#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/io/estimate_csv.hpp"
#include "flydar/rate_estimator/io/imu_csv.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "scenarios.hpp"

using namespace flydar;
using namespace flydar::rate;

namespace {

struct Run {
  eval::EstimateSeries series;
  std::vector<RateOutput> outputs;
};

RateEstimatorConfig g_config;
bool g_gyro_sample_hz_configured = false;

// The variants measured: the paper's EKF, the project's estimator, and the project's estimator
// without the accelerometer (magnetometer + gyro only: the like-for-like comparison with the
// magnetometer's Cramér-Rao bound).
enum class Variant { Paper, Own, OwnMag };
const char* name_of(Variant v) { return v == Variant::Paper ? "paper" : v == Variant::Own ? "own" : "own, no accel"; }

Run run(Variant v, const bench::Scenario& s, bool keep_outputs) {
  RateEstimatorConfig c = g_config;
  c.method = v == Variant::Paper ? Method::Paper : Method::Own;
  if (v == Variant::OwnMag) c.own.use_centripetal = false;
  if (!g_gyro_sample_hz_configured) c.own.gyro_sample_hz = s.gyro_sample_hz;
  auto est = make_estimator(c);
  TickDriver d(*est, c.tick_hz);
  Run r;
  for (const auto& x : s.samples) {
    d.add(x, [&](const RateOutput& o) {
      r.series.t_s.push_back(ns_to_s(o.t_ns));
      r.series.rate_hz.push_back(rad_s_to_hz(o.rate_rad_s));
      r.series.heading_rad.push_back(o.heading_rad);
      r.series.tracking.push_back(o.state == State::Tracking);
      r.series.heading_valid.push_back(o.heading_valid);
      if (keep_outputs) r.outputs.push_back(o);
    });
  }
  return r;
}

// Scored: from 3 s after spin-up to spin-down (see metrics.hpp).
eval::MetricsConfig scored(const bench::Scenario& s) {
  eval::MetricsConfig c;
  std::tie(c.from_s, c.to_s) = s.truth.active_window();
  return c;
}

void write_files(const std::string& dir, const bench::Scenario& s, const Run& paper, const Run& own) {
  std::filesystem::create_directories(dir);
  std::ofstream imu(dir + "/imu.csv");
  io::write_imu_csv_header(imu);
  for (const auto& x : s.samples) io::write_imu_csv_row(imu, x);
  std::ofstream truth(dir + "/rate.csv");
  truth << "t_ns,rate_hz,heading_rad,rate_command_hz\n";
  const auto& t = s.truth.times();
  for (std::size_t i = 0; i < t.size(); ++i) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%lld,%.9f,%.9f,%.6f\n", static_cast<long long>(std::llround(t[i] * 1e9)),
                  s.truth.rates()[i], s.truth.heading_rad(t[i]), s.truth.command_hz(t[i]));
    truth << buf;
  }
  for (const auto* r : {&paper, &own}) {
    std::ofstream f(dir + "/est_" + (r == &paper ? "paper" : "own") + ".csv");
    io::write_estimate_header(f);
    for (const auto& o : r->outputs) io::write_estimate_row(f, o);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench-rate-accuracy: rate estimators against truth and the Cramér-Rao bound"};
  bool synthetic = false, no_sweep = false;
  int seeds = 1;
  std::string write_dir;
  app.add_flag("--synthetic", synthetic, "synthetic look-alikes instead of the simulator");
  app.add_option("--seeds", seeds, "runs per scenario (different seeds); medians are printed")->capture_default_str();
  int first_seed = 1;
  app.add_option("--first-seed", first_seed, "seeds first-seed .. first-seed + seeds - 1; the sweep runs on first-seed")->capture_default_str();
  app.add_option("--write", write_dir, "write the inputs, truth and estimates for flydar-eval-rate here");
  app.add_flag("--no-sweep", no_sweep, "skip the magnetometer rate/noise sweep");
  std::string config_path, only;
  app.add_option("--config", config_path, "rate estimator YAML (as flydar-rate-estimator --config)");
  app.add_option("--scenario", only, "only this scenario (rig, hover, survey)");
  double transport_ms = 1.0;
  app.add_option("--transport-ms", transport_ms, "simulator: autopilot -> gateway latency, stays in the stamps")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  double jitter_ms = 0.0;
  app.add_option("--transport-jitter-ms", jitter_ms,
                 "simulator: mean exponential queueing delay added to each arrival on top of --transport-ms "
                 "(the gateway's clock mapping then has to find the least-delayed arrivals, as live)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  double link_ms = 0.0;
  app.add_option("--link-latency-ms", link_ms,
                 "the gateway's configured link latency (clock.min_latency_s), subtracted from arrivals")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  std::vector<std::string> ideal;
  app.add_option("--sim-without", ideal,
                 "simulator: leave out disturbances (tilt, motor-field, rate-noise), to see what sets the CRB ratio")
      ->check(CLI::IsMember({"tilt", "motor-field", "rate-noise"}));
  CLI11_PARSE(app, argc, argv);
  auto without = [&](const char* what) { return std::find(ideal.begin(), ideal.end(), what) != ideal.end(); };
  if (!config_path.empty()) {
    ConfigMap map = ConfigMap::load_file(config_path);
    load(map, g_config);
    map.finish();
    g_gyro_sample_hz_configured = ConfigMap::load_file(config_path).section("own").has("gyro_sample_hz");
  }
  synthetic = synthetic || !bench::have_simulator();

  // NaN (never tracked) counts as the worst value.
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end(), [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
    return v.empty() ? std::nan("") : v[v.size() / 2];
  };

  std::printf("## Accuracy (%s, %d seed%s; medians over seeds; transport %.1f ms",
              synthetic ? "synthetic look-alikes" : "simulator", seeds, seeds > 1 ? "s" : "", transport_ms);
  if (jitter_ms > 0) std::printf(" + exponential jitter, mean %.2f ms", jitter_ms);
  std::printf(")\n\n");
  if (link_ms > 0) std::printf("(gateway configured with a %.2f ms link latency)\n\n", link_ms);
  std::printf("| scenario | method | RMS rate error (Hz) | max (Hz) | steady RMS (Hz) | steady std (Hz) | CRB 1 s (Hz) |"
              " std / CRB | settling to 1%% (s) | heading RMS (deg) | heading mean (deg) | tracking |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string name : {"rig", "hover", "survey"}) {
    if (!only.empty() && name != only) continue;
    std::map<Variant, std::vector<eval::Metrics>> all;
    double crb1 = 0, crb2 = 0;
    for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
      bench::ScenarioOptions so;
      so.seed = static_cast<std::uint64_t>(seed);
      so.synthetic = synthetic;
      so.transport_s = transport_ms * 1e-3;
      so.transport_jitter_s = jitter_ms * 1e-3;
      so.link_latency_s = link_ms * 1e-3;
      so.no_tilt = without("tilt");
      so.no_motor_field = without("motor-field");
      so.no_rate_noise = without("rate-noise");
      bench::Scenario s;
      try {
        s = bench::make_scenario(name, so);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s seed %d skipped: %s\n", name.c_str(), seed, e.what());
        continue;
      }
      crb1 = eval::crb_frequency_std_hz(s.mag_amplitude_g, s.mag_noise_g, s.mag_hz, 1.0, 1);
      crb2 = eval::crb_frequency_std_hz(s.mag_amplitude_g, s.mag_noise_g, s.mag_hz, 1.0, 2);
      const bool keep = !write_dir.empty() && seed == first_seed;
      const Run paper = run(Variant::Paper, s, keep);
      const Run own = run(Variant::Own, s, keep);
      all[Variant::Paper].push_back(eval::compute_metrics(paper.series, s.truth, scored(s)));
      all[Variant::Own].push_back(eval::compute_metrics(own.series, s.truth, scored(s)));
      all[Variant::OwnMag].push_back(eval::compute_metrics(run(Variant::OwnMag, s, false).series, s.truth, scored(s)));
      if (keep) write_files(write_dir + "/" + name, s, paper, own);
    }
    for (Variant m : {Variant::Paper, Variant::Own, Variant::OwnMag}) {
      const auto& v = all[m];
      auto med = [&](auto f) {
        std::vector<double> x;
        for (const auto& e : v) x.push_back(f(e));
        return median(x);
      };
      const double bound = m == Variant::Paper ? crb1 : crb2;
      const double std_hz = med([](const eval::Metrics& e) { return e.steady_std_hz; });
      std::printf("| %s | %s | %.4f | %.3f | %.4f | %.4f | %.5f | %.2f | %.3f | %.2f | %.2f | %.1f%% |\n", name.c_str(),
                  name_of(m), med([](const eval::Metrics& e) { return e.rms_rate_hz; }),
                  med([](const eval::Metrics& e) { return e.max_abs_rate_hz; }),
                  med([](const eval::Metrics& e) { return e.steady_rms_hz; }), std_hz, bound, std_hz / bound,
                  med([](const eval::Metrics& e) { return e.settling_median_s; }),
                  med([](const eval::Metrics& e) { return e.heading_rms_deg; }),
                  med([](const eval::Metrics& e) { return e.heading_bias_deg; }),
                  100 * med([](const eval::Metrics& e) { return e.tracking_fraction; }));
    }
  }
  std::printf("\nScored from 3 s after the spin-up command until the spin-down command; first lock ~1 s after spin-up.\n");
  std::printf("\nCRB: frequency bound for a 1 s window at the magnetometer's rate, noise and horizontal amplitude;"
              " one axis for paper (it measures m_x), two for own. It bounds magnetometer-only estimators: own also"
              " measures the rate with the accelerometer, so its ratio can fall below 1; 'own, no accel' is the"
              " like-for-like row.\n");

  if (no_sweep) return 0;
  std::printf("\n## Magnetometer rate and noise sweep (rig, seed %d)\n\n", first_seed);
  std::printf("Each cell: RMS rate error in Hz (fraction of the scored time spent tracking). NaN: never tracked.\n\n");
  std::printf("| mag rate (Hz) | noise (mG) | paper | own | own, no accel | own heading RMS (deg) | own steady std (Hz) |"
              " own, no accel steady std (Hz) | CRB 1 s, 2 axes (Hz) |\n|---|---|---|---|---|---|---|---|---|\n");
  for (double hz : {50.0, 100.0, 150.0}) {
    for (double k : {1.0, 3.0, 10.0, 30.0, 100.0}) {
      bench::ScenarioOptions so;
      so.seed = static_cast<std::uint64_t>(first_seed);
      so.mag_hz = hz;
      so.noise_scale = k;
      so.synthetic = synthetic;
      so.transport_s = transport_ms * 1e-3;
      so.transport_jitter_s = jitter_ms * 1e-3;
      so.link_latency_s = link_ms * 1e-3;
      const auto s = bench::make_scenario("rig", so);
      const auto mp = eval::compute_metrics(run(Variant::Paper, s, false).series, s.truth, scored(s));
      const auto mo = eval::compute_metrics(run(Variant::Own, s, false).series, s.truth, scored(s));
      const auto mm = eval::compute_metrics(run(Variant::OwnMag, s, false).series, s.truth, scored(s));
      auto cell = [](const eval::Metrics& m) {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%.4f (%.0f%%)", m.rms_rate_hz, 100 * m.tracking_fraction);
        return std::string(buf);
      };
      std::printf("| %.0f | %.1f | %s | %s | %s | %.2f | %.4f | %.4f | %.5f |\n", hz, s.mag_noise_g * 1e3, cell(mp).c_str(),
                  cell(mo).c_str(), cell(mm).c_str(), mo.heading_rms_deg, mo.steady_std_hz, mm.steady_std_hz,
                  eval::crb_frequency_std_hz(s.mag_amplitude_g, s.mag_noise_g, s.mag_hz, 1.0, 2));
    }
  }
  return 0;
}
