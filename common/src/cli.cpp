#include "flydar/common/cli.hpp"

#include <spdlog/spdlog.h>

#include <cstring>
#include <iostream>

#include "flydar/common/config.hpp"

namespace flydar::cli {

std::optional<std::string> find_config_path(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--config") == 0 && i + 1 < argc) return std::string(argv[i + 1]);
    if (std::strncmp(argv[i], "--config=", 9) == 0) return std::string(argv[i] + 9);
  }
  return std::nullopt;
}

void add_common(CLI::App& app, CommonOptions& options, bool with_dds) {
  app.add_option("--config", options.config_path, "YAML configuration file (flags override it)");
  app.add_option("--log-level", options.log_level,
                 "trace|debug|info|warn|error|critical|off (default: FLYDAR_LOG_LEVEL or info)");
  if (with_dds) {
    app.add_option("--dds-profile", options.dds_profile,
                   "Fast DDS XML profiles file (default: FASTRTPS_DEFAULT_PROFILES_FILE)");
  }
  app.set_help_flag("-h,--help", "Print this help and exit");
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

int guarded_main(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return kExitOk;
    std::cerr << program << ": " << e.what() << "\n" << "Run with --help for usage.\n";
    return kExitUsage;
  } catch (const ConfigError& e) {
    std::cerr << program << ": configuration error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return kExitRuntime;
  }
}

}  // namespace flydar::cli
