// flydar-launch: runs a service set (deploy/sets/*.yaml) on this host.
//
//   flydar-launch SET.yaml [--log-dir DIR] [--duration S] [--check] [--log-level L] [--config F]
//   flydar-launch render TEMPLATE [--output FILE] [--service NAME] [--set NAME=VALUE ...]
//
// See flydar/launch/supervisor.hpp for what running means, service_set.hpp for the set format.
// `render` expands a Fast DDS profile template (deploy/dds/*.xml with ${...}) once, e.g. for a
// process started by hand. Exit: 0 every service ended cleanly or was stopped, 1 one failed / gave
// up / had to be killed, 2 usage or set error (naming file, key and line).
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/common/log.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/launch/service_set.hpp"
#include "flydar/launch/supervisor.hpp"

namespace flydar::launch {
namespace {

std::string own_folder() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

void print_plan(const ServiceSet& set, const std::string& bin_dir) {
  std::cout << "set '" << set.name << "' (" << set.file << "), start order:\n";
  for (const auto& s : set.services) {
    const std::string exe = resolve_executable(s.executable, bin_dir);
    std::cout << "  " << s.name << ": " << (exe.empty() ? s.executable + " (NOT FOUND)" : exe);
    for (const auto& a : s.args) std::cout << " " << a;
    std::cout << "\n    restart " << to_string(s.restart.mode) << ", max " << s.restart.max_restarts
              << " consecutive, back-off " << s.restart.backoff_initial_s << " s x" << s.restart.backoff_factor
              << " up to " << s.restart.backoff_max_s << " s; log " << s.log_file;
    if (!s.after.empty()) {
      std::cout << "; after";
      for (const auto& d : s.after) std::cout << " " << d;
    }
    std::cout << "\n";
  }
  for (const auto& d : set.disabled) std::cout << "  " << d << ": disabled\n";
  if (!set.dds_profile_template.empty()) std::cout << "DDS profile template: " << set.dds_profile_template << "\n";
}

int main_impl(int argc, char** argv) {
  CLI::App app{"Start a Flydar service set: prefixed logs, restarts with back-off, clean stop", "flydar-launch"};
  cli::CommonOptions common;
  cli::add_common(app, common, /*with_dds=*/false);
  std::string set_path, log_dir;
  double duration_s = 0;
  bool check = false;
  // Optional YAML with the defaults of the flags below (keys log_dir, duration_s); flags win.
  if (const auto config = cli::find_config_path(argc, argv)) {
    ConfigMap c = ConfigMap::load_file(*config);
    c.get("log_dir", log_dir).get("duration_s", duration_s, 0.0, 1e9);
    c.finish();
  }
  app.add_option("set", set_path, "Service set YAML file (deploy/sets/...)");
  app.add_option("--log-dir", log_dir, "Folder for per-service logs and rendered profiles (default flydar-logs/<set file name>)");
  app.add_option("--duration", duration_s, "Stop the set after S seconds (default: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--check", check, "Validate the set and print the start plan; start nothing");

  std::string tpl, output, service;
  std::vector<std::string> sets;
  auto* render = app.add_subcommand("render", "Expand a DDS profile template (${NAME}, ${NAME:-default})");
  render->add_option("template", tpl, "Template file")->required()->check(CLI::ExistingFile);
  render->add_option("-o,--output", output, "Output file (default: standard output)");
  render->add_option("--service", service, "Sets FLYDAR_SERVICE (the DDS Security identity)");
  render->add_option("--set", sets, "NAME=VALUE (before the environment)");
  if (auto rc = cli::parse(app, argc, argv)) return *rc;
  // --log-level goes to the services (unless a set's env gives them their own).
  if (!common.log_level.empty()) {
    try {
      log::parse_level(common.log_level);
    } catch (const std::invalid_argument&) {
      throw cli::UsageError("--log-level: unknown level '" + common.log_level + "'");
    }
    ::setenv("FLYDAR_LOG_LEVEL", common.log_level.c_str(), 1);
  }

  if (*render) {
    std::vector<std::pair<std::string, std::string>> vars;
    if (!service.empty()) vars.emplace_back("FLYDAR_SERVICE", service);
    for (const auto& s : sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) throw cli::UsageError("--set '" + s + "': expected NAME=VALUE");
      vars.emplace_back(s.substr(0, eq), s.substr(eq + 1));
    }
    try {
      render_template(tpl, chain(vars, environment_lookup), output.empty() ? "/dev/stdout" : output);
    } catch (const ExpandError& e) {
      throw cli::UsageError(e.what());
    }
    return cli::kExitOk;
  }
  if (set_path.empty()) throw cli::UsageError("a service set file is required (see --help)");
  const std::string bin_dir = own_folder();
  if (log_dir.empty()) log_dir = "flydar-logs/" + std::filesystem::path(set_path).stem().string();
  log_dir = std::filesystem::absolute(log_dir).lexically_normal().string();
  const Lookup extra = chain({{"BIN_DIR", bin_dir}, {"LOG_DIR", log_dir}}, {});
  ServiceSet set = load_service_set(set_path, extra);
  if (check) {
    print_plan(set, bin_dir);
    return cli::kExitOk;
  }
  shutdown::install();
  SupervisorOptions options;
  options.log_dir = log_dir;
  options.duration_s = duration_s;
  options.bin_dir = bin_dir;
  Supervisor supervisor(std::move(set), options);
  return supervisor.run().exit_code();
}

}  // namespace
}  // namespace flydar::launch

int main(int argc, char** argv) {
  return flydar::cli::guarded_main("flydar-launch", [&] { return flydar::launch::main_impl(argc, argv); });
}
