// flydar-sim: a simulated Flydar. Flies a scenario through a world and emits what the real
// airframe's devices would: the autopilot's MAVLink stream (UDP, pty, serial, files), the laser as
// an RPLIDAR device on a pty (or its byte stream to a file), DDS samples, CSV files and truth.
//
//   flydar-sim [--scenario rig|hover|survey|custom] [--world lab|office|MAP.yaml] [--seed N]
//              [--duration S] [--fast] [--mavlink udp://127.0.0.1:14550] [--laser pty]
//              [--dds] [--truth DIR] [--imu-csv FILE] ...      (flydar-sim --help for all)
//
// The simulation itself is flydar_sim_core (tools/sim/core); this file wires outputs to it and
// paces it against the host clock (or runs it as fast as possible).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>

#include "app_config.hpp"
#include "dds_output.hpp"
#include "file_outputs.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/sim/simulation.hpp"
#include "laser_output.hpp"
#include "mavlink_output.hpp"
#include "picture_output.hpp"

namespace flydar::sim::app {
namespace {

std::optional<std::string> find_flag(int argc, const char* const* argv, const std::string& flag) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i] == flag && i + 1 < argc) return std::string(argv[i + 1]);
    if (std::strncmp(argv[i], (flag + "=").c_str(), flag.size() + 1) == 0) return std::string(argv[i] + flag.size() + 1);
  }
  return std::nullopt;
}

std::int64_t start_instant(const OutputConfig& o) {
  const std::string s = o.start.empty() ? (o.fast ? "epoch" : "now") : o.start;
  if (s == "now") return host_now_ns();
  if (s == "epoch") return kDefaultStartNs;
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) throw cli::UsageError("--start: expected now, epoch or ns, got '" + s + "'");
  return v;
}

bool start_was_now(const OutputConfig& o) { return (o.start.empty() && !o.fast) || o.start == "now"; }

struct Flags {
  cli::CommonOptions common;
  std::string scenario;
  bool mavlink_v1 = false;
  bool print_config = false;
};

void bind(CLI::App& app, AppConfig& c, Flags& f) {
  SimConfig& s = c.sim;
  OutputConfig& o = c.output;
  cli::add_common(app, f.common, true);
  app.add_option("--scenario", f.scenario, "rig | hover | survey | custom (default: the config's, else survey)");
  app.add_option("--world", s.world, "lab | office | a map_server YAML file")->capture_default_str();
  app.add_option("--seed", s.seed, "random seed (runs are deterministic from it)")->capture_default_str();
  app.add_option("--duration", s.duration_s, "seconds to simulate (0 = the scenario's length)")->capture_default_str();
  app.add_option("--rate-profile", s.flight.rate_csv, "rate command CSV (t_s,rate_hz) for --scenario custom");
  app.add_option("--path", s.flight.path_csv, "path CSV (t_s,x_m,y_m); survey: replaces the world's path");
  app.add_flag("--fast", o.fast, "as fast as possible instead of real time");
  app.add_option("--start", o.start, "host-clock instant of t = 0: now | epoch | <ns> (default: now, or epoch with --fast)");
  app.add_option("--mavlink", o.mavlink,
                 "MAVLink target, repeatable: udp://host:port | udpout://host:port | serial:///dev/x:baud | pty | "
                 "FILE (.tlog = QGroundControl telemetry log, else raw bytes)");
  app.add_option("--mavlink-link", o.mavlink_link, "stable symlink to the MAVLink pty");
  app.add_option("--mavlink-baud", o.mavlink_baud, "byte pacing of the MAVLink pty")->capture_default_str();
  app.add_flag("--mavlink-v1", f.mavlink_v1, "MAVLink 1 framing instead of 2");
  app.add_option("--highres-hz", c.mavlink.highres_imu_hz, "HIGHRES_IMU rate (0 = every IMU measurement)")->capture_default_str();
  app.add_option("--scaled-imu", c.mavlink.scaled_imu_hz, "also send SCALED_IMU at this rate (0 = off)")->capture_default_str();
  app.add_option("--raw-imu", c.mavlink.raw_imu_hz, "also send RAW_IMU at this rate (0 = off)")->capture_default_str();
  app.add_option("--laser", o.laser, "pty (an RPLIDAR device) | FILE (its byte stream after a scan request)");
  app.add_option("--laser-link", o.laser_link, "stable symlink to the laser pty");
  app.add_option("--laser-mode", o.laser_mode, "scan mode of --laser FILE: standard | express | boost | sensitivity")
      ->capture_default_str();
  app.add_option("--laser-unplug-at", o.laser_unplug_at_s, "seconds after the start at which the laser pty disappears");
  app.add_option("--laser-unplug-for", o.laser_unplug_for_s, "seconds until it reappears")->capture_default_str();
  app.add_option("--imu-csv", o.imu_csv, "write the IMU stream as CSV");
  app.add_option("--truth", o.truth_dir, "write truth CSVs (rate, pose, laser), trajectory.tum and config.yaml here");
  app.add_option("--picture", o.picture, "write a PNG of the world, the flown trajectory and one revolution of laser hits");
  app.add_flag("--dds", o.dds, "publish ImuSample, RangeBatch and truth on DDS");
  app.add_flag("--dds-truth-only", o.dds_truth_only,
               "with --dds: publish only the truth (the gateways publish the device streams)");
  app.add_flag("--quiet", o.quiet, "no progress bar");
  app.add_flag("--print-config", f.print_config, "print the effective simulation configuration (YAML) and exit");
}

