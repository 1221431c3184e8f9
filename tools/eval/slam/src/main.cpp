// flydar-eval-slam: accuracy of a SLAM trajectory.
//
//   flydar-eval-slam --trajectory traj.tum [--relations FILE.relations] [--truth truth.tum]
//                    [--map PREFIX] [--png out.png]
//   --relations: relation metric of Kümmerle et al. 2009 (mean +- sample std of |t|, |t|^2, |r|, |r|^2)
//   --truth:     absolute trajectory error after SE(2) alignment (RMS, max)
//   --png:       picture of the trajectory (and the aligned truth), over PREFIX.pgm when --map is given
//   --error-bins-s S: with --relations, where the error lies: the relations grouped by the times of
//                their two stamps (bins of S seconds from the trajectory's first pose), the
//                --error-bins largest sums of translational error, with their share of the total
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/eval/slam/metrics.hpp"
#include "flydar/eval/slam/map_picture.hpp"
#include "flydar/map/map_io.hpp"

using namespace flydar;

namespace {

// Reads PREFIX.yaml + its image (ROS map_server form, as flydar-slam writes it) through common/map.
slam::OccupancyMap read_map(const std::string& prefix) { return eval::slam::from_common_map(load_map(prefix + ".yaml")); }

// A blank map covering the poses (for pictures without a map).
slam::OccupancyMap blank_map(const std::vector<std::vector<slam::Rigid2>>& paths) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& path : paths) {
    for (const auto& p : path) {
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x);
      y1 = std::max(y1, p.y);
    }
  }
  slam::OccupancyMap map;
  map.resolution_m = std::max(0.02, std::max(x1 - x0, y1 - y0) / 1000.0);
  map.origin_x_m = x0 - 20 * map.resolution_m;
  map.origin_y_m = y0 - 20 * map.resolution_m;
  map.width = static_cast<int>((x1 - x0) / map.resolution_m) + 40;
  map.height = static_cast<int>((y1 - y0) / map.resolution_m) + 40;
  map.data.assign(static_cast<std::size_t>(map.width) * map.height, 0);
  return map;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("flydar-eval-slam", [&] {
    CLI::App app{"flydar-eval-slam: relation metric, absolute trajectory error and pictures of a SLAM trajectory"};
    std::string trajectory, relations, truth, map_prefix, png;
    double tolerance_ms = 1.0;
    double error_bins_s = 0.0;
    int error_bins = 10;
    std::string config_path;
    // YAML keys (flags override): tolerance_ms.
    if (auto path = cli::find_config_path(argc, argv)) {
      ConfigMap config = ConfigMap::load_file(*path);
      config.get("tolerance_ms", tolerance_ms, 0.0, 1e6);
      config.finish();
    }
    app.add_option("--config", config_path, "YAML configuration file (key: tolerance_ms)");
    app.add_option("--trajectory", trajectory, "estimated trajectory (TUM)")->required();
    app.add_option("--relations", relations, "reference relations (t1 t2 x y z roll pitch yaw)");
    app.add_option("--truth", truth, "ground-truth trajectory (TUM)");
    app.add_option("--map", map_prefix, "map PREFIX (PREFIX.pgm + PREFIX.yaml) under the picture");
    app.add_option("--png", png, "picture of the trajectory to write");
    app.add_option("--tolerance-ms", tolerance_ms, "stamp matching tolerance, ms")->capture_default_str();
    app.add_option("--error-bins-s", error_bins_s,
                   "with --relations: group the relations' errors by the times of their stamps, bins of S s (0: off)")
        ->check(CLI::NonNegativeNumber);
    app.add_option("--error-bins", error_bins, "how many of the largest bins to print")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    log::init("eval-slam");
    std::vector<slam::StampedPose2> estimate;
    try {
      estimate = slam::read_tum(trajectory);
    } catch (const std::runtime_error& e) {
      throw cli::UsageError(e.what());
    }
    const auto tol = static_cast<std::int64_t>(tolerance_ms * 1e6);
    if (!relations.empty()) {
      std::vector<eval::slam::Relation> rel;
      try {
        rel = eval::slam::read_relations(relations);
      } catch (const std::runtime_error& e) {
        throw cli::UsageError(e.what());
      }
      std::size_t missing = 0;
      const auto errors = eval::slam::relation_errors(estimate, rel, tol, &missing);
      const auto m = eval::slam::relation_metric(errors, missing);
      std::printf("relations: %zu evaluated, %zu without a pose within %.1f ms\n", m.relations, m.missing, tolerance_ms);
      std::printf("abs. translational error  %.4f +- %.4f m\n", m.translation_m.mean, m.translation_m.std);
      std::printf("sq. translational error   %.4f +- %.4f m^2\n", m.translation2_m2.mean, m.translation2_m2.std);
      std::printf("abs. rotational error     %.3f +- %.3f deg\n", m.rotation_deg.mean, m.rotation_deg.std);
      std::printf("sq. rotational error      %.3f +- %.3f deg^2\n", m.rotation2_deg2.mean, m.rotation2_deg2.std);
      if (error_bins_s > 0.0 && !estimate.empty()) {
        std::int64_t origin = estimate.front().stamp_ns;
        for (const auto& p : estimate) origin = std::min(origin, p.stamp_ns);
        double total = 0.0;
        for (const auto& e : errors) total += e.translation_m;
        const auto bins = eval::slam::relation_errors_by_time(errors, origin, error_bins_s);
        std::printf("where the translational error lies (bins of %.0f s after the first pose, largest first):\n",
                    error_bins_s);
        std::printf("%10s %10s %10s %12s %8s %10s\n", "t1 from s", "t2 from s", "relations", "sum m", "share", "max m");
        for (std::size_t k = 0; k < bins.size() && k < static_cast<std::size_t>(error_bins); ++k) {
          const auto& b = bins[k];
          std::printf("%10.0f %10.0f %10zu %12.3f %7.1f%% %10.3f\n", b.t1_s, b.t2_s, b.relations, b.translation_sum_m,
                      total > 0.0 ? 100.0 * b.translation_sum_m / total : 0.0, b.translation_max_m);
        }
      }
    }
    std::vector<slam::Rigid2> est_path, truth_path;
    for (const auto& p : estimate) est_path.push_back(p.pose);
    if (!truth.empty()) {
      std::vector<slam::StampedPose2> gt;
      try {
        gt = slam::read_tum(truth);
      } catch (const std::runtime_error& e) {
        throw cli::UsageError(e.what());
      }
      const auto ate = eval::slam::absolute_trajectory_error(estimate, gt, tol);
      std::printf("ATE: %zu poses matched, RMS %.4f m, max %.4f m (after SE(2) alignment)\n", ate.matched, ate.rms_m,
                  ate.max_m);
      // Draw the truth in the estimate's frame.
      const slam::Rigid2 T_est_truth = ate.T_truth_estimate.inverse();
      for (const auto& p : gt) truth_path.push_back(T_est_truth * p.pose);
    }
    if (!png.empty()) {
      const slam::OccupancyMap map = map_prefix.empty() ? blank_map({est_path, truth_path}) : read_map(map_prefix);
      std::vector<eval::slam::PathOverlay> paths;
      if (!truth_path.empty()) paths.push_back({truth_path, "truth (aligned)", plot::colors::kBlack, 1.5});
      paths.push_back({est_path, "estimate", plot::colors::cycle(1), 2.0});
      eval::slam::write_map_picture(png, map, paths, trajectory);
      std::printf("picture: %s\n", png.c_str());
    }
    return 0;
  });
}
