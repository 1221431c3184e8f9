// Soak benchmark: the whole onboard pipeline at real rates for a long time. flydar-sim hovers at
// 5.8 Hz emitting a 1 kHz MAVLink IMU stream over UDP and 16,000 RPLIDAR samples/s on a pty;
// flydar-imu-gateway, flydar-laser-gateway, flydar-rate-estimator and flydar-scan-assembler run
// under flydar-launch (tests/fault LiveSet). After a warm-up it measures, per service, CPU (from
// /proc/<pid>/stat) and peak RSS (VmHWM) at the start and the end of the window, and per topic
// the messages, samples/s and sequence gaps, and each service's Health drop counters.
//
// The current set runs the IMU gateway as deploy/sets/onboard.yaml does: --publish batches (one
// ImuBatch per read on flydar/imu_batch, which the rate estimator takes) every --read-period-ms 20
// (--imu-publish, --imu-read-period-ms change that, e.g. "samples" and 5 for the session-3 set).
//
// --compare runs a second, complete set at the same time on its own DDS domain with the earlier
// settings (IMU gateway: flydar/imu per sample, one read per datagram, --read-period-ms 0; laser
// gateway: 1 ms read pause; DDS Stream writers with Fast DDS's per-sample piggyback heartbeats,
// FLYDAR_DDS_PIGGYBACK_HEARTBEATS=1), so both see the same machine load, and prints their CPU
// side by side.
//
// Pass (exit 0) when: no sequence gap and no restart on any topic, no service dropped anything,
// every onboard service's peak RSS <= --max-rss-mb, their CPU together < --max-cpu-percent of one
// core (the current set; the reference set of --compare is reported, not judged). Otherwise exit
// 1 (after the tables). CTest runs a 20 s version (load-soak-short).
//
//   build/bin/bench-soak                       # 10 minutes
//   build/bin/bench-soak --duration-s 20       # the CTest version
//   build/bin/bench-soak --duration-s 120 --compare
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <thread>

#include "flydar/common/cli.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/common/time.hpp"
#include "flydar/fault/live_set.hpp"
#include "batch_monitor.hpp"
#include "proc_stats.hpp"

