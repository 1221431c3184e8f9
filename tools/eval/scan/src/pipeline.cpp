#include "pipeline.hpp"

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/progress.hpp"
#include "flydar/eval_scan/ideal_ticks.hpp"
#include "flydar/eval_scan/sim_rate.hpp"
#include "flydar/eval_scan/sim_truth.hpp"
#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "flydar/sim/pacing.hpp"
#include "flydar/sim/rplidar.hpp"

namespace flydar::eval_scan {
namespace {

scan::AssemblerConfig assembler_config(const sim::SimConfig& sc, scan::AngleMode mode) {
  scan::AssemblerConfig c;
  c.angle_mode = mode;
  c.mount_yaw_rad = deg_to_rad(sc.laser.yaw_deg);
  c.mount_x_m = sc.laser.offset_m.x();
  c.mount_y_m = sc.laser.offset_m.y();
  c.range_min_m = static_cast<float>(sc.laser.range_min_m);
  c.range_max_m = static_cast<float>(sc.laser.range_max_m);
  return c;
}

rate::ImuInput imu_input(const sim::ImuMeasurement& m) {
  rate::ImuInput in;
  in.t_ns = m.t_ns;
  in.gyro_z_rad_s = m.gyro_rad_s.z();
  in.mag_x = m.mag_gauss.x();
  in.mag_y = m.mag_gauss.y();
  in.mag_z = m.mag_gauss.z();
  in.gyro_fresh = (m.fields_updated & sim::kUpdatedGyro) != 0;
  in.mag_fresh = (m.fields_updated & sim::kUpdatedMag) != 0;
  in.gyro_clipped = (m.gyro_clipping & 0x4) != 0;
  in.gyro_range_rad_s = m.gyro_range_rad_s;
  return in;
}

scan::RateSample rate_sample(const rate::RateOutput& o, std::uint32_t seq) {
  scan::RateSample r;
  r.t_ns = o.t_ns;
  r.seq = seq;
  r.state = o.state == rate::State::Tracking ? scan::RateState::Tracking
            : o.state == rate::State::Lost   ? scan::RateState::Lost
                                             : scan::RateState::Initialising;
  r.rate_rad_s = o.rate_rad_s;
  r.heading_rad = o.heading_rad;
  r.heading_valid = o.heading_valid;
  return r;
}

class Pipeline : public sim::Sink {
 public:
  Pipeline(const RunOptions& o, const sim::SimConfig& sc)
      : options_(o),
        assemblers_{scan::ScanAssembler(assembler_config(sc, scan::AngleMode::PerSample)),
                    scan::ScanAssembler(assembler_config(sc, scan::AngleMode::Paper))},
        device_(sim::rplidar::DeviceConfig{}, sc.laser.rate_hz),
        pacer_(256000),
        gateway_(laser::GatewayConfig{}),
        ideal_(o.tick_hz) {
    if (o.rate != RateSource::Truth) {
      const auto rc = estimator_config_for(sc, o.rate == RateSource::Paper ? rate::Method::Paper : rate::Method::Own,
                                           o.tick_hz);
      estimator_ = rate::make_estimator(rc);
      driver_ = std::make_unique<rate::TickDriver>(*estimator_, rc.tick_hz);
    }
    truth_.reserve(static_cast<std::size_t>(sc.laser.rate_hz * 70));
  }

  void on_truth(const sim::TruthState& t) override {
    flight_.push_back(t);
    if (options_.rate != RateSource::Truth) return;
    ideal_.add(t.t_ns, t.rate_rad_s, t.heading_rad, [&](std::int64_t tick, double rate, double heading) {
      feed_rate(ideal_rate_output(tick, rate, heading));
    });
  }

  void on_imu(const sim::ImuMeasurement& m) override {
    if (driver_) driver_->add(imu_input(m), [&](const rate::RateOutput& o) { feed_rate(o); });
  }

  void on_laser(const sim::LaserSample& s) override {
    truth_.push_back(truth_of(s));
    if (options_.laser == LaserPath::Samples) {
      block_.push_back(s);
      if (block_.size() == 400) feed_block();
      return;
    }
    device_.on_sample(s);
    if (++since_pump_ == 4) {  // a host reading the line every 0.25 ms
      since_pump_ = 0;
      pump(s.t_ns);
    }
  }

  void finish(std::int64_t t_end) {
    if (options_.laser == LaserPath::Samples) {
      feed_block();
    } else {
      pump(t_end);
      gateway_.stop(t_end);
      for (const auto& b : gateway_.take_batches()) feed_batch(b);
    }
    for (std::size_t m = 0; m < 2; ++m) {
      assemblers_[m].finish();
      collect(m);
    }
  }

