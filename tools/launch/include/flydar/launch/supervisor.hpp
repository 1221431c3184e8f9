#pragma once
// Runs a service set: starts each service in dependency order as its own process group, prefixes
// and collects its output ("[name] line" on the terminal, raw lines in LOG_DIR/<log>), restarts it
// after a crash with the back-off of restart.hpp, and stops everything cleanly (SIGTERM to every
// process group, SIGKILL after the grace period) on SIGINT/SIGTERM (flydar::shutdown), at the end
// of --duration, when a `stop_set_on_exit` service ends, or when nothing is left to run.
// Single-threaded: one poll() loop over the children's pipes; no DDS.
#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "flydar/launch/service_set.hpp"

namespace flydar::launch {

struct SupervisorOptions {
  std::string log_dir;          // created if missing; per-service logs, launch.log, rendered profiles
  double duration_s = 0.0;      // > 0: stop everything after this long
  std::string bin_dir;          // bare executable names are looked up here first, then in PATH
  std::ostream* terminal = nullptr;  // prefixed output (nullptr: std::cout)
};

enum class ServiceState { Pending, Running, BackingOff, Exited, Failed, GaveUp, Blocked, Stopped, Killed };
const char* to_string(ServiceState state);

struct ServiceReport {
  std::string name;
  int starts = 0;
  int restarts = 0;
  std::string last_exit;  // "exit 0", "signal 15 (TERM)", "" if never ran
  ServiceState state = ServiceState::Pending;
  double run_s = 0.0;     // total time running
};

struct RunReport {
  std::string set_name;
  double elapsed_s = 0.0;
  std::string stop_reason;  // "signal SIGINT", "duration 10 s", "all services ended", "<name> ended"
  std::vector<ServiceReport> services;
  // 0 if every service ended cleanly or was stopped by the launcher; 1 otherwise.
  int exit_code() const;
};

// Where a set's executable runs from: a path (with '/') as is, a bare name from bin_dir, then PATH.
// Empty if it cannot be found or is not executable.
std::string resolve_executable(const std::string& executable, const std::string& bin_dir);

// Renders a profile template (expand_xml in expand.hpp) to `out_path`; ExpandError / std::runtime_error on failure.
void render_template(const std::string& template_path, const Lookup& lookup, const std::string& out_path);

class Supervisor {
 public:
  Supervisor(ServiceSet set, SupervisorOptions options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Prepares the log folder and profiles, then runs until the set stops. Throws ConfigError before
  // starting anything if an executable is missing or a profile cannot be rendered.
  RunReport run();
  // Asks run() to stop (any thread).
  void request_stop() { stop_requested_ = true; }

 private:
  struct Child;
  void prepare();
  void start(Child& c, std::int64_t now);
  void reap(std::int64_t now);
  void pump(int timeout_ms);
  void begin_stop(const std::string& reason, std::int64_t now);
  bool dependencies_ready(const Child& c, std::int64_t now) const;
  void say(const std::string& line);
  void emit(Child& c, std::string_view line);

  ServiceSet set_;
  SupervisorOptions options_;
  std::vector<Child*> children_;
  std::atomic<bool> stop_requested_{false};
  bool stopping_ = false;
  std::string stop_reason_;
  int launch_log_fd_ = -1;
};

// The summary table printed at exit.
std::string format_summary(const RunReport& report);

}  // namespace flydar::launch
