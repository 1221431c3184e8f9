#include "flydar/launch/supervisor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "flydar/common/config.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/launch/line_splitter.hpp"

extern char** environ;

namespace flydar::launch {
namespace fs = std::filesystem;

const char* to_string(ServiceState state) {
  switch (state) {
    case ServiceState::Pending: return "pending";
    case ServiceState::Running: return "running";
    case ServiceState::BackingOff: return "backing-off";
    case ServiceState::Exited: return "exited";
    case ServiceState::Failed: return "failed";
    case ServiceState::GaveUp: return "gave-up";
    case ServiceState::Blocked: return "blocked";
    case ServiceState::Stopped: return "stopped";
    case ServiceState::Killed: return "killed";
  }
  return "?";
}

int RunReport::exit_code() const {
  for (const auto& s : services) {
    switch (s.state) {
      case ServiceState::Failed:
      case ServiceState::GaveUp:
      case ServiceState::Blocked:
      case ServiceState::Killed: return 1;
      default: break;
    }
  }
  return 0;
}

std::string resolve_executable(const std::string& executable, const std::string& bin_dir) {
  auto runnable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (executable.find('/') != std::string::npos) return runnable(executable) ? executable : "";
  if (!bin_dir.empty() && runnable(fs::path(bin_dir) / executable)) return (fs::path(bin_dir) / executable).string();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && runnable(fs::path(dir) / executable)) return (fs::path(dir) / executable).string();
  }
  return "";
}

