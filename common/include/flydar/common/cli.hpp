#pragma once
// Command-line conventions shared by every flydar-<part> executable.
//
//   flydar-x [--config FILE.yaml] [--log-level LEVEL] [--dds-profile FILE.xml] [flags...]
//
// Flags override the YAML file: a node first finds --config (find_config_path), loads the YAML into
// its configuration struct, then binds its flags to that struct's fields and parses argv (so --help
// shows the effective values). Exit codes: 0 success, 2 usage or configuration error (the message
// names the flag, file or key), 1 runtime failure.
#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>

namespace flydar::cli {

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitUsage = 2;

struct CommonOptions {
  std::string config_path;   // --config
  std::string log_level;     // --log-level (else FLYDAR_LOG_LEVEL, else info)
  std::string dds_profile;   // --dds-profile (else FASTRTPS_DEFAULT_PROFILES_FILE)
};

// Scans argv for "--config FILE" / "--config=FILE" without parsing anything else.
std::optional<std::string> find_config_path(int argc, const char* const* argv);

// Adds --config, --log-level and (if with_dds) --dds-profile.
void add_common(CLI::App& app, CommonOptions& options, bool with_dds = true);

// Parses argv. --help: prints the help and returns 0; a parse error: prints it and returns 2;
// otherwise returns nullopt and the program goes on:  if (auto rc = cli::parse(app, argc, argv)) return *rc;
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);

// Runs `body` and turns exceptions into the project's exit codes, printing a one-line reason:
// CLI::ParseError (help -> 0, else 2), ConfigError and UsageError -> 2, anything else -> 1.
int guarded_main(const std::string& program, const std::function<int()>& body);

// A usage error detected after parsing (bad combination of flags, unreadable input file...).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace flydar::cli
