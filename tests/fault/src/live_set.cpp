#include "flydar/fault/live_set.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <thread>

#include "flydar/common/io/udp.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"

namespace flydar::fault {

namespace fs = std::filesystem;
using flydar::testing::bin_path;
using flydar::testing::ChildProcess;

namespace {

std::uint16_t free_udp_port() {
  auto probe = io::UdpSocket::bind({"127.0.0.1", 0});
  if (!probe) throw std::runtime_error("cannot bind a UDP port");
  return probe->local_port();
}

std::string service_block(const std::string& name, const std::string& exe, std::string args,
                          const std::string& extra, const SetOptions& o) {
  if (auto it = o.service_args.find(name); it != o.service_args.end()) {
    for (const auto& a : it->second) args += (args.empty() ? "\"" : ", \"") + a + "\"";
  }
  return "  " + name + ":\n    executable: " + exe + "\n    args: [" + args + "]\n" + extra;
}

}  // namespace

std::vector<std::string> LiveSet::onboard_services() {
  return {"imu-gateway", "rate-estimator", "laser-gateway", "scan-assembler"};
}

LiveSet::LiveSet(const SetOptions& o) {
  fs::create_directories(o.dir);
  log_dir_ = o.dir + "/logs";
  const std::string laser_link = o.dir + "/laser.pty";
  const std::string port = std::to_string(free_udp_port());
  {
    std::ofstream sim(o.dir + "/sim.yaml");
    sim << "scenario: hover\nworld: lab\nflight:\n  hover_s: " << o.hover_s << "\nimu:\n  rate_hz: " << o.imu_rate_hz
        << "\n";
  }
  const std::string policy = "    restart: " + o.restart +
                             "\n    max_restarts: 20\n    backoff_initial_s: 0.1\n    backoff_max_s: 1\n";
  std::string set = "name: live\nstop_grace_s: 3\nservices:\n";
  if (o.record) {
    std::string args = "-o, \"" + o.record_path + "\"";
    for (const auto& a : o.record_args) args += ", \"" + a + "\"";
    set += service_block("recorder", "flydar-record", args, "    restart: never\n    ready_s: 1\n", o);
  }
  set += service_block("imu-gateway", "flydar-imu-gateway", "--device, \"udp://127.0.0.1:" + port + "\"", policy, o);
  set += service_block("rate-estimator", "flydar-rate-estimator", "", policy, o);
  set += service_block("scan-assembler", "flydar-scan-assembler", "", policy, o);
  std::string sim_extra;
  for (const auto& a : o.sim_args) sim_extra += ", \"" + a + "\"";
  set += service_block("sim", "flydar-sim",
                       "--config, \"" + o.dir + "/sim.yaml\", --mavlink, \"udpout://127.0.0.1:" + port +
                           "\", --laser, pty, --laser-link, \"" + laser_link + "\"" + sim_extra,
                       std::string("    after: [imu-gateway, rate-estimator, scan-assembler") +
                           (o.record ? ", recorder" : "") + "]\n    restart: never\n    ready_s: 1\n" +
                           "    stop_set_on_exit: true\n", o);
  set += service_block("laser-gateway", "flydar-laser-gateway", "--device, \"serial://" + laser_link + ":256000\"",
                       "    after: [sim]\n" + policy, o);
  {
    std::ofstream f(o.dir + "/set.yaml");
    f << set;
  }
  std::map<std::string, std::string> env{{"FLYDAR_DDS_DOMAIN", std::to_string(o.domain)}, {"FLYDAR_LOG_LEVEL", "warn"}};
  for (const auto& [k, v] : o.env) env[k] = v;
  launcher_ = std::make_unique<ChildProcess>(
      bin_path("flydar-launch"), std::vector<std::string>{o.dir + "/set.yaml", "--log-dir", log_dir_}, env);
}

LiveSet::~LiveSet() {
  if (launcher_ && launcher_->running()) launcher_->stop(std::chrono::milliseconds(8000));
}

namespace {
struct StartInfo {
  int starts = 0;
  std::optional<pid_t> pid;
};
StartInfo parse_starts(const std::string& text, const std::string& service) {
  StartInfo s;
  const std::regex re("started " + service + " \\(pid ([0-9]+)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    ++s.starts;
    s.pid = static_cast<pid_t>(std::stol((*it)[1].str()));
  }
  return s;
}
}  // namespace

std::optional<pid_t> LiveSet::pid_of(const std::string& service) const {
  return parse_starts(launcher_->stdout_text() + launcher_->stderr_text(), service).pid;
}

int LiveSet::starts_of(const std::string& service) const {
  return parse_starts(launcher_->stdout_text() + launcher_->stderr_text(), service).starts;
}

std::optional<pid_t> LiveSet::wait_for_start(const std::string& service, int starts,
                                             std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto s = parse_starts(launcher_->stdout_text() + launcher_->stderr_text(), service);
    if (s.starts > starts) return s.pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

// ---- TopicMonitor ----

struct TopicMonitor::Impl {
  mutable std::mutex mutex;
  std::map<std::string, TopicStats> topics;
  std::map<std::string, std::uint32_t> last_seq;
  std::map<std::string, HealthView> health;
  std::unique_ptr<flydar::dds::Participant> participant;
  std::unique_ptr<flydar::dds::Reader<msg::ImuSample>> imu;
  std::unique_ptr<flydar::dds::Reader<msg::RateEstimate>> rate;
  std::unique_ptr<flydar::dds::Reader<msg::RangeBatch>> laser;
  std::unique_ptr<flydar::dds::Reader<msg::PlanarScan>> scan;
  std::unique_ptr<flydar::dds::Reader<msg::Health>> health_reader;

  void note(const std::string& topic, std::uint32_t seq, bool good = true, std::size_t items = 1) {
    const std::int64_t now = monotonic_now_ns();
    std::lock_guard lock(mutex);
    TopicStats& s = topics[topic];
    auto it = last_seq.find(topic);
    if (it != last_seq.end()) {
      if (seq > it->second) {
        s.seq_gaps += seq - it->second - 1;
      } else {
        ++s.seq_restarts;
      }
    }
    last_seq[topic] = seq;
    ++s.messages;
    s.items += items;
    s.last_arrival_ns = now;
    if (good) s.last_good_arrival_ns = now;
  }
};

TopicMonitor::TopicMonitor(int domain, bool streams) : impl_(std::make_unique<Impl>()) {
  flydar::dds::ParticipantOptions po;
  po.name = "fault-monitor";
  po.domain = domain;
  impl_->participant = std::make_unique<flydar::dds::Participant>(po);
  Impl* d = impl_.get();
  using Info = eprosima::fastdds::dds::SampleInfo;
  if (streams) {
    d->imu = std::make_unique<flydar::dds::Reader<msg::ImuSample>>(
        *d->participant, topics::kImu, [d](const msg::ImuSample& m, const Info&) { d->note("flydar/imu", m.seq()); });
    d->rate = std::make_unique<flydar::dds::Reader<msg::RateEstimate>>(
        *d->participant, topics::kRate, [d](const msg::RateEstimate& m, const Info&) {
          d->note("flydar/rate", m.seq(), m.state() == msg::ESTIMATOR_TRACKING);
        });
    d->laser = std::make_unique<flydar::dds::Reader<msg::RangeBatch>>(
        *d->participant, topics::kLaser, [d](const msg::RangeBatch& m, const Info&) {
          d->note("flydar/laser", m.seq(), true, m.ranges_m().size());
        });
  }
  d->scan = std::make_unique<flydar::dds::Reader<msg::PlanarScan>>(
      *d->participant, topics::kScan, [d](const msg::PlanarScan& m, const Info&) { d->note("flydar/scan", m.seq()); });
  d->health_reader = std::make_unique<flydar::dds::Reader<msg::Health>>(
      *d->participant, topics::kHealth, [d](const msg::Health& m, const Info&) {
        std::lock_guard lock(d->mutex);
        HealthView& h = d->health[std::string(m.service().c_str())];
        h.samples_in = m.samples_in();
        h.samples_out = m.samples_out();
        h.rejected = m.rejected();
        h.dropped = m.dropped();
        h.cpu_percent = m.cpu_percent();
        h.rss_mb = m.rss_mb();
        h.pid = m.pid();
        for (const auto& c : m.dropped_by_reason()) h.dropped_by_reason[c.name().c_str()] = c.value();
      });
}

TopicMonitor::~TopicMonitor() = default;

TopicStats TopicMonitor::stats(const std::string& topic) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->topics.find(topic);
  return it == impl_->topics.end() ? TopicStats{} : it->second;
}

std::optional<std::int64_t> TopicMonitor::wait_for_message_after(const std::string& topic, std::int64_t after_ns,
                                                                 std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const TopicStats s = stats(topic);
    if (s.last_good_arrival_ns > after_ns) return s.last_good_arrival_ns;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::nullopt;
}

std::map<std::string, TopicMonitor::HealthView> TopicMonitor::health() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->health;
}

}  // namespace flydar::fault
