// bench-slam-flight: the SLAM core on simulated Flydar `survey` flights, against the simulator's truth.
//
//   bench-slam-flight [--worlds lab,office] [--rates estimator,truth] [--seed N] [--config slam.yaml] [--out DIR]
//
// Each (world, rate source) runs in its own child process (so its peak RSS is its own): the
// simulator -> rate estimator core (or ideal truth ticks) -> scan assembler core -> SLAM core, in
// process and deterministic (flight.hpp). Prints one Markdown row per run: scans, ATE RMS and max
// (SE(2)-aligned, truth at each pose's stamp), scans per CPU-second of the SLAM core alone and as a
// multiple of the 5.8 Hz scan rate, CPU of the whole run, peak RSS of the child. With --out: a PNG of
// each map with the SLAM trajectory and the aligned truth, and the TUM trajectories.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "flydar/common/cli.hpp"
#include "flydar/slam/config.hpp"
#include "flydar/slam/tum.hpp"
#include "flydar/slam_sim/flight.hpp"

namespace flydar::slam_sim {
namespace {

constexpr double kScanRateHz = 5.8;  // the paper's hover rate (one scan per revolution)
constexpr double kAteGoalM = 0.05;   // issue 6

// What a child reports (plain values through a pipe).
struct Row {
  double sim_s = 0, ate_rms_m = 0, ate_max_m = 0, ate_mid_rms_m = 0, ate_mid_max_m = 0, slam_cpu_s = 0, total_cpu_s = 0;
  std::uint64_t scans = 0, accepted = 0, matched = 0, loops = 0, nodes = 0, submaps = 0;
  std::uint64_t slam_memory_bytes = 0;
};

Row run_child(const FlightOptions& o, const slam::SlamConfig& config, const std::string& out_dir) {
  const FlightResult r = run_flight(o, config);
  Row row;
  row.sim_s = r.info.sim_seconds;
  row.ate_rms_m = r.ate.rms_m;
  row.ate_max_m = r.ate.max_m;
  row.ate_mid_rms_m = r.ate_mid.rms_m;
  row.ate_mid_max_m = r.ate_mid.max_m;
  row.slam_cpu_s = r.slam_cpu_s;
  row.total_cpu_s = r.total_cpu_s;
  row.scans = r.scans;
  row.accepted = r.counters.scans_accepted;
  row.matched = r.ate.matched;
  row.loops = r.counters.loop_closures;
  row.nodes = r.counters.nodes;
  row.submaps = r.counters.submaps;
  row.slam_memory_bytes = r.slam_memory_bytes;
  if (!out_dir.empty()) {
    const std::string stem = out_dir + "/" + o.world + "-" + rate_source_name(o.rate);
    char title[160];
    std::snprintf(title, sizeof title, "%s, rate %s: ATE %.3f m",
                  o.world.c_str(), rate_source_name(o.rate), r.ate.rms_m);
    write_flight_png(r, stem + ".png", title);
    slam::write_tum(stem + ".tum", r.trajectory);
    slam::write_tum(stem + "-truth.tum", r.truth);
  }
  for (const auto& [reason, n] : r.counters.rejected)
    std::fprintf(stderr, "%s/%s: %llu scans rejected: %s\n", o.world.c_str(), rate_source_name(o.rate),
                 static_cast<unsigned long long>(n), reason.c_str());
  return row;
}

// Forks, runs one flight in the child, returns its row and peak RSS (MB); nullopt if it failed.
std::optional<std::pair<Row, double>> run_forked(const FlightOptions& o, const slam::SlamConfig& config,
                                                 const std::string& out_dir) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    int rc = 0;
    try {
      const Row row = run_child(o, config, out_dir);
      if (::write(fds[1], &row, sizeof row) != static_cast<ssize_t>(sizeof row)) rc = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench-slam-flight: %s: %s\n", o.world.c_str(), e.what());
      rc = 1;
    }
    std::_Exit(rc);
  }
  ::close(fds[1]);
  Row row;
  const ssize_t got = ::read(fds[0], &row, sizeof row);
  ::close(fds[0]);
  int status = 0;
  struct rusage ru {};
  ::wait4(pid, &status, 0, &ru);
  if (got != static_cast<ssize_t>(sizeof row) || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return std::make_pair(row, static_cast<double>(ru.ru_maxrss) / 1024.0);
}

}  // namespace
}  // namespace flydar::slam_sim