  RunResult result(std::shared_ptr<const sim::World> world, double declination) {
    RunResult r;
    r.world = std::move(world);
    r.declination_rad = declination;
    r.scans = std::move(scans_);
    for (std::size_t m = 0; m < 2; ++m) r.stats[m] = assemblers_[m].stats();
    r.truth = std::make_unique<TruthIndex>(std::move(truth_));
    r.flight = std::move(flight_);
    r.gateway = gateway_.stats();
    r.rate = std::move(rate_);
    r.rate_ticks = ticks_;
    r.rate_tracking = tracking_;
    return r;
  }

 private:
  void feed_rate(const rate::RateOutput& o) {
    const scan::RateSample r = rate_sample(o, static_cast<std::uint32_t>(ticks_++));
    tracking_ += r.state == scan::RateState::Tracking;
    rate_.push_back(r);
    for (std::size_t m = 0; m < 2; ++m) {
      assemblers_[m].add_rate(r);
      collect(m);
    }
  }
  void collect(std::size_t m) {
    for (auto& s : assemblers_[m].take_scans()) scans_[m].push_back(std::move(s));
  }
  void feed_laser(const scan::LaserBlock& b) {
    for (std::size_t m = 0; m < 2; ++m) {
      assemblers_[m].add_laser(b);
      collect(m);
    }
  }
  // Samples path: the true instants, uniformly spaced within the block.
  void feed_block() {
    if (block_.empty()) return;
    std::vector<float> r;
    std::vector<std::uint8_t> q;
    for (const auto& s : block_) {
      r.push_back(s.quality ? s.range_m : 0.0f);
      q.push_back(s.quality);
    }
    scan::LaserBlock b;
    b.first_ns = block_.front().t_ns;
    b.sample_period_s = block_.size() > 1 ? ns_to_s(block_.back().t_ns - block_.front().t_ns) /
                                                static_cast<double>(block_.size() - 1)
                                          : 62.5e-6;
    b.ranges_m = r;
    b.quality = q;
    feed_laser(b);
    block_.clear();
  }
  void feed_batch(const laser::LaserBatch& lb) {
    scan::LaserBlock b;
    b.first_ns = lb.first_ns;
    b.first_index = lb.first_index;
    b.sample_period_s = lb.sample_period_s;
    b.ranges_m = lb.ranges_m;
    b.quality = lb.quality;
    feed_laser(b);
  }
  // Bytes path: host <-> simulated RPLIDAR over a paced 256000-baud line.
  void pump(std::int64_t t) {
    if (!started_) {
      gateway_.start(t);
      started_ = true;
    }
    const auto tx = gateway_.take_tx();
    if (!tx.empty()) device_.receive(tx, t);
    device_.advance(t);
    for (const auto& chunk : device_.take_output()) pacer_.push(chunk.t_ns, chunk.bytes);
    rx_.clear();
    pacer_.pop_due(t, rx_);
    if (!rx_.empty()) gateway_.on_bytes(rx_, t);
    gateway_.poll(t);
    for (const auto& b : gateway_.take_batches()) feed_batch(b);
  }

  RunOptions options_;
  std::array<scan::ScanAssembler, 2> assemblers_;
  std::array<std::vector<scan::Scan>, 2> scans_;
  std::unique_ptr<rate::Estimator> estimator_;
  std::unique_ptr<rate::TickDriver> driver_;
  sim::rplidar::Device device_;
  sim::BytePacer pacer_;
  laser::LaserGateway gateway_;
  bool started_ = false;
  int since_pump_ = 0;
  std::vector<std::uint8_t> rx_;
  std::vector<sim::LaserSample> block_;
  std::vector<TruthSample> truth_;
  std::vector<sim::TruthState> flight_;
  std::vector<scan::RateSample> rate_;
  IdealTicks ideal_;
  std::uint64_t ticks_ = 0;
  std::uint64_t tracking_ = 0;
};

}  // namespace

const char* rate_source_name(RateSource r) {
  switch (r) {
    case RateSource::Own: return "own estimator";
    case RateSource::Paper: return "paper EKF";
    case RateSource::Truth: return "truth";
  }
  return "?";
}

RunResult run(const RunOptions& o) {
  sim::SimConfig sc = sim::make_scenario(o.scenario);
  sc.seed = o.seed;
  if (o.duration_s > 0) sc.duration_s = o.duration_s;
  auto world = sim::World::load(sc.world);
  sim::Simulation simulation(sc, world);
  Pipeline pipeline(o, sc);
  Progress progress("simulating " + o.scenario, static_cast<std::uint64_t>(simulation.duration_s() * 10), o.quiet);
  const std::int64_t step = 100'000'000;
  for (std::int64_t t = simulation.start_ns(); !simulation.done(); t += step) {
    simulation.run_until(t + step, pipeline);
    progress.update(static_cast<std::uint64_t>(ns_to_s(simulation.now_ns() - simulation.start_ns()) * 10));
  }
  progress.finish();
  pipeline.finish(simulation.end_ns());
  RunResult r = pipeline.result(world, simulation.declination_rad());
  r.sim_seconds = simulation.duration_s();
  return r;
}

}  // namespace flydar::eval_scan
