#pragma once
// Child processes for integration tests: spawn an executable with arguments and extra
// environment, capture its stdout/stderr to files, wait with a deadline, signal it, read its
// output. Never leaves a child behind (the destructor kills and reaps it).
#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flydar::testing {

class ChildProcess {
 public:
  // Starts `exe` with `args`; `env` entries are added to (or replace in) the current environment.
  ChildProcess(const std::string& exe, const std::vector<std::string>& args,
               const std::map<std::string, std::string>& env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // Waits for exit; the exit code (128 + signal if killed by one), or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  // Sends SIGTERM, waits up to `grace`, then SIGKILL; returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  std::string stdout_text() const;
  std::string stderr_text() const;
  // Waits until stdout contains `needle`; false on timeout or exit.
  bool wait_for_output(const std::string& needle, std::chrono::milliseconds timeout);
  // The same for stderr (where the services log).
  bool wait_for_stderr(const std::string& needle, std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string out_path_, err_path_;
};

// build/bin/<name> (tests run with the build dir as working directory; FLYDAR_BINARY_DIR wins).
std::string bin_path(const std::string& name);
// A DDS domain id unique to this test process (100..219, claimed with a lock file in the temporary
// directory for the life of the process), so concurrent tests never interfere.
int unique_domain();
// A fresh temporary directory for this test (removed by the caller or left for inspection).
std::string temp_dir(const std::string& tag);

}  // namespace flydar::testing
