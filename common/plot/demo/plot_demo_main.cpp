// flydar-plot-demo: writes an example figure and an example map so reviewers can see what the
// plotting library draws.
//
//   flydar-plot-demo [--output DIR]   -> DIR/plot_demo_figure.png, DIR/plot_demo_map.png
#include <filesystem>
#include <string>

#include "demo_pictures.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/log.hpp"

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-plot-demo", [&] {
    CLI::App app{"Writes an example figure and an example occupancy map (PNG) drawn by flydar_plot."};
    std::string output = ".";
    std::string log_level;
    app.add_option("--output,-o", output, "Folder for plot_demo_figure.png and plot_demo_map.png")
        ->capture_default_str();
    app.add_option("--log-level", log_level, "trace|debug|info|warn|error|critical|off");
    if (auto rc = flydar::cli::parse(app, argc, argv)) return *rc;
    flydar::log::init("plot-demo", log_level);

    std::error_code ec;
    std::filesystem::create_directories(output, ec);
    if (ec) throw flydar::cli::UsageError("cannot create output folder " + output + ": " + ec.message());
    const std::string figure_path = (std::filesystem::path(output) / "plot_demo_figure.png").string();
    const std::string map_path = (std::filesystem::path(output) / "plot_demo_map.png").string();
    if (auto st = flydar::plot::demo::rate_figure().save_png(figure_path); !st) {
      spdlog::error("{}", st.error);
      return flydar::cli::kExitRuntime;
    }
    spdlog::info("wrote {}", figure_path);
    if (auto st = flydar::plot::demo::room_map().save_png(map_path); !st) {
      spdlog::error("{}", st.error);
      return flydar::cli::kExitRuntime;
    }
    spdlog::info("wrote {}", map_path);
    return flydar::cli::kExitOk;
  });
}