int main(int argc, char** argv) {
  using namespace flydar::slam_sim;
  return flydar::cli::guarded_main("bench-slam-flight", [&] {
    CLI::App app{"bench-slam-flight: SLAM on simulated survey flights against the simulator's truth"};
    std::string worlds = "lab,office", rates = "estimator,truth", out_dir;
    std::string config_path = std::string(FLYDAR_SOURCE_DIR) + "/services/slam/config/slam.yaml";
    std::uint64_t seed = 1;
    double duration_s = 0.0;
    app.add_option("--worlds", worlds, "comma-separated worlds (lab, office, or map_server YAML files)")->capture_default_str();
    app.add_option("--rates", rates, "rate sources: estimator (the rate estimator core), truth (ideal ticks)")
        ->capture_default_str();
    app.add_option("--seed", seed, "simulator seed")->capture_default_str();
    app.add_option("--duration", duration_s, "seconds of flight (0: the whole survey)")->capture_default_str();
    app.add_option("--config", config_path, "SLAM configuration YAML")->capture_default_str();
    app.add_option("--out", out_dir, "folder for map PNGs and TUM trajectories");
    if (auto rc = flydar::cli::parse(app, argc, argv)) return *rc;
    const flydar::slam::SlamConfig config = flydar::slam::load_slam_config_file(config_path);
    std::vector<RateSource> sources;
    for (const auto& r : split_commas(rates)) {
      if (r == "estimator") sources.push_back(RateSource::Estimator);
      else if (r == "truth") sources.push_back(RateSource::Truth);
      else throw flydar::cli::UsageError("--rates: unknown source '" + r + "' (estimator, truth)");
    }
    for (const auto& world : split_commas(worlds)) flydar::sim::World::load(world);  // a bad name: exit 2 before any run
    if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
    std::printf("SLAM on simulated survey flights (seed %llu, config %s)\n\n", static_cast<unsigned long long>(seed),
                config_path.c_str());
    std::printf("| world | rate from | flight s | scans | accepted | ATE RMS m | ATE max m | ATE RMS / max m, truth at mid-scan | SLAM scans/CPU-s | x 5.8 Hz | "
                "run CPU s | peak RSS MB | SLAM MB | nodes | submaps | loops | goals |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    int failures = 0;
    for (const auto& world : split_commas(worlds)) {
      for (const RateSource source : sources) {
        FlightOptions o;
        o.world = world;
        o.rate = source;
        o.seed = seed;
        o.duration_s = duration_s;
        const auto res = run_forked(o, config, out_dir);
        if (!res) {
          std::printf("| %s | %s | FAILED |\n", world.c_str(), rate_source_name(source));
          ++failures;
          continue;
        }
        const Row& r = res->first;
        const double per_s = static_cast<double>(r.scans) / std::max(r.slam_cpu_s, 1e-9);
        const bool ate_ok = r.ate_rms_m <= kAteGoalM && r.matched > 0;
        const bool speed_ok = per_s >= 10.0 * kScanRateHz;
        std::printf("| %s | %s | %.0f | %llu | %llu | %.4f | %.4f | %.4f / %.4f | %.0f | %.0fx | %.1f | %.0f | %.1f | %llu | %llu | %llu | "
                    "%s |\n",
                    world.c_str(), rate_source_name(source), r.sim_s, static_cast<unsigned long long>(r.scans),
                    static_cast<unsigned long long>(r.accepted), r.ate_rms_m, r.ate_max_m, r.ate_mid_rms_m, r.ate_mid_max_m, per_s, per_s / kScanRateHz,
                    r.total_cpu_s, res->second, static_cast<double>(r.slam_memory_bytes) / 1e6,
                    static_cast<unsigned long long>(r.nodes), static_cast<unsigned long long>(r.submaps),
                    static_cast<unsigned long long>(r.loops),
                    ate_ok && speed_ok ? "met" : (ate_ok ? "speed missed" : (speed_ok ? "ATE missed" : "both missed")));
        std::fflush(stdout);
      }
    }
    std::printf("\nGoals (issue 6): ATE RMS <= %.2f m; >= %.0f scans per second (10x the %.1f Hz scan rate).\n", kAteGoalM,
                10.0 * kScanRateHz, kScanRateHz);
    return failures ? 1 : 0;
  });
}
