// flydar-eval-scan: accuracy of the laser path on the simulator, per angle mode, against truth.
//
//   flydar-eval-scan [--scenario hover|survey|all] [--seed N] [--duration S]
//                    [--rate own|paper|truth] [--laser bytes|samples] [--output-dir DIR]
//
// Runs the simulated flight through the rate estimator and the laser path (by default the RPLIDAR
// byte stream through the gateway core), assembles scans in both angle modes side by side and
// prints, per mode and flight phase (ground, climb, level, descent): scans, per-point angle error
// (deg RMS), point-to-wall distance with the scan at the true pose (m RMS; at mid-revolution, and
// with each point at the axis position of its own instant), and the revolution cut timing error
// (ms). With --output-dir: per mode, a PNG of one scan over the world map for each --picture-phase
// (default level), a PNG of the per-scan errors through the flight, and a CSV of per-scan metrics.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/frames.hpp"
#include "flydar/common/log.hpp"
#include "flydar/eval_scan/metrics.hpp"
#include "flydar/plot/figure.hpp"
#include "flydar/plot/map_render.hpp"
#include "pipeline.hpp"

namespace flydar::eval_scan {
namespace {

const char* kModes[2] = {"per_sample", "paper"};

std::string phase_of(const std::vector<sim::TruthState>& flight, std::int64_t t_ns) {
  auto it = std::lower_bound(flight.begin(), flight.end(), t_ns,
                             [](const sim::TruthState& s, std::int64_t t) { return s.t_ns < t; });
  if (it == flight.end()) --it;
  if (!it->airborne) return "ground";
  if (it->velocity_m_s.z() > 0.05) return "climb";
  if (it->velocity_m_s.z() < -0.05) return "descent";
  return "level";
}

void axis_at(const std::vector<sim::TruthState>& flight, std::int64_t t, double& x, double& y) {
  auto it = std::lower_bound(flight.begin(), flight.end(), t,
                             [](const sim::TruthState& s, std::int64_t v) { return s.t_ns < v; });
  if (it == flight.begin() || it == flight.end()) {
    const auto& s = it == flight.end() ? flight.back() : flight.front();
    x = s.position_m.x();
    y = s.position_m.y();
    return;
  }
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  x = a.position_m.x() + f * (b.position_m.x() - a.position_m.x());
  y = a.position_m.y() + f * (b.position_m.y() - a.position_m.y());
}

struct Tally {
  std::size_t scans = 0, points = 0;
  std::vector<double> angle, wall, wall_point_time, cut;
};

struct ScanRow {
  double t_s;
  std::string phase;
  double angle_rms_deg, wall_rms_m, cut_ms, rate_hz;
  std::size_t points;
};

void picture(const RunResult& r, const scan::Scan& s, const std::string& mode, const std::string& path,
             const std::string& scenario) {
  const OccupancyMap& map = r.world->map();
  plot::GridView grid{map.width, map.height, map.resolution_m, map.origin.x_m, map.origin.y_m, map.cells.data()};
  char title[160];
  std::snprintf(title, sizeof title, "%s: revolution %u (%zu points, mean %.2f Hz), %s angles, at the true pose",
                scenario.c_str(), s.revolution, s.size(), rad_s_to_hz(s.mean_rate_rad_s), mode.c_str());
  plot::MapImage img(grid, {.px_per_cell = 4, .crop_to_known = true, .title = title});
  double x = 0, y = 0;
  axis_at(r.flight, s.start_ns + (s.end_ns - s.start_ns) / 2, x, y);
  std::vector<plot::Point> pts;
  for (const auto& [px, py] : scan_points_in_map(s, x, y, r.declination_rad)) pts.push_back({px, py});
  img.points(pts, "scan points", plot::colors::cycle(mode == "paper" ? 1 : 0), 2.5);
  img.pose(x, y, kPi / 2 - r.declination_rad, plot::colors::cycle(3), 16.0, "spin axis, magnetic north");
  if (const auto st = img.save_png(path); !st.ok) spdlog::error("{}: {}", path, st.error);
}

void error_figure(const std::array<std::vector<ScanRow>, 2>& rows, const std::string& path, const std::string& title) {
  plot::Figure fig(1400, 900);
  fig.title(title).share_x();
  auto& p1 = fig.add_panel("Per-point angle error per revolution (RMS)", "time (s)", "angle error (deg)");
  auto& p2 = fig.add_panel("Point-to-wall distance per revolution (RMS, scan at the true pose)", "time (s)", "distance (m)");
  auto& p3 = fig.add_panel("Spin rate (mean over the revolution)", "time (s)", "rate (Hz)");
  for (std::size_t m = 0; m < 2; ++m) {
    std::vector<double> t, a, w, rate;
    for (const auto& row : rows[m]) {
      t.push_back(row.t_s);
      a.push_back(row.angle_rms_deg);
      w.push_back(row.wall_rms_m);
      rate.push_back(row.rate_hz);
    }
    p1.line(t, a, kModes[m], plot::colors::cycle(static_cast<int>(m)));
    p2.line(t, w, kModes[m], plot::colors::cycle(static_cast<int>(m)));
    if (m == 0) p3.line(t, rate, "mean rate of the scan", plot::colors::cycle(2));
  }
  if (const auto st = fig.save_png(path); !st.ok) spdlog::error("{}: {}", path, st.error);
}

int evaluate(const RunOptions& o, const std::string& out_dir, const std::vector<std::string>& picture_phases) {
  const RunResult r = run(o);
  const TruthIndex& truth = *r.truth;
  const WallDistance wall = [&](double x, double y) { return r.world->clearance_m(x, y, 1.0); };
  const AxisAt axis = [&](std::int64_t t, double& x, double& y) { axis_at(r.flight, t, x, y); };

  std::printf("\n## %s (seed %llu, %.0f s; rate: %s; laser: %s)\n\n", o.scenario.c_str(),
              static_cast<unsigned long long>(o.seed), r.sim_seconds, rate_source_name(o.rate),
              o.laser == LaserPath::Bytes ? "RPLIDAR ultra capsules through the gateway" : "samples");
  std::array<std::map<std::string, Tally>, 2> tallies;
  std::array<std::vector<ScanRow>, 2> rows;
  for (std::size_t m = 0; m < 2; ++m) {
    for (const scan::Scan& s : r.scans[m]) {
      const std::int64_t mid = s.start_ns + (s.end_ns - s.start_ns) / 2;
      const std::string phase = phase_of(r.flight, mid);
      const ScanErrors e = scan_errors(s, truth, axis, wall, r.declination_rad);
      const auto cut = cut_error_s(s, truth.north_crossings());
      for (Tally* t : {&tallies[m][phase], &tallies[m]["all"]}) {
        ++t->scans;
        t->points += e.points;
        t->angle.insert(t->angle.end(), e.angle_error_rad.begin(), e.angle_error_rad.end());
        t->wall.insert(t->wall.end(), e.wall_distance_m.begin(), e.wall_distance_m.end());
        t->wall_point_time.insert(t->wall_point_time.end(), e.wall_distance_point_time_m.begin(),
                                  e.wall_distance_point_time_m.end());
        if (cut) t->cut.push_back(*cut);
      }
      rows[m].push_back({ns_to_s(mid - r.flight.front().t_ns), phase, rad_to_deg(rms(e.angle_error_rad)),
                         rms(e.wall_distance_m), cut ? *cut * 1e3 : std::nan(""), rad_s_to_hz(s.mean_rate_rad_s),
                         e.points});
    }
  }
  std::printf("| mode | phase | scans | points | angle error, deg RMS | wall distance, m RMS (scan pose) | (point time) | "
              "cut error, ms mean | ms RMS |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const char* phase : {"ground", "climb", "level", "descent", "all"}) {
    for (std::size_t m = 0; m < 2; ++m) {
      auto it = tallies[m].find(phase);
      if (it == tallies[m].end()) continue;
      const Tally& t = it->second;
      std::vector<double> cut_ms;
      for (double c : t.cut) cut_ms.push_back(c * 1e3);
      std::printf("| %s | %s | %zu | %zu | %.3f | %.4f | %.4f | %+.3f | %.3f |\n", kModes[m], phase, t.scans, t.points,
                  rad_to_deg(rms(t.angle)), rms(t.wall), rms(t.wall_point_time), mean(cut_ms), rms(cut_ms));
    }
  }
  // The rate input itself: heading and rate of the tracking ticks against truth.
  {
    sim::TruthTrack track(r.flight);
    std::vector<double> heading_err, rate_err;
    for (const scan::RateSample& t : r.rate) {
      if (t.state != scan::RateState::Tracking || !t.heading_valid) continue;
      heading_err.push_back(wrap_pi(t.heading_rad - track.heading_rad(t.t_ns)));
      rate_err.push_back(rad_s_to_hz(t.rate_rad_s - track.rate_rad_s(t.t_ns)));
    }
    std::printf("\nrate input (tracking ticks): heading error %.3f deg RMS (mean %+.3f), rate error %.4f Hz RMS\n",
                rad_to_deg(rms(heading_err)), rad_to_deg(mean(heading_err)), rms(rate_err));
  }
  const auto crossings = truth.north_crossings().size();
  std::printf("true north crossings: %zu; rate ticks %llu (%.1f%% tracking)\n", crossings,
              static_cast<unsigned long long>(r.rate_ticks),
              r.rate_ticks ? 100.0 * static_cast<double>(r.rate_tracking) / static_cast<double>(r.rate_ticks) : 0.0);
  for (std::size_t m = 0; m < 2; ++m) {
    std::printf("%s: %llu scans;", kModes[m], static_cast<unsigned long long>(r.stats[m].scans_out));
    for (const auto& [reason, n] : r.stats[m].dropped_revolutions) {
      std::printf(" %s %llu", reason.c_str(), static_cast<unsigned long long>(n));
    }
    std::printf(" (revolutions dropped)\n");
  }
  if (o.laser == LaserPath::Bytes) {
    const auto& g = r.gateway;
    std::printf("gateway: %llu samples, %llu batches, %llu bad checksums, %llu samples lost, %llu gap corrections, "
                "drift %.1f ppm\n",
                static_cast<unsigned long long>(g.parser.samples), static_cast<unsigned long long>(g.stamper.batches),
                static_cast<unsigned long long>(g.parser.bad_checksums),
                static_cast<unsigned long long>(g.parser.samples_lost),
                static_cast<unsigned long long>(g.stamper.gap_corrections), g.stamper.drift_ppm);
  }

  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    const std::string base = out_dir + "/scan_" + o.scenario;
    // Per asked phase: the scan in the middle of that phase, the same revolution in both modes.
    for (const std::string& phase : picture_phases) {
      std::vector<std::size_t> in_phase;
      for (std::size_t i = 0; i < r.scans[0].size(); ++i) {
        if (rows[0][i].phase == phase) in_phase.push_back(i);
      }
      if (in_phase.empty()) continue;
      // Level flight: the middle scan. Other phases: where the two modes differ most.
      std::size_t pick = in_phase[in_phase.size() / 2];
      if (phase != "level" && r.scans[1].size() == r.scans[0].size()) {
        double best = -1.0;
        for (std::size_t i : in_phase) {
          const double d = rows[1][i].angle_rms_deg - rows[0][i].angle_rms_deg;
          if (r.scans[1][i].revolution == r.scans[0][i].revolution && d > best) {
            best = d;
            pick = i;
          }
        }
      }
      const scan::Scan& a = r.scans[0][pick];
      for (std::size_t m = 0; m < 2; ++m) {
        for (const scan::Scan& s : r.scans[m]) {
          if (s.revolution == a.revolution) {
            picture(r, s, kModes[m], base + "_" + phase + "_" + kModes[m] + ".png", o.scenario + " (" + phase + ")");
          }
        }
      }
    }
    error_figure(rows, base + "_errors.png", o.scenario + ": scans against truth, both angle modes");
    std::ofstream csv(base + "_scans.csv");
    csv << "mode,t_s,phase,points,mean_rate_hz,angle_rms_deg,wall_rms_m,cut_error_ms\n";
    for (std::size_t m = 0; m < 2; ++m) {
      for (const auto& row : rows[m]) {
        csv << kModes[m] << ',' << row.t_s << ',' << row.phase << ',' << row.points << ',' << row.rate_hz << ','
            << row.angle_rms_deg << ',' << row.wall_rms_m << ',' << row.cut_ms << '\n';
      }
    }
    spdlog::info("pictures and per-scan CSV in {}", out_dir);
  }
  return r.scans[0].empty() ? cli::kExitRuntime : cli::kExitOk;
}

int run_main(int argc, char** argv) {
  RunOptions o;
  std::string scenario = "all", rate = "own", laser = "bytes", out_dir;
  CLI::App app{"flydar-eval-scan: scans from the simulated laser path against truth, both angle modes"};
  app.add_option("--scenario", scenario, "hover | survey | all")->check(CLI::IsMember({"hover", "survey", "all"}))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "simulation seed")->capture_default_str();
  app.add_option("--duration", o.duration_s, "seconds to simulate (0: the scenario's length)")->capture_default_str();
  app.add_option("--rate", rate, "own | paper (rate estimator method) | truth (ideal ticks)")
      ->check(CLI::IsMember({"own", "paper", "truth"}))->capture_default_str();
  app.add_option("--laser", laser, "bytes (RPLIDAR stream through the gateway) | samples")
      ->check(CLI::IsMember({"bytes", "samples"}))->capture_default_str();
  app.add_option("--tick-hz", o.tick_hz, "rate estimator tick")->capture_default_str();
  app.add_option("--output-dir", out_dir, "write the PNG pictures and a per-scan CSV here");
  std::vector<std::string> picture_phases{"level"};
  app.add_option("--picture-phase", picture_phases, "phases to picture a scan of (ground, climb, level, descent)")
      ->delimiter(',')->check(CLI::IsMember({"ground", "climb", "level", "descent"}))->capture_default_str();
  app.add_flag("--quiet", o.quiet, "no progress bar");
  cli::CommonOptions common;
  cli::add_common(app, common, false);
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  if (!common.config_path.empty()) {
    // Nothing is configurable by file yet (the simulator's scenario presets are used): an empty
    // mapping is accepted, anything else is an unknown key.
    auto map = ConfigMap::load_file(common.config_path);
    map.finish();
  }
  log::init("eval-scan", common.log_level);
  o.rate = rate == "truth" ? RateSource::Truth : rate == "paper" ? RateSource::Paper : RateSource::Own;
  o.laser = laser == "samples" ? LaserPath::Samples : LaserPath::Bytes;
  int rc = cli::kExitOk;
  for (const char* s : {"hover", "survey"}) {
    if (scenario != "all" && scenario != s) continue;
    o.scenario = s;
    rc = std::max(rc, evaluate(o, out_dir, picture_phases));
  }
  return rc;
}

}  // namespace
}  // namespace flydar::eval_scan

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-eval-scan", [&] { return flydar::eval_scan::run_main(argc, argv); });
}
