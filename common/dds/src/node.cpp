#include "flydar/dds/node.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "flydar/common/log.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/topics.hpp"

namespace flydar::dds {

double process_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

double process_rss_mb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

namespace {
std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

void fill_counters(std::vector<msg::Counter>& out, const std::map<std::string, std::uint64_t>& in) {
  out.clear();
  for (const auto& [name, value] : in) {
    if (out.size() >= 32) break;  // bounded in the IDL
    msg::Counter c;
    c.name(name.substr(0, 64));
    c.value(value);
    out.push_back(c);
  }
}
}  // namespace

HealthPublisher::HealthPublisher(Participant& participant, std::string service, HealthCounters& counters,
                                 double period_s)
    : writer_(participant, topics::kHealth), service_(std::move(service)), counters_(counters),
      period_s_(period_s), start_ns_(monotonic_now_ns()), last_cpu_s_(process_cpu_seconds()),
      last_wall_ns_(monotonic_now_ns()) {
  thread_ = std::thread([this] { run(); });
}

HealthPublisher::~HealthPublisher() {
  {
    std::lock_guard lock(stop_mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  publish_now();
}

void HealthPublisher::run() {
  const auto period = std::chrono::nanoseconds(s_to_ns(period_s_));
  auto next = std::chrono::steady_clock::now() + period;
  std::unique_lock lock(stop_mutex_);
  // One wake-up per period (no short polling sleeps); the destructor's notify ends the wait.
  while (!stop_cv_.wait_until(lock, next, [this] { return stop_; })) {
    next = std::max(next + period, std::chrono::steady_clock::now());  // no burst after a stall
    lock.unlock();
    publish_now();
    lock.lock();
  }
}

void HealthPublisher::publish_now() {
  std::lock_guard lock(mutex_);
  const HealthSnapshot s = counters_.snapshot_and_reset_period();
  const std::int64_t wall = monotonic_now_ns();
  const double cpu = process_cpu_seconds();
  const double dt = ns_to_s(wall - last_wall_ns_);
  msg::Health h;
  h.service(service_.substr(0, 64));
  h.stamp(to_msg_time(host_now_ns()));
  static const std::string host = host_name();
  h.host(host.substr(0, 64));
  h.pid(static_cast<std::uint32_t>(getpid()));
  h.level(static_cast<msg::HealthLevel>(std::clamp(s.level, 0, 2)));
  h.message(s.message.substr(0, 255));
  h.uptime_s(ns_to_s(wall - start_ns_));
  h.samples_in(s.samples_in);
  h.samples_out(s.samples_out);
  h.rejected(s.rejected);
  h.dropped(s.dropped);
  fill_counters(h.rejected_by_reason(), s.rejected_by_reason);
  fill_counters(h.dropped_by_reason(), s.dropped_by_reason);
  h.latency_p50_ms(s.latency_p50_ms);
  h.latency_p99_ms(s.latency_p99_ms);
  h.latency_max_ms(s.latency_max_ms);
  h.cpu_percent(dt > 0 ? 100.0 * (cpu - last_cpu_s_) / dt : 0.0);
  h.rss_mb(process_rss_mb());
  last_cpu_s_ = cpu;
  last_wall_ns_ = wall;
  writer_.write(h);
}

Node::Node(const std::string& service, const cli::CommonOptions& options, bool publish_health) : service_(service) {
  log::init(service, options.log_level);
  shutdown::install();
  ParticipantOptions p;
  p.name = service;
  p.profile_file = options.dds_profile;
  participant_ = std::make_unique<Participant>(p);
  if (publish_health) health_publisher_ = std::make_unique<HealthPublisher>(*participant_, service, health_);
}

Node::~Node() {
  health_publisher_.reset();
  participant_.reset();
}

}  // namespace flydar::dds