namespace flydar::load {
namespace {

using namespace std::chrono_literals;

struct Options {
  double duration_s = 600.0;
  double warmup_s = 10.0;
  double imu_hz = 1000.0;
  double max_rss_mb = 64.0;
  double max_cpu_percent = 10.0;
  bool quiet = false;
  bool deployed_load = false;
  bool compare = false;
  // Current set: the IMU gateway as deploy/sets/onboard.yaml runs it.
  std::string imu_publish = "batches";
  double imu_read_period_ms = 20.0;
};

// A second domain for the reference set, outside the tests' 100..219, held with an flock.
int claim_extra_domain() {
  for (int d = 220; d < 230; ++d) {
    const auto path = (std::filesystem::temp_directory_path() / ("flydar-dds-domain-" + std::to_string(d) + ".lock")).string();
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open for the process's life
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain in 220..229 for the reference set");
}

// One running set and what was measured on it.
struct Run {
  std::string name;
  fault::SetOptions options;
  std::unique_ptr<fault::TopicMonitor> monitor;
  std::unique_ptr<BatchMonitor> batches;  // when the gateway publishes flydar/imu_batch
  std::vector<std::string> topics;        // the streams this set publishes
  std::unique_ptr<fault::LiveSet> set;
  std::map<std::string, pid_t> pids;
  std::map<std::string, ProcSample> first, last;
  std::map<std::string, fault::TopicStats> t0;
  std::map<std::string, fault::TopicMonitor::HealthView> health0;
  bool died = false;
  double cpu_total = 0.0;
};

std::unique_ptr<Run> start_run(const std::string& name, int domain, const Options& o, const std::string& imu_publish,
                               std::map<std::string, std::vector<std::string>> service_args,
                               std::map<std::string, std::string> env) {
  auto r = std::make_unique<Run>();
  r->name = name;
  service_args["imu-gateway"].insert(service_args["imu-gateway"].end(), {"--publish", imu_publish});
  if (imu_publish != "batches") r->topics.push_back("flydar/imu");
  if (imu_publish != "samples") r->topics.push_back("flydar/imu_batch");
  r->topics.insert(r->topics.end(), {"flydar/rate", "flydar/laser", "flydar/scan"});
  r->options.dir = flydar::testing::temp_dir("soak-" + name);
  r->options.domain = domain;
  r->options.imu_rate_hz = o.imu_hz;
  r->options.hover_s = o.warmup_s + o.duration_s + 3.0;
  r->options.restart = "never";  // a crash must show, not be papered over
  r->options.service_args = std::move(service_args);
  r->options.env = std::move(env);
  r->monitor = std::make_unique<fault::TopicMonitor>(domain, !o.deployed_load);
  if (imu_publish != "samples" && !o.deployed_load) r->batches = std::make_unique<BatchMonitor>(domain);
  r->set = std::make_unique<fault::LiveSet>(r->options);
  std::fprintf(stderr, "soak: %s set in %s (DDS domain %d)\n", name.c_str(), r->options.dir.c_str(), domain);
  return r;
}

fault::TopicStats stats_of(const Run& r, const std::string& topic) {
  if (topic == "flydar/imu_batch") return r.batches ? r.batches->stats() : fault::TopicStats{};
  return r.monitor->stats(topic);
}

// Running: rate tracking (flydar/scan needs it, so that is the check with --deployed-load).
bool wait_running(Run& r, const Options& o) {
  if (r.monitor->wait_for_message_after(o.deployed_load ? "flydar/scan" : "flydar/rate", 0, 40s)) return true;
  std::fprintf(stderr, "soak: %s: the rate estimator never tracked; launcher output:\n%s\n", r.name.c_str(),
               r.set->launcher().stdout_text().c_str());
  return false;
}

bool begin_window(Run& r) {
  for (const auto& s : fault::LiveSet::onboard_services()) {
    const auto pid = r.set->pid_of(s);
    const auto p = pid ? read_proc(*pid) : std::nullopt;
    if (!p) {
      std::fprintf(stderr, "soak: %s: %s is not running\n%s\n", r.name.c_str(), s.c_str(),
                   r.set->launcher().stdout_text().c_str());
      return false;
    }
    r.pids[s] = *pid;
    r.first[s] = r.last[s] = *p;
  }
  for (const auto& t : r.topics) r.t0[t] = stats_of(r, t);
  r.health0 = r.monitor->health();
  return true;
}

void sample(Run& r) {
  for (const auto& s : fault::LiveSet::onboard_services()) {
    if (auto p = read_proc(r.pids[s])) {
      r.last[s] = *p;
    } else if (!r.died) {
      std::fprintf(stderr, "soak: %s: %s (pid %d) died\n", r.name.c_str(), s.c_str(), r.pids[s]);
      r.died = true;
    }
  }
}

// Prints the run's tables; true when it met every limit.
bool report(Run& r, const Options& o, double window_s) {
  const auto health1 = r.monitor->health();
  bool ok = !r.died;
  std::printf("\n[%s set]\n", r.name.c_str());
  std::printf("%-15s %7s %14s %12s %10s %8s %9s\n", "service", "pid", "peakRSS@start", "peakRSS@end", "RSS@end",
              "CPU%", "dropped");
  r.cpu_total = 0.0;
  for (const auto& s : fault::LiveSet::onboard_services()) {
    const double cpu = cpu_percent(r.first[s], r.last[s]);
    r.cpu_total += cpu;
    std::uint64_t dropped = 0;
    if (health1.count(s)) dropped = health1.at(s).dropped - (r.health0.count(s) ? r.health0.at(s).dropped : 0);
    const bool svc_ok = r.last[s].peak_rss_mb <= o.max_rss_mb && dropped == 0;
    ok = ok && svc_ok;
    std::printf("%-15s %7d %11.1f MB %9.1f MB %7.1f MB %8.2f %9ju%s\n", s.c_str(), r.pids[s], r.first[s].peak_rss_mb,
                r.last[s].peak_rss_mb, r.last[s].rss_mb, cpu, static_cast<std::uintmax_t>(dropped),
                svc_ok ? "" : "   <-- FAIL");
  }
  for (const auto& s : fault::LiveSet::onboard_services()) {
    if (!health1.count(s)) continue;
    for (const auto& [reason, n] : health1.at(s).dropped_by_reason) {
      std::uint64_t before = 0;
      if (r.health0.count(s) && r.health0.at(s).dropped_by_reason.count(reason))
        before = r.health0.at(s).dropped_by_reason.at(reason);
      if (n > before) std::printf("  %s dropped %ju: %s\n", s.c_str(), static_cast<std::uintmax_t>(n - before), reason.c_str());
    }
  }
  const bool cpu_ok = r.cpu_total < o.max_cpu_percent;
  ok = ok && cpu_ok;
  std::printf("%-15s %7s %14s %12s %10s %8.2f %9s%s\n\n", "onboard total", "", "", "", "", r.cpu_total, "",
              cpu_ok ? "" : "   <-- FAIL");

  std::printf("%-16s %10s %12s %9s %9s\n", "topic", "messages", "samples/s", "seq_gaps", "restarts");
  for (const auto& topic : r.topics) {
    const char* t = topic.c_str();
    const auto a = r.t0[topic], b = stats_of(r, topic);
    if (o.deployed_load && topic != "flydar/scan") {
      std::printf("%-16s %10s %12s %9s %9s   (not subscribed: --deployed-load)\n", t, "-", "-", "-", "-");
      continue;
    }
    const std::uint64_t gaps = b.seq_gaps - a.seq_gaps, restarts = b.seq_restarts - a.seq_restarts;
    const bool t_ok = gaps == 0 && restarts == 0 && b.messages > a.messages;
    ok = ok && t_ok;
    std::printf("%-16s %10ju %12.1f %9ju %9ju%s\n", t, static_cast<std::uintmax_t>(b.messages - a.messages),
                static_cast<double>(b.items - a.items) / window_s, static_cast<std::uintmax_t>(gaps),
                static_cast<std::uintmax_t>(restarts), t_ok ? "" : "   <-- FAIL");
  }
  return ok;
}

void print_comparison(Run& ref, Run& cur) {
  std::printf("\nCPU %% of one core, both sets side by side in this run:\n");
  std::printf("%-15s %10s %10s %8s\n", "service", ref.name.c_str(), cur.name.c_str(), "ratio");
  for (const auto& s : fault::LiveSet::onboard_services()) {
    const double a = cpu_percent(ref.first[s], ref.last[s]), b = cpu_percent(cur.first[s], cur.last[s]);
    std::printf("%-15s %10.2f %10.2f %8.2f\n", s.c_str(), a, b, a > 0 ? b / a : 0.0);
  }
  std::printf("%-15s %10.2f %10.2f %8.2f\n", "onboard total", ref.cpu_total, cur.cpu_total,
              ref.cpu_total > 0 ? cur.cpu_total / ref.cpu_total : 0.0);
}

int run(const Options& o) {
  std::vector<std::unique_ptr<Run>> runs;
  std::map<std::string, std::vector<std::string>> current_args;
  current_args["imu-gateway"] = {"--read-period-ms", std::to_string(o.imu_read_period_ms)};
  runs.push_back(start_run("current", flydar::testing::unique_domain(), o, o.imu_publish, current_args,
                           {}));
  if (o.compare) {
    runs.push_back(start_run("reference", claim_extra_domain(), o, "samples",
                             {{"imu-gateway", {"--read-period-ms", "0"}}, {"laser-gateway", {"--read-pause-ms", "1"}}},
                             {{"FLYDAR_DDS_PIGGYBACK_HEARTBEATS", "1"}}));
  }
  for (auto& r : runs) {
    if (!wait_running(*r, o)) return 1;
  }
  std::fprintf(stderr, "soak: warm-up %.0f s, then %.0f s\n", o.warmup_s, o.duration_s);
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(o.warmup_s * 1000)));
  for (auto& r : runs) {
    if (!begin_window(*r)) return 1;
  }

