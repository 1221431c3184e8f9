// bench-rate-throughput: estimator updates per second on one core, both methods side by side.
// An "update" is one IMU sample added (gyro, accelerometer and, for 1 in 2, magnetometer
// measurement updates) plus the tick it completes (200 Hz IMU, 200 Hz tick). Medians of 7 runs.
// Timed with the thread's CPU clock, so other processes competing for the core (a shared CI or
// development machine) do not inflate the figures; the wall-clock figure is printed beside it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/isa.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "scenarios.hpp"

using namespace flydar::rate;

namespace {
double seconds_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Result {
  double update_ns, tick_ns, update_wall_ns;
};

Result measure(Method m, const std::vector<ImuInput>& samples, int repeats, bool ticks_alone) {
  std::vector<double> per_update, per_tick, per_update_wall;
  double sink = 0;
  for (int rep = 0; rep < repeats; ++rep) {
    RateEstimatorConfig c;
    c.method = m;
    auto est = make_estimator(c);
    TickDriver d(*est, 200.0);
    const double w0 = wall_now(), t0 = seconds_now();
    for (const auto& s : samples) d.add(s, [&](const RateOutput& o) { sink += o.rate_rad_s; });
    const double t1 = seconds_now(), w1 = wall_now();
    per_update.push_back((t1 - t0) * 1e9 / static_cast<double>(samples.size()));
    per_update_wall.push_back((w1 - w0) * 1e9 / static_cast<double>(samples.size()));
    if (!ticks_alone) {
      per_tick.push_back(0.0);
      continue;
    }
    // Ticks alone (extrapolation from the last sample), 1 ms apart.
    const std::int64_t base = samples.back().t_ns;
    const int n = 1'000'000;
    const double t2 = seconds_now();
    for (int k = 0; k < n; ++k) sink += est->tick(base + (k % 5) * 1'000'000).rate_rad_s;
    const double t3 = seconds_now();
    per_tick.push_back((t3 - t2) * 1e9 / n);
  }
  std::sort(per_update.begin(), per_update.end());
  std::sort(per_tick.begin(), per_tick.end());
  std::sort(per_update_wall.begin(), per_update_wall.end());
  if (sink == 42.0) std::printf(" ");  // keep the work observable
  const std::size_t mid = per_update.size() / 2;
  return {per_update[mid], per_tick[mid], per_update_wall[mid]};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench-rate-throughput: estimator updates per second on one core, both methods side by side"};
  std::string only;
  int repeats = 7;
  bool no_ticks = false;
  app.add_option("--method", only, "only this method (paper, own), e.g. under a profiler")->check(CLI::IsMember({"paper", "own"}));
  app.add_option("--repeats", repeats, "runs per method; the median is printed")->check(CLI::Range(1, 1000));
  app.add_flag("--no-tick-alone", no_ticks, "skip the ticks-alone measurement (profiling the updates)");
  CLI11_PARSE(app, argc, argv);

  bench::ScenarioOptions so;
  so.synthetic = true;  // the input does not matter for speed; keep it independent of the simulator
  const auto s = bench::make_scenario("rig", so);
  std::printf("## Throughput (one core, %zu IMU samples of the rig scenario, median of %d; estimators built for %s)\n\n",
              s.samples.size(), repeats, build_isa());
  std::printf("| method | ns per update (sample + tick), CPU | updates/s, CPU | ns per update, wall clock | ns per tick alone, CPU |"
              " ticks/s, CPU |\n|---|---|---|---|---|---|\n");
  Result r[2] = {};
  int i = 0;
  for (Method m : {Method::Paper, Method::Own}) {
    if (!only.empty() && only != to_string(m)) {
      ++i;
      continue;
    }
    r[i] = measure(m, s.samples, repeats, !no_ticks);
    std::printf("| %s | %.0f | %.2f M | %.0f | %.1f | %.1f M |\n", to_string(m), r[i].update_ns, 1e3 / r[i].update_ns,
                r[i].update_wall_ns, r[i].tick_ns, 1e3 / r[i].tick_ns);
    ++i;
  }
  if (only.empty()) std::printf("\nown / paper cost per update: %.1fx\n", r[1].update_ns / r[0].update_ns);
  return 0;
}
