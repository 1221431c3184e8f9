// flydar-ground: the ground-station subscriber.
//
//   flydar-ground [--config ground.yaml] [--best-effort] [--foxglove-port 8765] [--snapshot-dir DIR]
//                 [--view auto|full|status|none] [--duration-s S] [--log-level L] [--dds-profile FILE]
//
// Shows the system live in the terminal (rate, heading, scans, pose, map, every service's health,
// link loss and latency), writes map and trajectory snapshots (key 's', SIGUSR1, and at exit), and
// serves Foxglove on ws://127.0.0.1:8765. Exit 0 after SIGINT/SIGTERM/'q', 2 on a usage or
// configuration error, 1 on a runtime failure (e.g. the Foxglove port is taken).
#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/ground/config.hpp"
#include "ground_node.hpp"

int main(int argc, char** argv) {
  using namespace flydar;
  return cli::guarded_main("flydar-ground", [&] {
    ground::GroundConfig config;
    if (const auto path = cli::find_config_path(argc, argv)) {
      ConfigMap map = ConfigMap::load_file(*path);
      ground::load_config(map, config);
    }
    CLI::App app{"flydar-ground: live view, snapshots and a Foxglove WebSocket server for the Flydar topics"};
    cli::CommonOptions common;
    cli::add_common(app, common);
    int port = config.foxglove.port;
    app.add_flag("--best-effort", config.best_effort, "Best-effort readers for the high-rate streams (lossy links)");
    app.add_option("--foxglove-port", port, "Foxglove WebSocket port (0 = off)")->check(CLI::Range(0, 65535))->capture_default_str();
    app.add_option("--foxglove-bind", config.foxglove.bind_address, "Address the Foxglove server listens on")->capture_default_str();
    app.add_option("--snapshot-dir", config.snapshot_dir, "Folder for map and trajectory snapshots")->capture_default_str();
    app.add_flag("!--no-exit-snapshot", config.snapshot_at_exit, "Write no snapshot at exit");
    std::string view = "auto";
    app.add_option("--view", view, "auto (screen on a terminal, status lines otherwise) | full | status | none")
        ->check(CLI::IsMember({"auto", "full", "status", "none"}))
        ->capture_default_str();
    app.add_option("--stale-after-s", config.model.stale_after_s, "A service without Health for this long is stale")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--duration-s", config.duration_s, "Exit after this many seconds (0 = run until stopped)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    config.foxglove.port = static_cast<std::uint16_t>(port);
    if (app.count("--view")) {
      config.view = view == "full" ? ground::ViewMode::Full
                    : view == "status" ? ground::ViewMode::Status
                    : view == "none" ? ground::ViewMode::None
                                     : ground::ViewMode::Auto;
    }
    ground::GroundNode node(config, common);
    return node.run();
  });
}
