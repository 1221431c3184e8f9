#include "flydar/launch/restart.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>

#include "flydar/common/time.hpp"

namespace flydar::launch {

std::string ExitStatus::describe() const {
  if (!signaled) return "exit " + std::to_string(code);
  const char* abbrev = sigabbrev_np(code);
  return "signal " + std::to_string(code) + (abbrev ? std::string(" (") + abbrev + ")" : std::string());
}

RestartTracker::RestartTracker(RestartPolicy policy) : policy_(policy) {}

RestartDecision RestartTracker::on_exit(std::int64_t started_ns, std::int64_t now_ns, const ExitStatus& status) {
  RestartDecision d;
  if (gave_up_) {
    d.reason = "already given up";
    return d;
  }
  if (policy_.mode == RestartMode::Never) {
    d.reason = status.success() ? "clean exit" : "failed (restart: never)";
    return d;
  }
  if (policy_.mode == RestartMode::OnFailure && status.success()) {
    d.reason = "clean exit";
    return d;
  }
  if (ns_to_s(now_ns - started_ns) >= policy_.healthy_run_s) consecutive_ = 0;
  if (consecutive_ >= policy_.max_restarts) {
    gave_up_ = true;
    d.reason = "gave up after " + std::to_string(consecutive_) + " consecutive restarts";
    return d;
  }
  ++consecutive_;
  ++restarts_;
  const double delay_s = std::min(policy_.backoff_max_s,
                                  policy_.backoff_initial_s * std::pow(policy_.backoff_factor, consecutive_ - 1));
  d.restart = true;
  d.delay_ns = s_to_ns(std::max(0.0, delay_s));
  char buf[96];
  std::snprintf(buf, sizeof buf, "restart %d of %d in %.2f s", consecutive_, policy_.max_restarts, delay_s);
  d.reason = buf;
  return d;
}

bool parse_restart_mode(const std::string& text, RestartMode& out) {
  if (text == "never") out = RestartMode::Never;
  else if (text == "on-failure") out = RestartMode::OnFailure;
  else if (text == "always") out = RestartMode::Always;
  else return false;
  return true;
}

const char* to_string(RestartMode mode) {
  switch (mode) {
    case RestartMode::Never: return "never";
    case RestartMode::OnFailure: return "on-failure";
    case RestartMode::Always: return "always";
  }
  return "?";
}

}  // namespace flydar::launch
