// bench-slam-normals: the surface normals' neighbour search (point_filter.hpp), the bucket grid
// against comparing every pair, side by side on the same scans of simulated survey flights.
//
//   bench-slam-normals [--worlds lab,office] [--seed N] [--duration S] [--repeats R] [--config slam.yaml]
//
// Each scan goes the SLAM core's way (from_msg, prepare_scan, the adaptive voxel filter of the
// local matching); both functions then run on it `repeats` times, alternating, and the fastest
// time of each is kept. Prints a Markdown row per world: scans, points per scan, median
// microseconds per scan of each, the ratio of the medians and the median of the per-scan ratios.
// Exits 1 if the two ever disagree (they must be identical to the bit).
#include <time.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "flydar/common/cli.hpp"
#include "flydar/slam/config.hpp"
#include "flydar/slam/point_filter.hpp"
#include "flydar/slam/scan_preparation.hpp"
#include "flydar/slam_sim/flight.hpp"
#include "services/slam/node/convert.hpp"

namespace {

double thread_cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("bench-slam-normals", [&] {
    CLI::App app{"bench-slam-normals: surface normals, the bucket-grid neighbour search against every pair, on simulated flight scans"};
    std::string worlds = "lab,office";
    std::string config_path = std::string(FLYDAR_SOURCE_DIR) + "/services/slam/config/slam.yaml";
    std::uint64_t seed = 1;
    double duration_s = 60.0;
    int repeats = 3;
    app.add_option("--worlds", worlds, "comma-separated worlds (lab, office, or map_server YAML files)")->capture_default_str();
    app.add_option("--seed", seed, "simulator seed")->capture_default_str();
    app.add_option("--duration", duration_s, "seconds of flight per world")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--repeats", repeats, "timed runs of each function per scan (the fastest counts)")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    app.add_option("--config", config_path, "SLAM configuration YAML (match points, normal keys)")->capture_default_str();
    if (auto rc = flydar::cli::parse(app, argc, argv)) return *rc;
    const flydar::slam::SlamConfig config = flydar::slam::load_slam_config_file(config_path);
    for (const auto& world : flydar::slam_sim::split_commas(worlds)) flydar::sim::World::load(world);  // a bad name: exit 2 before any run

    std::printf("Surface normals' neighbour search, %d nearest within %.2f m (seed %llu, %.0f s per world)\n\n",
                config.normal_neighbours, config.normal_radius_m, static_cast<unsigned long long>(seed), duration_s);
    std::printf("| world | scans | returns / scan | match points / scan | with a normal | grid us / scan (median) | "
                "every pair us / scan (median) | ratio of medians | median per-scan ratio | identical |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    int failures = 0;
    for (const auto& world : flydar::slam_sim::split_commas(worlds)) {
      flydar::slam_sim::FlightOptions o;
      o.world = world;
      o.seed = seed;
      o.duration_s = duration_s;
      std::vector<double> grid_us, every_us, ratio;
      double returns = 0.0, points = 0.0, with_normal = 0.0;
      std::uint64_t mismatches = 0;
      flydar::slam_sim::simulate_scans(o, [&](const flydar::msg::PlanarScan& m) {
        const flydar::slam::PreparedScan prepared = flydar::slam::prepare_scan(flydar::slam::from_msg(m), config);
        const auto& around = prepared.data.returns;
        if (static_cast<int>(around.size()) < config.scan_points_min) return;
        const flydar::slam::PointCloud at = flydar::slam::adaptive_voxel_filter(
            around, config.match_points_min, static_cast<float>(config.match_voxel_max_m));
        const auto k = config.normal_neighbours;
        const auto radius = static_cast<float>(config.normal_radius_m);
        const auto flat = static_cast<float>(config.normal_max_flatness);
        double best_grid = 1e9, best_every = 1e9;
        flydar::slam::PointCloud a, b;
        for (int r = 0; r < repeats; ++r) {
          double t0 = thread_cpu_s();
          a = flydar::slam::surface_normals(at, around, k, radius, flat);
          best_grid = std::min(best_grid, thread_cpu_s() - t0);
          t0 = thread_cpu_s();
          b = flydar::slam::surface_normals_exhaustive(at, around, k, radius, flat);
          best_every = std::min(best_every, thread_cpu_s() - t0);
        }
        for (std::size_t i = 0; i < a.size(); ++i) {
          if (a[i] != b[i]) ++mismatches;
          if (a[i] != Eigen::Vector2f::Zero()) with_normal += 1.0;
        }
        grid_us.push_back(1e6 * best_grid);
        every_us.push_back(1e6 * best_every);
        ratio.push_back(best_every / std::max(best_grid, 1e-9));
        returns += static_cast<double>(around.size());
        points += static_cast<double>(at.size());
      });
      const double n = static_cast<double>(std::max<std::size_t>(grid_us.size(), 1));
      const double g = median(grid_us), e = median(every_us);
      std::printf("| %s | %zu | %.0f | %.0f | %.0f%% | %.1f | %.1f | %.2fx | %.2fx | %s |\n", world.c_str(), grid_us.size(),
                  returns / n, points / n, 100.0 * with_normal / std::max(points, 1.0), g, e, e / std::max(g, 1e-9),
                  median(ratio), mismatches ? "NO" : "yes");
      std::fflush(stdout);
      if (mismatches || grid_us.empty()) ++failures;
    }
    return failures ? 1 : 0;
  });
}