bool writes_files(const OutputConfig& o) {
  for (const auto& m : o.mavlink) {
    if (m != "pty" && m.find("://") == std::string::npos && m.rfind("/dev/", 0) != 0) return true;
  }
  return (!o.laser.empty() && o.laser != "pty") || !o.imu_csv.empty() || !o.truth_dir.empty() || !o.picture.empty();
}

int run(int argc, char** argv) {
  const std::string config_path = cli::find_config_path(argc, argv).value_or("");
  const std::string scenario = find_flag(argc, argv, "--scenario").value_or("");
  AppConfig cfg = load_app_config(config_path, scenario);
  Flags flags;
  CLI::App app{"flydar-sim: a simulated Flydar emitting real device streams (MAVLink, RPLIDAR), DDS samples, "
               "files and truth"};
  bind(app, cfg, flags);
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  if (flags.mavlink_v1) cfg.mavlink.version = 1;
  if (scan_mode_id(cfg.output.laser_mode) < 0) throw cli::UsageError("--laser-mode: unknown mode " + cfg.output.laser_mode);
  cfg.sim.start_ns = start_instant(cfg.output);
  if (flags.print_config) {
    std::cout << dump_sim_config(cfg.sim);
    return cli::kExitOk;
  }

  std::unique_ptr<dds::Node> node;
  if (cfg.output.dds_truth_only && !cfg.output.dds) throw cli::UsageError("--dds-truth-only needs --dds");
  if (cfg.output.dds) {
    node = std::make_unique<dds::Node>("sim", flags.common);
  } else {
    log::init("sim", flags.common.log_level);
    shutdown::install();
  }
  const auto world = World::load(cfg.sim.world);
  std::unique_ptr<Simulation> sim;
  try {
    sim = std::make_unique<Simulation>(cfg.sim, world);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  spdlog::info("{} in {} ({}), {:.1f} s, seed {}, {}", scenario_name(cfg.sim.scenario), world->name(), world->yaml_path(),
               sim->duration_s(), cfg.sim.seed, cfg.output.fast ? "as fast as possible" : "real time");

  Fanout fanout;
  if (!cfg.output.mavlink.empty()) fanout.add(std::make_unique<MavlinkOutput>(cfg, cfg.output.mavlink));
  if (!cfg.output.laser.empty()) fanout.add(std::make_unique<LaserOutput>(cfg, sim->start_ns()));
  if (!cfg.output.imu_csv.empty()) fanout.add(std::make_unique<ImuCsvOutput>(cfg.output.imu_csv));
  if (!cfg.output.truth_dir.empty()) {
    fanout.add(std::make_unique<TruthOutput>(cfg.output.truth_dir, dump_sim_config(cfg.sim), sim->declination_rad()));
  }
  if (node) fanout.add(std::make_unique<DdsOutput>(*node, cfg));
  if (!cfg.output.picture.empty()) {
    const std::string title = std::string(scenario_name(cfg.sim.scenario)) + " in " + world->name() + ", seed " +
                              std::to_string(cfg.sim.seed);
    fanout.add(std::make_unique<PictureOutput>(cfg.output.picture, world, sim->declination_rad(), sim->start_ns(),
                                               sim->end_ns(), title));
  }
  if (fanout.outputs().empty()) spdlog::warn("no outputs given (--mavlink, --laser, --dds, --truth, --imu-csv): simulating anyway");

  const auto total_ms = static_cast<std::uint64_t>(sim->duration_s() * 1000.0);
  Progress progress("flydar-sim", total_ms, cfg.output.quiet || !writes_files(cfg.output));
  // Real time is anchored at t = 0 = start_ns. With --start now that instant lies before the set-up
  // above (participant, world, outputs: tens of ms); pacing from the end of the set-up would emit
  // every device sample that much later than its truth stamp, and the receivers' clock mappers would
  // take the lag for the device clock. The first pass catches up the set-up time instead.
  const std::int64_t setup_ns = std::clamp<std::int64_t>(host_now_ns() - sim->start_ns(), 0, 10 * kNsPerSec);
  const std::int64_t wall0 = monotonic_now_ns() - (start_was_now(cfg.output) ? setup_ns : 0);
  constexpr std::int64_t kFastChunkNs = 50'000'000;
  while (!sim->done() && !shutdown::requested()) {
    const std::int64_t target = cfg.output.fast ? sim->now_ns() + kFastChunkNs
                                                : sim->start_ns() + (monotonic_now_ns() - wall0);
    sim->run_until(target, fanout);
    const std::int64_t now = std::min(target, sim->end_ns());
    for (auto& o : fanout.outputs()) o->service(now);
    progress.update(static_cast<std::uint64_t>((now - sim->start_ns()) / 1'000'000));
    if (!cfg.output.fast) shutdown::wait_for(std::chrono::milliseconds(1));
  }
  const bool interrupted = shutdown::requested();
  for (auto& o : fanout.outputs()) o->finish(sim->now_ns());
  progress.finish(interrupted ? "interrupted" : "done");
  const SimStats& st = sim->stats();
  spdlog::info("simulated {:.1f} s: {} IMU, {} laser ({} no return), {} truth; magnetometer {} measured, {} delivered; "
               "{} IMU samples with gyro clipping",
               ns_to_s(sim->now_ns() - sim->start_ns()), st.imu, st.laser, st.laser_no_return, st.truth, st.mag_samples,
               st.mag_delivered, st.gyro_clipped);
  for (const auto& o : fanout.outputs()) spdlog::info("{}", o->summary());
  return cli::kExitOk;
}

}  // namespace
}  // namespace flydar::sim::app

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-sim", [&] { return flydar::sim::app::run(argc, argv); });
}
