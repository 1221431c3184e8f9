#include "flydar/slam_sim/flight.hpp"

#include <time.h>

#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "flydar/common/frames.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/eval_scan/ideal_ticks.hpp"
#include "flydar/eval_scan/sim_rate.hpp"
#include "flydar/eval/slam/map_picture.hpp"
#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "flydar/scan_assembler/assembler.hpp"
#include "flydar/sim/simulation.hpp"
#include "offline.hpp"  // services/slam/node: to_stamped
// The nodes' message conversions (each node folder has its own convert.hpp: named by path).
#include "services/rate_estimator/node/convert.hpp"
#include "services/scan_assembler/node/convert.hpp"
#include "services/slam/node/convert.hpp"
#include "tools/sim/app/convert.hpp"

namespace flydar::slam_sim {
namespace {

double thread_cpu_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

scan::AssemblerConfig assembler_config(const FlightOptions& o, const sim::SimConfig& sc) {
  scan::AssemblerConfig c;  // the node's defaults (services/scan_assembler/node/scan_assembler.yaml)
  if (o.laser_mount_from_sim) {
    c.mount_yaw_rad = deg_to_rad(sc.laser.yaw_deg);
    c.mount_x_m = sc.laser.offset_m.x();
    c.mount_y_m = sc.laser.offset_m.y();
  }
  return c;
}

// Simulator events -> messages -> rate estimator core -> messages -> scan assembler core -> messages.
class Chain : public sim::Sink {
 public:
  using OnScan = std::function<void(const msg::PlanarScan&)>;
  Chain(const FlightOptions& o, const sim::SimConfig& sc, OnScan on_scan)
      : on_scan_(std::move(on_scan)),
        assembler_(assembler_config(o, sc)),
        // As flydar-sim --dds batches the laser (tools/sim/app/dds_output.cpp): 400 samples, the
        // sample period of the laser's own (drifting) clock.
        batcher_(400, 1.0 / (sc.laser.rate_hz * (1.0 + sc.laser.clock_drift_ppm * 1e-6)),
                 static_cast<float>(sc.laser.range_min_m), static_cast<float>(sc.laser.range_max_m)) {
    if (o.rate == RateSource::Truth) {
      ideal_.emplace(o.tick_hz);
    } else {
      const auto rc = eval_scan::estimator_config_for(sc, rate::Method::Own, o.tick_hz);
      estimator_ = rate::make_estimator(rc);
      driver_ = std::make_unique<rate::TickDriver>(*estimator_, rc.tick_hz);
    }
  }

  void on_truth(const sim::TruthState& t) override {
    truth_.push_back(t);
    if (!ideal_) return;
    ideal_->add(t.t_ns, t.rate_rad_s, t.heading_rad, [&](std::int64_t tick, double rate_rad_s, double heading_rad) {
      feed_rate(eval_scan::ideal_rate_output(tick, rate_rad_s, heading_rad));
    });
  }

  void on_imu(const sim::ImuMeasurement& m) override {
    if (!driver_) return;
    driver_->add(rate::from_msg(sim::app::to_imu_sample(m)), [&](const rate::RateOutput& out) { feed_rate(out); });
  }

  void on_laser(const sim::LaserSample& s) override {
    if (batcher_.add(s)) feed_batch();
  }

  void finish() {
    if (batcher_.flush()) feed_batch();
    assembler_.finish();
    emit();
  }

  std::vector<sim::TruthState> take_truth() { return std::move(truth_); }
  std::uint64_t scans() const { return scan_seq_; }
  std::uint64_t ticks() const { return rate_seq_; }
  std::uint64_t tracking() const { return tracking_; }
  scan::AssemblerStats stats() const { return assembler_.stats(); }

 private:
  void feed_rate(const rate::RateOutput& out) {
    const msg::RateEstimate m = rate::to_msg(out, static_cast<std::uint32_t>(rate_seq_++));
    tracking_ += out.state == rate::State::Tracking;
    assembler_.add_rate(scan::from_msg(m));
    emit();
  }
  void feed_batch() {
    const msg::RangeBatch& b = batcher_.batch();
    assembler_.add_laser(scan::from_msg(b));
    emit();
  }
  void emit() {
    for (const auto& s : assembler_.take_scans()) on_scan_(scan::to_msg(s, static_cast<std::uint32_t>(scan_seq_++)));
  }

