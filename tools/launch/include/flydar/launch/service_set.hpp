#pragma once
// A service set: the processes one host runs (deploy/sets/*.yaml), in one YAML format.
//
//   name: onboard
//   vars:                          # defaults for ${...}; the environment wins over them
//     FLYDAR_IMU_DEVICE: serial:///dev/ttyACM0:921600
//   dds:
//     profile_template: ../dds/lan.xml   # rendered per service (FLYDAR_SERVICE = its identity)
//   stop_grace_s: 5                # SIGTERM, then SIGKILL after this long
//   services:                      # started in dependency order, ties in file order
//     rate-estimator:
//       executable: flydar-rate-estimator   # bare name: next to flydar-launch, then PATH
//       args: [--method, own]
//       env: {FLYDAR_LOG_LEVEL: info}
//       after: [imu-gateway]       # start once these have run for their ready_s
//       ready_s: 0.5
//       restart: on-failure        # never | on-failure | always
//       max_restarts: 5            # consecutive, see restart.hpp
//       backoff_initial_s: 0.5
//       backoff_max_s: 30
//       healthy_run_s: 30
//       log: rate-estimator.log    # in the log folder (default NAME.log)
//       identity: rate-estimator   # DDS Security identity (default NAME)
//       use_dds_profile: true      # false: no profile for this process (e.g. the discovery server)
//       stop_set_on_exit: false    # true: when it ends for good, stop the whole set (a finite run)
//       enabled: true              # may be "${VAR:-false}"
//
// Strings (executable, args, env values, log, enabled, profile_template) are expanded with
// ${NAME} / ${NAME:-default} (expand.hpp) from: SET_DIR (the set file's folder), SET_NAME,
// SERVICE, FLYDAR_SERVICE (the identity), the caller's variables (the launcher adds BIN_DIR and
// LOG_DIR), the environment, then `vars`. Every error is a ConfigError naming file, key and line.
#include <string>
#include <utility>
#include <vector>

#include "flydar/launch/expand.hpp"
#include "flydar/launch/restart.hpp"

namespace flydar::launch {

struct ServiceSpec {
  std::string name;
  std::string executable;                                   // expanded, not yet resolved
  std::vector<std::string> args;                            // expanded
  std::vector<std::pair<std::string, std::string>> env;     // expanded values, file order
  std::string identity;                                     // default: name
  std::vector<std::string> after;                           // enabled dependencies only
  double ready_s = 0.5;
  RestartPolicy restart;
  std::string log_file;                                     // default: NAME.log
  bool use_dds_profile = true;
  bool stop_set_on_exit = false;
  double stop_grace_s = 0;                                  // 0: the set's
};

struct ServiceSet {
  std::string name;
  std::string file;
  std::string dir;                      // folder of the file (SET_DIR)
  std::string dds_profile_template;     // absolute or relative to cwd; empty: none
  double stop_grace_s = 5.0;
  std::vector<ServiceSpec> services;    // enabled services in start order
  std::vector<std::string> disabled;    // names of services with enabled: false
};

// Loads and validates a set file. `extra` supplies variables before the environment (may be empty).
ServiceSet load_service_set(const std::string& path, const Lookup& extra = {});
// As load_service_set on text; `set_dir` resolves relative paths.
ServiceSet parse_service_set(const std::string& yaml_text, const std::string& source_name,
                             const std::string& set_dir, const Lookup& extra = {});

// Looks up `name` in `vars` (a list of name/value pairs), else in `next`.
Lookup chain(std::vector<std::pair<std::string, std::string>> vars, Lookup next);

}  // namespace flydar::launch
