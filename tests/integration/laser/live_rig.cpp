#include "live_rig.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "Rate.h"
#include "Scan.h"
#include "flydar/common/frames.hpp"
#include "flydar/common/io/serial.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/eval_scan/ideal_ticks.hpp"
#include "flydar/eval_scan/sim_truth.hpp"
#include "flydar/sim/pacing.hpp"
#include "flydar/sim/rplidar.hpp"
#include "flydar/sim/simulation.hpp"
#include "flydar/testing/process.hpp"

namespace flydar::laser_e2e {
namespace {
using namespace std::chrono_literals;

double process_cpu_s(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream in(s.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && in >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

scan::Scan from_msg(const msg::PlanarScan& m) {
  scan::Scan s;
  s.start_ns = dds::from_msg_time(m.start_stamp());
  s.end_ns = dds::from_msg_time(m.end_stamp());
  s.revolution = m.revolution();
  s.angle_mode = m.angle_mode() == msg::SCAN_ANGLE_PAPER ? scan::AngleMode::Paper : scan::AngleMode::PerSample;
  s.angles_rad = m.angles_rad();
  s.ranges_m = m.ranges_m();
  s.time_offsets_s = m.time_offsets_s();
  s.quality = m.quality();
  s.mean_rate_rad_s = m.mean_rate_rad_s();
  s.angular_resolution_rad = m.angular_resolution_rad();
  return s;
}

// Drives the simulated flight in real time: laser samples into the RPLIDAR device behind the pty,
// truth into ideal rate ticks on flydar/rate.
class LiveSim : public sim::Sink {
 public:
  LiveSim(dds::Writer<msg::RateEstimate>& rate, io::PseudoTerminal& pty)
      : rate_(rate), pty_(pty), device_(sim::rplidar::DeviceConfig{}, 16000.0), pacer_(256000) {}

  void on_truth(const sim::TruthState& t) override {
    axis_t_.push_back(t.t_ns);
    axis_x_.push_back(t.position_m.x());
    axis_y_.push_back(t.position_m.y());
    ideal_.add(t.t_ns, t.rate_rad_s, t.heading_rad, [&](std::int64_t tick, double rate, double heading) {
      msg::RateEstimate m;
      m.stamp(dds::to_msg_time(tick));
      m.seq(seq_++);
      m.method(msg::ESTIMATOR_METHOD_OWN);
      m.state(msg::ESTIMATOR_TRACKING);
      m.rate_rad_s(rate);
      m.rate_hz(rad_s_to_hz(rate));
      m.heading_rad(heading);
      m.heading_valid(true);
      rate_.write(m);
    });
  }
  void on_laser(const sim::LaserSample& s) override {
    device_.on_sample(s);
    truth_.push_back(eval_scan::truth_of(s));
  }
  // Host <-> device bytes at host time `now`.
  void pump(std::int64_t now) {
    std::uint8_t buf[256];
    const auto r = pty_.read(buf, 0);
    if (r.ok()) {
      device_.receive(std::span(buf, r.count), now);
      to_device_ += r.count;
    }
    device_.advance(now);
    for (const auto& c : device_.take_output()) pacer_.push(c.t_ns, c.bytes);
    out_.clear();
    pacer_.pop_due(now, out_);
    if (!out_.empty()) {
      pty_.write(out_, 20);
      from_device_ += out_.size();
    }
  }

  std::vector<eval_scan::TruthSample> truth_;
  std::vector<std::int64_t> axis_t_;
  std::vector<double> axis_x_, axis_y_;
  std::uint64_t to_device_ = 0, from_device_ = 0;

 private:
  dds::Writer<msg::RateEstimate>& rate_;
  io::PseudoTerminal& pty_;
  sim::rplidar::Device device_;
  sim::BytePacer pacer_;
  std::vector<std::uint8_t> out_;
  eval_scan::IdealTicks ideal_{200.0};
  std::uint32_t seq_ = 0;
};

}  // namespace

void axis_at(const RigResult& r, std::int64_t t, double& x, double& y) {
  auto it = std::lower_bound(r.axis_t_ns.begin(), r.axis_t_ns.end(), t);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - r.axis_t_ns.begin()), r.axis_t_ns.size() - 1);
  x = r.axis_x_m[i];
  y = r.axis_y_m[i];
}

RigResult run_rig(double seconds, double warmup_s) {
  RigResult result;
  const int domain = testing::unique_domain();
  const std::map<std::string, std::string> env{{"FLYDAR_DDS_DOMAIN", std::to_string(domain)},
                                               {"FLYDAR_LOG_LEVEL", "info"}};
  const std::string link = testing::temp_dir("laser-e2e") + "/rplidar";
  std::string error;
  auto pty = io::PseudoTerminal::create(&error, link);
  if (!pty) throw std::runtime_error("pseudo-terminal: " + error);

  dds::ParticipantOptions po;
  po.name = "laser-e2e";
  po.domain = domain;
  dds::Participant participant(po);
  dds::Writer<msg::RateEstimate> rate_writer(participant, topics::kRate);
  std::mutex mutex;
  dds::Reader<msg::PlanarScan> scan_reader(participant, topics::kScan, [&](const msg::PlanarScan& m, const auto&) {
    std::lock_guard lock(mutex);
    result.scans.push_back(from_msg(m));
  });

  testing::ChildProcess assembler(testing::bin_path("flydar-scan-assembler"),
                                  {"--mount-x-m", "0.03", "--mount-y-m", "0.02", "--range-min-m", "0.2"}, env);
  testing::ChildProcess gateway(testing::bin_path("flydar-laser-gateway"), {"--device", link}, env);
  scan_reader.wait_for_matched(1, 20s);
  rate_writer.wait_for_matched(1, 20s);

  sim::SimConfig config = sim::make_scenario("hover");
  config.start_ns = host_now_ns();
  config.flight.idle_s = 0.0;     // straight to spin-up
  config.flight.spinup_s = 1.0;
  config.duration_s = seconds + 1.0;
  auto world = sim::World::load(config.world);
  sim::Simulation simulation(config, world);
  LiveSim live(rate_writer, *pty);

  const std::int64_t start = host_now_ns();
  const std::int64_t end = start + s_to_ns(seconds);
  const std::int64_t warm = start + s_to_ns(warmup_s);
  double cpu_gw0 = 0, cpu_sa0 = 0;
  bool measuring = false;
  while (host_now_ns() < end) {
    const std::int64_t now = host_now_ns();
    simulation.run_until(now, live);
    live.pump(now);
    if (!measuring && now >= warm) {
      measuring = true;
      cpu_gw0 = process_cpu_s(gateway.pid());
      cpu_sa0 = process_cpu_s(assembler.pid());
    }
    std::this_thread::sleep_for(500us);
  }
  const double window = ns_to_s(end - warm);
  result.gateway_cpu_percent = 100.0 * (process_cpu_s(gateway.pid()) - cpu_gw0) / window;
  result.assembler_cpu_percent = 100.0 * (process_cpu_s(assembler.pid()) - cpu_sa0) / window;
  result.window_s = window;
  std::this_thread::sleep_for(300ms);  // the last scans in flight
  result.gateway_exit = gateway.stop();
  result.assembler_exit = assembler.stop();
  result.gateway_log = gateway.stderr_text();
  result.assembler_log = assembler.stderr_text();
  {
    std::lock_guard lock(mutex);
    std::sort(result.scans.begin(), result.scans.end(),
              [](const scan::Scan& a, const scan::Scan& b) { return a.start_ns < b.start_ns; });
  }
  result.truth = std::make_unique<eval_scan::TruthIndex>(std::move(live.truth_));
  result.declination_rad = simulation.declination_rad();
  result.axis_t_ns = std::move(live.axis_t_);
  result.axis_x_m = std::move(live.axis_x_);
  result.axis_y_m = std::move(live.axis_y_);
  result.bytes_to_device = live.to_device_;
  result.bytes_from_device = live.from_device_;
  std::error_code ec;
  std::filesystem::remove_all(std::filesystem::path(link).parent_path(), ec);
  return result;
}

}  // namespace flydar::laser_e2e