void render_template(const std::string& template_path, const Lookup& lookup, const std::string& out_path) {
  std::ifstream in(template_path);
  if (!in) throw std::runtime_error("cannot read profile template " + template_path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text;
  try {
    text = expand_xml(ss.str(), lookup);
  } catch (const ExpandError& e) {
    throw ExpandError(template_path + ": " + e.what());
  }
  // Files a profile points at (DDS Security certificates, keys, signed documents) must exist:
  // otherwise every service would fail later with Fast DDS's bare "cannot create participant".
  for (std::size_t at = text.find("<value>file://"); at != std::string::npos; at = text.find("<value>file://", at + 1)) {
    const std::size_t start = at + 14, end = text.find("</value>", start);
    if (end == std::string::npos) break;
    const std::string file = text.substr(start, end - start);
    if (!fs::exists(file)) {
      throw std::runtime_error(template_path + " refers to " + file +
                               ", which does not exist (DDS Security material: make it with "
                               "deploy/security/make-security.sh DIR and set FLYDAR_SECURITY_DIR=DIR, or use "
                               "deploy/dds/lan.xml for no security)");
    }
  }
  std::error_code ec;
  if (fs::path(out_path).has_parent_path()) fs::create_directories(fs::path(out_path).parent_path(), ec);
  std::ofstream out(out_path, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + out_path);
}

// ---- one supervised service ----
struct Supervisor::Child {
  ServiceSpec spec;
  std::string exe;
  std::vector<std::string> env;  // NAME=value, the whole environment of the child
  RestartTracker tracker;
  ServiceState state = ServiceState::Pending;
  pid_t pid = -1;
  int out_fd = -1;  // read end of the child's stdout+stderr pipe
  int log_fd = -1;
  std::int64_t started_ns = 0;
  std::int64_t restart_at_ns = 0;
  std::int64_t kill_at_ns = 0;
  bool ever_ready = false;  // has run for ready_s at least once
  bool term_sent = false;
  int starts = 0;
  double run_s = 0;
  std::string last_exit;
  std::unique_ptr<LineSplitter> splitter;

  explicit Child(ServiceSpec s) : spec(std::move(s)), tracker(spec.restart) {}
  bool alive() const { return pid > 0; }
};

namespace {

void write_all(int fd, std::string_view s) {
  while (fd >= 0 && !s.empty()) {
    const ssize_t n = ::write(fd, s.data(), s.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    s.remove_prefix(static_cast<std::size_t>(n));
  }
}

std::vector<std::string> merged_environment(const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(extra.begin(), extra.end(), [&](const auto& kv) { return kv.first == name; });
    if (!replaced) env.push_back(entry);
  }
  for (const auto& [k, v] : extra) env.push_back(k + "=" + v);
  return env;
}

int open_log(const std::string& path) {
  return ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
}

}  // namespace

Supervisor::Supervisor(ServiceSet set, SupervisorOptions options) : set_(std::move(set)), options_(std::move(options)) {
  if (!options_.terminal) options_.terminal = &std::cout;
  for (const auto& s : set_.services) children_.push_back(new Child(s));
}

Supervisor::~Supervisor() {
  for (Child* c : children_) {
    if (c->alive()) {
      ::kill(-c->pid, SIGKILL);
      ::waitpid(c->pid, nullptr, 0);
    }
    if (c->out_fd >= 0) ::close(c->out_fd);
    if (c->log_fd >= 0) ::close(c->log_fd);
    delete c;
  }
  if (launch_log_fd_ >= 0) ::close(launch_log_fd_);
}

void Supervisor::say(const std::string& line) {
  *options_.terminal << "[launch] " << line << "\n" << std::flush;
  write_all(launch_log_fd_, format_utc(host_now_ns()) + " " + line + "\n");
}

void Supervisor::emit(Child& c, std::string_view line) {
  std::string out;
  out.reserve(line.size() + c.spec.name.size() + 4);
  out.append("[").append(c.spec.name).append("] ").append(line).append("\n");
  *options_.terminal << out << std::flush;
  write_all(c.log_fd, std::string(line) + "\n");
}

void Supervisor::prepare() {
  if (options_.log_dir.empty()) options_.log_dir = "flydar-logs/" + set_.name;
  std::error_code ec;
  fs::create_directories(options_.log_dir, ec);
  if (ec) throw ConfigError(options_.log_dir, "", 0, "cannot create the log folder: " + ec.message());
  launch_log_fd_ = open_log((fs::path(options_.log_dir) / "launch.log").string());
  if (launch_log_fd_ < 0) throw ConfigError(options_.log_dir, "", 0, "cannot write launch.log: " + std::string(std::strerror(errno)));

  const Lookup base = chain({{"LOG_DIR", options_.log_dir}, {"BIN_DIR", options_.bin_dir}, {"SET_DIR", set_.dir},
                             {"SET_NAME", set_.name}},
                            environment_lookup);
  for (Child* c : children_) {
    c->exe = resolve_executable(c->spec.executable, options_.bin_dir);
    if (c->exe.empty())
      throw ConfigError(set_.file, "services." + c->spec.name + ".executable", 0,
                        "'" + c->spec.executable + "' not found (looked in " +
                            (options_.bin_dir.empty() ? std::string() : options_.bin_dir + " and ") + "PATH)");
    std::vector<std::pair<std::string, std::string>> env = c->spec.env;
    env.emplace_back("FLYDAR_SERVICE", c->spec.identity);
    if (!set_.dds_profile_template.empty() && c->spec.use_dds_profile) {
      const std::string out = (fs::path(options_.log_dir) / "dds" / (c->spec.name + ".xml")).string();
      try {
        render_template(set_.dds_profile_template,
                        chain({{"SERVICE", c->spec.name}, {"FLYDAR_SERVICE", c->spec.identity}}, chain(c->spec.env, base)),
                        out);
      } catch (const std::exception& e) {
        throw ConfigError(set_.file, "dds.profile_template", 0, std::string(e.what()) + " (service " + c->spec.name + ")");
      }
      env.emplace_back("FASTRTPS_DEFAULT_PROFILES_FILE", fs::absolute(out).string());
    }
    c->env = merged_environment(env);
    c->log_fd = open_log((fs::path(options_.log_dir) / c->spec.log_file).string());
    if (c->log_fd < 0)
      throw ConfigError(set_.file, "services." + c->spec.name + ".log", 0,
                        "cannot write " + c->spec.log_file + ": " + std::strerror(errno));
  }
}

void Supervisor::start(Child& c, std::int64_t now) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::vector<char*> argv;
  std::string exe = c.exe;
  argv.push_back(exe.data());
  std::vector<std::string> args = c.spec.args;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (auto& e : c.env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // Child: own process group (the launcher signals the whole group), dies with the launcher,
    // default signal dispositions and an empty mask, stdout+stderr into the pipe.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP}) ::signal(s, SIG_DFL);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execve(argv[0], argv.data(), envp.data());
    const std::string msg = std::string("cannot execute ") + argv[0] + ": " + std::strerror(errno) + "\n";
    write_all(STDOUT_FILENO, msg);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so a signal sent right away reaches the group
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  if (c.out_fd >= 0) ::close(c.out_fd);
  c.out_fd = fds[0];
  c.splitter = std::make_unique<LineSplitter>([this, &c](std::string_view line) { emit(c, line); });
  c.pid = pid;
  c.state = ServiceState::Running;
  c.started_ns = now;
  c.term_sent = false;
  ++c.starts;
  write_all(c.log_fd, "---- " + format_utc(host_now_ns()) + " start " + std::to_string(c.starts) + " pid " +
                          std::to_string(pid) + ": " + c.exe + " ----\n");
  std::string cmd = c.exe;
  for (const auto& a : c.spec.args) cmd += " " + a;
  say("started " + c.spec.name + " (pid " + std::to_string(pid) + (c.starts > 1 ? ", start " + std::to_string(c.starts) : "") +
      "): " + cmd);
}

bool Supervisor::dependencies_ready(const Child& c, std::int64_t now) const {
  for (const auto& dep : c.spec.after) {
    const auto it = std::find_if(children_.begin(), children_.end(), [&](const Child* x) { return x->spec.name == dep; });
    if (it == children_.end()) continue;
    const Child& d = **it;
    const bool ready = d.ever_ready || d.state == ServiceState::Exited ||
                       (d.state == ServiceState::Running && ns_to_s(now - d.started_ns) >= d.spec.ready_s);
    if (!ready) return false;
  }
  return true;
}

void Supervisor::pump(int timeout_ms) {
  std::vector<pollfd> fds;
  std::vector<Child*> who;
  for (Child* c : children_) {
    if (c->out_fd >= 0) {
      fds.push_back({c->out_fd, POLLIN, 0});
      who.push_back(c);
    }
  }
  const int n = ::poll(fds.data(), fds.size(), timeout_ms);
  if (n <= 0) return;
  char buf[8192];
  for (std::size_t i = 0; i < fds.size(); ++i) {
    if (!fds[i].revents) continue;
    Child& c = *who[i];
    for (;;) {
      const ssize_t r = ::read(c.out_fd, buf, sizeof buf);
      if (r > 0) {
        c.splitter->feed(std::string_view(buf, static_cast<std::size_t>(r)));
        if (r < static_cast<ssize_t>(sizeof buf)) break;
        continue;
      }
      if (r < 0 && (errno == EINTR)) continue;
      if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      // EOF (every writer closed, grandchildren included) or error.
      c.splitter->flush();
      ::close(c.out_fd);
      c.out_fd = -1;
      break;
    }
  }
}

void Supervisor::reap(std::int64_t now) {
  for (;;) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return;
    const auto it = std::find_if(children_.begin(), children_.end(), [&](const Child* x) { return x->pid == pid; });
    if (it == children_.end()) continue;
    Child& c = **it;
    // Whatever the process wrote before it died is still in the pipe: take it now.
    pump(0);
    if (c.splitter) c.splitter->flush();
    const ExitStatus st{WIFSIGNALED(status), WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status)};
    ::kill(-pid, SIGKILL);  // nothing of the group outlives its leader
    c.pid = -1;
    c.run_s += ns_to_s(now - c.started_ns);
    if (ns_to_s(now - c.started_ns) >= c.spec.ready_s) c.ever_ready = true;
    c.last_exit = st.describe();
    write_all(c.log_fd, "---- " + format_utc(host_now_ns()) + " ended: " + c.last_exit + " ----\n");
    if (stopping_ && c.term_sent) {
      const bool killed = st.signaled && st.code == SIGKILL;
      c.state = killed ? ServiceState::Killed : ServiceState::Stopped;
      say(c.spec.name + " " + (killed ? "killed after the grace period" : "stopped") + " (" + c.last_exit + ")");
      continue;
    }
    const RestartDecision d = c.tracker.on_exit(c.started_ns, now, st);
    if (d.restart && !stopping_) {
      c.state = ServiceState::BackingOff;
      c.restart_at_ns = now + d.delay_ns;
      say(c.spec.name + " ended (" + c.last_exit + "): " + d.reason);
      continue;
    }
    if (c.tracker.gave_up()) {
      c.state = ServiceState::GaveUp;
    } else {
      c.state = st.success() ? ServiceState::Exited : ServiceState::Failed;
    }
    say(c.spec.name + " ended (" + c.last_exit + "): " + d.reason);
    if (c.spec.stop_set_on_exit && !stopping_) begin_stop(c.spec.name + " ended", now);
  }
}

