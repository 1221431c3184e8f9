// Soak benchmark: the whole onboard pipeline at real rates for a long time. flydar-sim hovers at
// 5.8 Hz emitting a 1 kHz MAVLink IMU stream over UDP and 16,000 RPLIDAR samples/s on a pty;
// flydar-imu-gateway, flydar-laser-gateway, flydar-rate-estimator and flydar-scan-assembler run
// under flydar-launch (tests/fault LiveSet). After a warm-up it measures, per service, CPU (from
// /proc/<pid>/stat) and peak RSS (VmHWM) at the start and the end of the window, and per topic
// the messages, samples/s and sequence gaps, and each service's Health drop counters.
//
// Pass (exit 0) when: no sequence gap and no restart on any topic, no service dropped anything,
// every onboard service's peak RSS <= --max-rss-mb, their CPU together < --max-cpu-percent of one
// core. Otherwise exit 1 (after the table). CTest runs a 20 s version (load-soak-short).
//
//   build/bin/bench-soak                       # 10 minutes
//   build/bin/bench-soak --duration-s 20       # the CTest version
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <thread>

#include "flydar/common/cli.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/common/time.hpp"
#include "flydar/fault/live_set.hpp"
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
};

int run(const Options& o) {
  const int domain = flydar::testing::unique_domain();
  fault::SetOptions so;
  so.dir = flydar::testing::temp_dir("soak");
  so.domain = domain;
  so.imu_rate_hz = o.imu_hz;
  so.hover_s = o.warmup_s + o.duration_s + 3.0;
  so.restart = "never";  // a crash must show, not be papered over
  fault::TopicMonitor monitor(domain, !o.deployed_load);
  fault::LiveSet set(so);
  std::fprintf(stderr, "soak: set in %s (DDS domain %d), warm-up %.0f s, then %.0f s\n", so.dir.c_str(), domain,
               o.warmup_s, o.duration_s);
  // Running: rate tracking (flydar/scan needs it, so that is the check with --deployed-load).
  if (!monitor.wait_for_message_after(o.deployed_load ? "flydar/scan" : "flydar/rate", 0, 40s)) {
    std::fprintf(stderr, "soak: the rate estimator never tracked; launcher output:\n%s\n",
                 set.launcher().stdout_text().c_str());
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(o.warmup_s * 1000)));

  const auto services = fault::LiveSet::onboard_services();
  std::map<std::string, pid_t> pids;
  std::map<std::string, ProcSample> first, last;
  for (const auto& s : services) {
    const auto pid = set.pid_of(s);
    const auto p = pid ? read_proc(*pid) : std::nullopt;
    if (!p) {
      std::fprintf(stderr, "soak: %s is not running\n%s\n", s.c_str(), set.launcher().stdout_text().c_str());
      return 1;
    }
    pids[s] = *pid;
    first[s] = last[s] = *p;
  }
  const char* topics[] = {"flydar/imu", "flydar/rate", "flydar/laser", "flydar/scan"};
  std::map<std::string, fault::TopicStats> t0;
  for (const char* t : topics) t0[t] = monitor.stats(t);
  const auto health0 = monitor.health();

  const std::int64_t start = monotonic_now_ns();
  Progress progress("soak", static_cast<std::uint64_t>(o.duration_s), o.quiet);
  bool died = false;
  while (!died && ns_to_s(monotonic_now_ns() - start) < o.duration_s) {
    std::this_thread::sleep_for(1s);
    for (const auto& s : services) {
      if (auto p = read_proc(pids[s])) {
        last[s] = *p;
      } else {
        std::fprintf(stderr, "soak: %s (pid %d) died\n", s.c_str(), pids[s]);
        died = true;
      }
    }
    progress.update(static_cast<std::uint64_t>(ns_to_s(monotonic_now_ns() - start)));
  }
  progress.finish();
  const double window_s = ns_to_s(monotonic_now_ns() - start);
  const auto health1 = monitor.health();

  bool ok = !died;
  std::printf("\nsoak: %.0f s of the onboard set at %.0f Hz IMU (after %.0f s warm-up)\n\n", window_s, o.imu_hz,
              o.warmup_s);
  std::printf("%-15s %7s %14s %12s %10s %8s %9s\n", "service", "pid", "peakRSS@start", "peakRSS@end", "RSS@end",
              "CPU%", "dropped");
  double cpu_total = 0.0;
  for (const auto& s : services) {
    const double cpu = cpu_percent(first[s], last[s]);
    cpu_total += cpu;
    std::uint64_t dropped = 0;
    if (health1.count(s)) dropped = health1.at(s).dropped - (health0.count(s) ? health0.at(s).dropped : 0);
    const bool svc_ok = last[s].peak_rss_mb <= o.max_rss_mb && dropped == 0;
    ok = ok && svc_ok;
    std::printf("%-15s %7d %11.1f MB %9.1f MB %7.1f MB %8.2f %9ju%s\n", s.c_str(), pids[s], first[s].peak_rss_mb,
                last[s].peak_rss_mb, last[s].rss_mb, cpu, static_cast<std::uintmax_t>(dropped),
                svc_ok ? "" : "   <-- FAIL");
  }
  for (const auto& s : services) {
    if (!health1.count(s)) continue;
    for (const auto& [reason, n] : health1.at(s).dropped_by_reason) {
      std::uint64_t before = 0;
      if (health0.count(s) && health0.at(s).dropped_by_reason.count(reason)) before = health0.at(s).dropped_by_reason.at(reason);
      if (n > before) std::printf("  %s dropped %ju: %s\n", s.c_str(), static_cast<std::uintmax_t>(n - before), reason.c_str());
    }
  }
  const bool cpu_ok = cpu_total < o.max_cpu_percent;
  ok = ok && cpu_ok;
  std::printf("%-15s %7s %14s %12s %10s %8.2f %9s%s\n\n", "onboard total", "", "", "", "", cpu_total, "",
              cpu_ok ? "" : "   <-- FAIL");

  std::printf("%-13s %10s %12s %9s %9s\n", "topic", "messages", "samples/s", "seq_gaps", "restarts");
  for (const char* t : topics) {
    const auto a = t0[t], b = monitor.stats(t);
    if (o.deployed_load && std::string(t) != "flydar/scan") {
      std::printf("%-13s %10s %12s %9s %9s   (not subscribed: --deployed-load)\n", t, "-", "-", "-", "-");
      continue;
    }
    const std::uint64_t gaps = b.seq_gaps - a.seq_gaps, restarts = b.seq_restarts - a.seq_restarts;
    const bool t_ok = gaps == 0 && restarts == 0 && b.messages > a.messages;
    ok = ok && t_ok;
    std::printf("%-13s %10ju %12.1f %9ju %9ju%s\n", t, static_cast<std::uintmax_t>(b.messages - a.messages),
                static_cast<double>(b.items - a.items) / window_s, static_cast<std::uintmax_t>(gaps),
                static_cast<std::uintmax_t>(restarts), t_ok ? "" : "   <-- FAIL");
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
  if (auto rc = flydar::cli::parse(app, argc, argv)) return *rc;
  return flydar::cli::guarded_main("bench-soak", [&] { return flydar::load::run(o); });
}
