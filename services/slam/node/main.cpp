// flydar-slam: 2D graph SLAM.
//
//   flydar-slam --input FILE --trajectory-out traj.tum [--map-out PREFIX] [--odometry] [--config FILE]
//     offline: FILE is a CARMEN log (.clf, .clf.gz) or an MCAP recording of flydar-record (.mcap,
//     its flydar/scan samples); writes one TUM pose per accepted scan (stamped
//     with the scan's own time), PREFIX.pgm + PREFIX.yaml (ROS map_server) and PREFIX.png.
//   flydar-slam [--config FILE] [--map-out PREFIX] [--trajectory-out traj.tum]
//     live: consumes flydar/scan, publishes flydar/pose per scan and flydar/map about once a
//     second (transient local); on SIGINT/SIGTERM writes the final map and trajectory if asked.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/slam/config.hpp"
#include "flydar/eval/slam/map_picture.hpp"
#include "flydar/slam/map_io.hpp"
#include "live.hpp"
#include "offline.hpp"

using namespace flydar;

int main(int argc, char** argv) {
  return cli::guarded_main("flydar-slam", [&] {
    slam::SlamConfig config;
    if (auto path = cli::find_config_path(argc, argv)) config = slam::load_slam_config_file(*path);
    CLI::App app{"flydar-slam: 2D graph SLAM (scan-to-submap matching, loop closure, pose graph)"};
    cli::CommonOptions common;
    cli::add_common(app, common);
    std::string input, trajectory_out, map_out;
    bool quiet = false;
    app.add_option("--input", input, "recorded log to process offline (CARMEN .clf / .clf.gz, or MCAP .mcap with flydar/scan)");
    app.add_option("--trajectory-out", trajectory_out, "TUM trajectory to write (offline; live: at shutdown)");
    app.add_option("--map-out", map_out, "map prefix: PREFIX.pgm, PREFIX.yaml, PREFIX.png");
    app.add_flag("--odometry", config.use_odometry, "use the log's odometry");
    app.add_option("--resolution", config.resolution_m, "submap resolution, m")->capture_default_str();
    app.add_flag("--quiet", quiet, "no progress bar");
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    if (input.empty()) {
      return slam::run_live(config, common, map_out, trajectory_out);
    }
    if (trajectory_out.empty() && map_out.empty()) throw cli::UsageError("--input needs --trajectory-out and/or --map-out");

    log::init("slam", common.log_level);
    if (!std::filesystem::is_regular_file(input)) throw cli::UsageError("cannot open input '" + input + "'");
    slam::Slam core(config);
    Progress progress("slam", 1000, quiet);
    slam::OfflineResult result;
    try {
      result = slam::run_offline(input, core, [&](double fraction, std::size_t scans) {
        progress.update(static_cast<std::uint64_t>(fraction * 1000.0), std::to_string(scans) + " scans");
      });
    } catch (const std::runtime_error& e) {
      throw cli::UsageError(e.what());
    }
    progress.finish(std::to_string(result.scans_read) + " scans");
    const auto c = result.counters;
    spdlog::info("{} scans read, {} accepted, {} nodes, {} submaps, {} loop closures ({} searches; {} of them across long "
                 "loops, {} wide searches), {} optimisations",
                 result.scans_read, c.scans_accepted, c.nodes, c.submaps, c.loop_closures, c.loop_searches,
                 c.wide_loop_closures, c.wide_loop_searches, c.optimizations);
    for (const auto& [reason, n] : c.rejected) spdlog::warn("rejected {} scans: {}", n, reason);
    for (const auto& [reason, n] : c.points_dropped) spdlog::info("dropped {} points: {}", n, reason);
    if (result.malformed_lines) spdlog::warn("{} malformed lines skipped", result.malformed_lines);
    if (result.undecodable_messages)
      spdlog::warn("{} flydar/scan messages skipped: not a PlanarScan", result.undecodable_messages);
    if (result.file_problems) spdlog::warn("{} damaged parts of the recording skipped", result.file_problems);
    if (c.odometry_ignored) spdlog::warn("odometry ignored at {} scans (invalid or jumping)", c.odometry_ignored);
    if (c.odometry_distrusted || c.odometry_vindicated || c.odometry_proven)
      spdlog::info("odometry: proven at {} scans; disagreeing with the motion so far at {}, of which {} matched better "
                   "from the odometry's pose and used it",
                   c.odometry_proven, c.odometry_distrusted + c.odometry_vindicated, c.odometry_vindicated);
    if (c.loops_dropped)
      spdlog::info("{} loop closures dropped after the final optimisation (more than loop_prune_residual_m off)",
                   c.loops_dropped);
    if (c.gap_turns)
      spdlog::info("{} scans after a gap in the data matched by the full-circle search (the sensor turned during the gap)",
                   c.gap_turns);
    if (c.low_score_scans)
      spdlog::info("{} scans matched far worse than the scans before them kept out of the map (node_min_score_ratio)",
                   c.low_score_scans);
    if (!trajectory_out.empty()) {
      slam::write_tum(trajectory_out, result.trajectory);
      spdlog::info("trajectory: {} ({} poses)", trajectory_out, result.trajectory.size());
    }
    if (!map_out.empty()) {
      const auto map = core.map();
      slam::write_map_pgm_yaml(map_out, map);
      std::vector<slam::Rigid2> path;
      for (const auto& p : result.trajectory) path.push_back(p.pose);
      eval::slam::write_map_picture(map_out + ".png", map, {{path, "trajectory", plot::colors::cycle(1)}}, input);
      spdlog::info("map: {}.pgm/.yaml/.png ({} x {} cells of {} m)", map_out, map.width, map.height, map.resolution_m);
      if (map.resolution_m > config.resolution_m * 1.0001)
        spdlog::warn("the map spans more than map_max_cells ({:.0f}) at {} m: written at {} m", config.map_max_cells,
                     config.resolution_m, map.resolution_m);
    }
    return 0;
  });
}
