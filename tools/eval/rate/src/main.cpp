// flydar-eval-rate: accuracy of rate/heading estimates against the simulator's truth, as a
// table (stdout, markdown) and as the paper's Fig. 6/7-like picture (PNG).
//
//   flydar-eval-rate --truth truth/rate.csv --estimate paper=est_paper.csv --estimate own=est_own.csv
//                    [--imu run.tlog] [--figure rate.png] [--title "rig"]
//                    [--crb-amplitude-g 0.399 --crb-noise-g 0.002 --crb-mag-hz 100 --crb-window-s 1]
#include <iostream>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/eval_rate/figure.hpp"
#include "flydar/eval_rate/report.hpp"
#include "flydar/eval_rate/truth_csv.hpp"

namespace flydar::eval {
namespace {

int run(int argc, char** argv) {
  cli::CommonOptions common;
  std::string truth_path, imu_path, figure_path, title;
  std::vector<std::string> estimates;
  CrbSettings crb;
  MetricsConfig mc;
  FigureOptions fo;
  double offset_s = 0;
  if (const auto path = cli::find_config_path(argc, argv)) {
    ConfigMap map = ConfigMap::load_file(*path);
    map.get("steady_window_s", mc.steady_window_s).get("steady_tol_hz", mc.steady_tol_hz);
    map.get("settle_fraction", mc.settle_fraction).get("min_step_hz", mc.min_step_hz);
    map.finish();
  }
  CLI::App app{"flydar-eval-rate: rate/heading estimates against truth: metrics table and Fig. 6/7-like PNG."};
  cli::add_common(app, common, false);
  app.add_option("--truth", truth_path, "truth rate CSV (flydar-sim --truth DIR: DIR/rate.csv)")->required();
  app.add_option("--estimate", estimates, "NAME=est.csv (repeatable; NAME paper counts one magnetometer axis)")
      ->required();
  app.add_option("--imu", imu_path, "the IMU input (tlog, raw MAVLink or CSV), for the saturated gyro trace");
  app.add_option("--figure", figure_path, "PNG to write");
  app.add_option("--title", title, "figure title");
  app.add_option("--zoom-step", fo.zoom_step, "command step to zoom on (default: the first saturated one)");
  app.add_option("--time-offset-s", offset_s, "added to estimate and IMU times to align them with the truth");
  app.add_option("--crb-amplitude-g", crb.amplitude_g, "CRB: horizontal field amplitude, gauss");
  app.add_option("--crb-noise-g", crb.noise_g, "CRB: magnetometer noise per axis, gauss");
  app.add_option("--crb-mag-hz", crb.mag_hz, "CRB: magnetometer sample rate, Hz");
  app.add_option("--crb-window-s", crb.window_s, "CRB: observation window, s")->capture_default_str();
  app.add_option("--steady-tol-hz", mc.steady_tol_hz, "steady state: true rate moved less than this...")
      ->capture_default_str();
  app.add_option("--steady-window-s", mc.steady_window_s, "...over this window")->capture_default_str();
  bool whole = false;
  app.add_flag("--whole-run", whole, "score every tick after the first lock (default: from 3 s after spin-up to spin-down)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  log::init("eval-rate", common.log_level);

  TruthSeries truth;
  try {
    truth = read_truth_csv(truth_path);
  } catch (const std::exception& e) {
    throw cli::UsageError(e.what());
  }
  if (!whole) {
    const auto [from, to] = truth.active_window();
    mc.from_s = from;
    mc.to_s = to;
    spdlog::info("scored from {:.2f} s to {:.2f} s (truth clock)", from, to);
  }
  std::vector<NamedEstimate> named;
  std::vector<MetricsRow> rows;
  for (const auto& spec : estimates) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) throw cli::UsageError("--estimate " + spec + ": expected NAME=FILE");
    NamedEstimate n{spec.substr(0, eq), {}};
    try {
      n.series = read_estimate_csv(spec.substr(eq + 1), offset_s);
    } catch (const std::exception& e) {
      throw cli::UsageError(e.what());
    }
    rows.push_back({n.name, compute_metrics(n.series, truth, mc), n.name == "paper" ? 1 : 2});
    named.push_back(std::move(n));
  }
  print_metrics_table(std::cout, rows, crb);
  if (!figure_path.empty()) {
    GyroTrace gyro;
    if (!imu_path.empty()) gyro = read_gyro_trace(imu_path, offset_s);
    fo.title = title;
    const auto error = write_rate_figure(figure_path, truth, gyro, named, fo);
    if (!error.empty()) throw std::runtime_error(figure_path + ": " + error);
    spdlog::info("wrote {}", figure_path);
  }
  return cli::kExitOk;
}

}  // namespace
}  // namespace flydar::eval

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-eval-rate", [&] { return flydar::eval::run(argc, argv); });
}