void Supervisor::begin_stop(const std::string& reason, std::int64_t now) {
  stopping_ = true;
  stop_reason_ = reason;
  say("stopping (" + reason + ")");
  // Reverse start order: consumers go before their producers.
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
    Child& c = **it;
    if (c.state == ServiceState::Pending || c.state == ServiceState::BackingOff) {
      c.state = ServiceState::Stopped;
      continue;
    }
    if (!c.alive()) continue;
    ::kill(-c.pid, SIGTERM);
    c.term_sent = true;
    const double grace = c.spec.stop_grace_s > 0 ? c.spec.stop_grace_s : set_.stop_grace_s;
    c.kill_at_ns = now + s_to_ns(grace);
  }
}

RunReport Supervisor::run() {
  prepare();
  std::signal(SIGPIPE, SIG_IGN);
  const std::int64_t t0 = monotonic_now_ns();
  say("set '" + set_.name + "' from " + set_.file + ": " + std::to_string(children_.size()) + " services, logs in " +
      options_.log_dir);
  for (const auto& d : set_.disabled) say(d + " is disabled (enabled: false)");

  for (;;) {
    const std::int64_t now = monotonic_now_ns();
    if (!stopping_) {
      if (shutdown::requested()) {
        const int sig = shutdown::signal_number();
        const char* abbrev = sig > 0 ? sigabbrev_np(sig) : nullptr;
        begin_stop(abbrev ? std::string("signal SIG") + abbrev : std::string("shutdown requested"), now);
      } else if (stop_requested_) {
        begin_stop("stop requested", now);
      } else if (options_.duration_s > 0 && ns_to_s(now - t0) >= options_.duration_s) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "duration %.3g s", options_.duration_s);
        begin_stop(buf, now);
      }
    }
    if (!stopping_) {
      for (Child* c : children_) {
        if (c->state == ServiceState::Running && !c->ever_ready && ns_to_s(now - c->started_ns) >= c->spec.ready_s)
          c->ever_ready = true;
        const bool due = c->state == ServiceState::Pending ||
                         (c->state == ServiceState::BackingOff && now >= c->restart_at_ns);
        if (!due) continue;
        // A dependency that ended for good without ever becoming ready blocks its dependents.
        bool blocked = false;
        for (const auto& dep : c->spec.after) {
          for (const Child* d : children_) {
            if (d->spec.name == dep && !d->ever_ready &&
                (d->state == ServiceState::Failed || d->state == ServiceState::GaveUp || d->state == ServiceState::Blocked))
              blocked = true;
          }
        }
        if (blocked) {
          c->state = ServiceState::Blocked;
          say(c->spec.name + " not started: a dependency failed");
        } else if (dependencies_ready(*c, now)) {
          start(*c, now);
        }
      }
    }
    pump(20);
    reap(monotonic_now_ns());

    const bool any_alive = std::any_of(children_.begin(), children_.end(), [](const Child* c) { return c->alive(); });
    if (stopping_) {
      const std::int64_t t = monotonic_now_ns();
      for (Child* c : children_) {
        if (c->alive() && t >= c->kill_at_ns) {
          ::kill(-c->pid, SIGKILL);
          c->kill_at_ns = t + s_to_ns(3600);
        }
      }
      if (!any_alive) break;
    } else {
      const bool any_waiting = std::any_of(children_.begin(), children_.end(), [](const Child* c) {
        return c->state == ServiceState::Pending || c->state == ServiceState::BackingOff;
      });
      if (!any_alive && !any_waiting) {
        stop_reason_ = "all services ended";
        break;
      }
    }
  }
  // Drain what is left in the pipes (grandchildren may still hold them: do not wait for EOF).
  pump(0);
  for (Child* c : children_) {
    if (c->splitter) c->splitter->flush();
  }

  RunReport r;
  r.set_name = set_.name;
  r.elapsed_s = ns_to_s(monotonic_now_ns() - t0);
  r.stop_reason = stop_reason_;
  for (const Child* c : children_) {
    r.services.push_back({c->spec.name, c->starts, c->tracker.restarts(), c->last_exit, c->state, c->run_s});
  }
  const std::string summary = format_summary(r);
  *options_.terminal << summary << std::flush;
  write_all(launch_log_fd_, summary);
  return r;
}

std::string format_summary(const RunReport& report) {
  std::size_t w = 7;
  for (const auto& s : report.services) w = std::max(w, s.name.size());
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "flydar-launch: set '%s' ran %.1f s, ended: %s\n", report.set_name.c_str(),
                report.elapsed_s, report.stop_reason.c_str());
  out << line;
  std::snprintf(line, sizeof line, "  %-*s  %6s  %8s  %9s  %-18s  %s\n", static_cast<int>(w), "service", "starts",
                "restarts", "running_s", "last exit", "state");
  out << line;
  for (const auto& s : report.services) {
    std::snprintf(line, sizeof line, "  %-*s  %6d  %8d  %9.1f  %-18s  %s\n", static_cast<int>(w), s.name.c_str(), s.starts,
                  s.restarts, s.run_s, s.last_exit.empty() ? "-" : s.last_exit.c_str(), to_string(s.state));
    out << line;
  }
  out << "flydar-launch: " << (report.exit_code() == 0 ? "ok" : "FAILED (a service failed, gave up or had to be killed)")
      << "\n";
  return out.str();
}

}  // namespace flydar::launch
