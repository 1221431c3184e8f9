#pragma once
// Restart policy of one supervised service: when to restart it after it exits, and after how long.
//
// Exponential back-off (as init systems and process supervisors do): the k-th consecutive restart
// waits backoff_initial_s * backoff_factor^(k-1), capped at backoff_max_s. A run that lasted at
// least healthy_run_s counts as healthy and resets k, so a service that crashes once an hour keeps
// being restarted while one that crashes at start-up gives up after max_restarts consecutive
// restarts. Every restart is counted. Pure: it is handed the times and never reads a clock.
#include <cstdint>
#include <string>

namespace flydar::launch {

enum class RestartMode {
  Never,      // run once
  OnFailure,  // restart after a non-zero exit or a signal; a clean exit (0) ends the service
  Always,     // restart after any exit
};

struct RestartPolicy {
  RestartMode mode = RestartMode::OnFailure;
  int max_restarts = 5;           // consecutive restarts without a healthy run before giving up
  double backoff_initial_s = 0.5;
  double backoff_factor = 2.0;
  double backoff_max_s = 30.0;
  double healthy_run_s = 30.0;    // a run at least this long resets the back-off
};

// How a process ended (from waitpid).
struct ExitStatus {
  bool signaled = false;  // killed by a signal
  int code = 0;           // exit code, or the signal number if signaled
  bool success() const { return !signaled && code == 0; }
  std::string describe() const;  // "exit 0", "exit 3", "signal 9 (KILL)"
};

struct RestartDecision {
  bool restart = false;
  std::int64_t delay_ns = 0;  // wait this long before starting again
  std::string reason;          // "restart 2 in 1.0 s", "clean exit", "gave up after 5 restarts" ...
};

class RestartTracker {
 public:
  explicit RestartTracker(RestartPolicy policy = {});
  // The service exited at `now_ns` after starting at `started_ns`.
  RestartDecision on_exit(std::int64_t started_ns, std::int64_t now_ns, const ExitStatus& status);

  int restarts() const { return restarts_; }             // total, over the whole run
  int consecutive() const { return consecutive_; }        // since the last healthy run
  bool gave_up() const { return gave_up_; }
  const RestartPolicy& policy() const { return policy_; }

 private:
  RestartPolicy policy_;
  int restarts_ = 0;
  int consecutive_ = 0;
  bool gave_up_ = false;
};

// Parses never | on-failure | always; nullopt-like false on anything else.
bool parse_restart_mode(const std::string& text, RestartMode& out);
const char* to_string(RestartMode mode);

}  // namespace flydar::launch
