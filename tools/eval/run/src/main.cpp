// flydar-eval-run: the summary of a recorded run — rate and heading error against truth, SLAM
// position error, samples lost — and its pictures (rate.png, map.png).
//
//   flydar-eval-run --recording run.mcap [--out DIR] [--require-no-loss]
#include <cstdio>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/eval/run/run_eval.hpp"

int main(int argc, char** argv) {
  using namespace flydar;
  return cli::guarded_main("flydar-eval-run", [&] {
    eval::run::Options o;
    std::string recording, config_path, log_level;
    bool require_no_loss = false;
    // YAML keys (flags override): tolerance_s, settle_s.
    if (auto path = cli::find_config_path(argc, argv)) {
      ConfigMap c = ConfigMap::load_file(*path);
      c.get("tolerance_s", o.tolerance_s, 0.0, 1.0).get("settle_s", o.settle_s, 0.0, 600.0);
      c.finish();
    }
    CLI::App app{"Summary of a recorded Flydar run: rate/heading error, SLAM error, samples lost", "flydar-eval-run"};
    app.add_option("--config", config_path, "YAML configuration (keys: tolerance_s, settle_s)");
    app.add_option("--log-level", log_level, "trace|debug|info|warn|error");
    app.add_option("--recording", recording, "MCAP file written by flydar-record")->required();
    app.add_option("--out", o.out_dir, "Write rate.png and map.png here");
    app.add_option("--tolerance-s", o.tolerance_s, "Pose/truth stamp matching tolerance, s")->capture_default_str();
    app.add_option("--settle-s", o.settle_s, "Ignore estimates this long after the first lock, s")->capture_default_str();
    app.add_flag("--require-no-loss", require_no_loss, "Exit 1 if any sample was lost");
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    log::init("eval-run", log_level);
    const auto s = eval::run::evaluate(recording, o);
    std::fputs(eval::run::format(s).c_str(), stdout);
    return require_no_loss && s.total_lost() > 0 ? cli::kExitRuntime : cli::kExitOk;
  });
}