  OnScan on_scan_;
  scan::ScanAssembler assembler_;
  sim::app::LaserBatcher batcher_;
  std::optional<eval_scan::IdealTicks> ideal_;
  std::unique_ptr<rate::Estimator> estimator_;
  std::unique_ptr<rate::TickDriver> driver_;
  std::vector<sim::TruthState> truth_;
  std::uint64_t rate_seq_ = 0, scan_seq_ = 0, tracking_ = 0;
};

}  // namespace

const char* rate_source_name(RateSource r) { return r == RateSource::Truth ? "truth" : "estimator"; }

FlightInfo simulate_scans(const FlightOptions& o, const std::function<void(const msg::PlanarScan&)>& on_scan) {
  sim::SimConfig sc = sim::make_scenario(o.scenario);
  sc.world = o.world;
  sc.seed = o.seed;
  if (o.duration_s > 0) sc.duration_s = o.duration_s;
  auto world = sim::World::load(sc.world);
  sim::Simulation simulation(sc, world);
  Chain chain(o, sc, on_scan);
  const auto tenths = static_cast<std::uint64_t>(simulation.duration_s() * 10.0);
  Progress progress("flight " + o.world, tenths, o.quiet);
  constexpr std::int64_t kStepNs = 100'000'000;
  while (!simulation.done()) {
    simulation.run_until(simulation.now_ns() + kStepNs, chain);
    progress.update(static_cast<std::uint64_t>(ns_to_s(simulation.now_ns() - simulation.start_ns()) * 10.0),
                    std::to_string(chain.scans()) + " scans");
  }
  chain.finish();
  progress.finish(std::to_string(chain.scans()) + " scans");

  FlightInfo info;
  info.world = world;
  info.declination_rad = simulation.declination_rad();
  info.sim_seconds = simulation.duration_s();
  info.truth = std::make_unique<sim::TruthTrack>(chain.take_truth());
  info.scans = chain.scans();
  info.rate_ticks = chain.ticks();
  info.rate_tracking = chain.tracking();
  const auto st = chain.stats();
  for (const auto& [reason, n] : st.dropped_revolutions) info.assembler_dropped["revolution " + reason] += n;
  for (const auto& [reason, n] : st.dropped_samples) info.assembler_dropped["samples " + reason] += n;
  return info;
}

std::vector<std::string> split_commas(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<slam::StampedPose2> truth_at(const FlightInfo& info, const std::vector<slam::StampedPose2>& stamps) {
  // World (geographic ENU) -> the magnetic ENU frame of the scans: rotate by +declination.
  const double c = std::cos(info.declination_rad), s = std::sin(info.declination_rad);
  std::vector<slam::StampedPose2> out;
  out.reserve(stamps.size());
  for (const auto& p : stamps) {
    const Eigen::Vector3d w = info.truth->position_m(p.stamp_ns);
    out.push_back({p.stamp_ns, slam::Rigid2{c * w.x() - s * w.y(), s * w.x() + c * w.y(), 0.0}});
  }
  return out;
}

FlightResult run_flight(const FlightOptions& o, const slam::SlamConfig& config) {
  FlightResult r;
  const double cpu0 = thread_cpu_s();
  slam::Slam core(config);
  std::map<std::int64_t, std::int64_t> mid_of;  // end stamp -> mid-revolution instant
  r.info = simulate_scans(o, [&](const msg::PlanarScan& m) {
    const slam::Scan scan = slam::from_msg(m);
    const std::int64_t start = dds::from_msg_time(m.start_stamp());
    mid_of[scan.stamp_ns] = start + (scan.stamp_ns - start) / 2;
    const double t0 = thread_cpu_s();
    core.add_scan(scan);
    r.slam_cpu_s += thread_cpu_s() - t0;
    ++r.scans;
  });
  const double t0 = thread_cpu_s();
  core.finish();
  r.slam_cpu_s += thread_cpu_s() - t0;
  r.total_cpu_s = thread_cpu_s() - cpu0;
  r.counters = core.counters();
  r.slam_memory_bytes = core.memory_bytes();
  r.trajectory = slam::to_stamped(core.trajectory());
  r.truth = truth_at(r.info, r.trajectory);
  if (!r.trajectory.empty()) r.ate = eval::slam::absolute_trajectory_error(r.trajectory, r.truth);
  // The same poses against the truth half a revolution earlier (the middle of each scan's samples).
  std::vector<slam::StampedPose2> at_mid;
  for (const auto& p : r.trajectory) {
    const auto it = mid_of.find(p.stamp_ns);
    at_mid.push_back({it == mid_of.end() ? p.stamp_ns : it->second, p.pose});
  }
  auto truth_mid = truth_at(r.info, at_mid);
  for (std::size_t i = 0; i < truth_mid.size(); ++i) truth_mid[i].stamp_ns = r.trajectory[i].stamp_ns;
  if (!r.trajectory.empty()) r.ate_mid = eval::slam::absolute_trajectory_error(r.trajectory, truth_mid);
  r.map = core.map();
  return r;
}

void write_flight_png(const FlightResult& r, const std::string& path, const std::string& title) {
  // Truth into the SLAM map frame with the inverse of the ATE alignment (truth = T * estimate).
  const slam::Rigid2 T_map_truth = r.ate.T_truth_estimate.inverse();
  std::vector<slam::Rigid2> truth, estimate;
  for (const auto& p : r.truth) truth.push_back(T_map_truth * p.pose);
  for (const auto& p : r.trajectory) estimate.push_back(p.pose);
  eval::slam::write_map_picture(path, r.map,
                                {{truth, "truth", plot::colors::kBlack, 1.5}, {estimate, "SLAM", plot::colors::cycle(1)}},
                                title);
}

}  // namespace flydar::slam_sim