  const std::int64_t start = monotonic_now_ns();
  Progress progress("soak", static_cast<std::uint64_t>(o.duration_s), o.quiet);
  auto any_died = [&] {
    for (auto& r : runs)
      if (r->died) return true;
    return false;
  };
  while (!any_died() && ns_to_s(monotonic_now_ns() - start) < o.duration_s) {
    std::this_thread::sleep_for(1s);
    for (auto& r : runs) sample(*r);
    progress.update(static_cast<std::uint64_t>(ns_to_s(monotonic_now_ns() - start)));
  }
  progress.finish();
  const double window_s = ns_to_s(monotonic_now_ns() - start);

  std::printf("\nsoak: %.0f s of the onboard set at %.0f Hz IMU (after %.0f s warm-up)%s\n", window_s, o.imu_hz,
              o.warmup_s, o.compare ? ", with a reference set running alongside" : "");
  const bool ok = report(*runs[0], o, window_s);
  if (o.compare) {
    report(*runs[1], o, window_s);
    print_comparison(*runs[1], *runs[0]);
  }
  std::printf("\nlimits: peak RSS <= %.0f MB per service, onboard CPU < %.0f%% of one core, 0 lost: %s\n",
              o.max_rss_mb, o.max_cpu_percent, ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace flydar::load

int main(int argc, char** argv) {
  flydar::load::Options o;
  CLI::App app("Soak benchmark of the onboard service set at real rates (see the source header)");
  app.add_option("--duration-s", o.duration_s, "measured window, s")->capture_default_str()->check(CLI::Range(1.0, 86400.0));
  app.add_option("--warmup-s", o.warmup_s, "after the rate estimator first tracks, s")->capture_default_str();
  app.add_option("--imu-hz", o.imu_hz, "IMU (HIGHRES_IMU) rate of the simulated autopilot")->capture_default_str();
  app.add_option("--max-rss-mb", o.max_rss_mb, "peak RSS limit per onboard service")->capture_default_str();
  app.add_option("--max-cpu-percent", o.max_cpu_percent, "CPU limit of the onboard set, % of one core")
      ->capture_default_str();
  app.add_flag("--quiet", o.quiet, "no progress output");
  app.add_flag("--deployed-load", o.deployed_load,
               "subscribe only to flydar/scan and flydar/health, so the publishers carry their deployed load "
               "(sequence gaps then checked on flydar/scan only)");
  app.add_flag("--compare", o.compare,
               "also run a reference set with the earlier read settings alongside, and print CPU side by side");
  app.add_option("--imu-publish", o.imu_publish,
                 "current set: the IMU gateway's --publish (samples: flydar/imu, batches: flydar/imu_batch, both; "
                 "deploy/sets/onboard.yaml)")
      ->check(CLI::IsMember({"samples", "batches", "both"}))
      ->capture_default_str();
  app.add_option("--imu-read-period-ms", o.imu_read_period_ms,
                 "current set: the IMU gateway's --read-period-ms (deploy/sets/onboard.yaml)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  if (auto rc = flydar::cli::parse(app, argc, argv)) return *rc;
  return flydar::cli::guarded_main("bench-soak", [&] { return flydar::load::run(o); });
}
