#pragma once
// Offline helpers for tests and benchmarks: collect a whole run in memory, and interpolate truth
// at any instant.
#include <vector>

#include "flydar/sim/simulation.hpp"

namespace flydar::sim {

// A Sink that keeps everything (or only what is asked for).
struct Recording : Sink {
  bool keep_imu = true;
  bool keep_laser = true;
  bool keep_truth = true;
  std::vector<ImuMeasurement> imu;
  std::vector<LaserSample> laser;
  std::vector<TruthState> truth;

  void on_truth(const TruthState& t) override {
    if (keep_truth) truth.push_back(t);
  }
  void on_imu(const ImuMeasurement& m) override {
    if (keep_imu) imu.push_back(m);
  }
  void on_laser(const LaserSample& s) override {
    if (keep_laser) laser.push_back(s);
  }
};

// Runs a whole scenario at full speed. laser = false skips laser generation entirely (the
// IMU and truth streams are unchanged).
Recording simulate(SimConfig config, std::shared_ptr<const World> world, bool laser = true);

// Truth at arbitrary instants, interpolated from TruthState samples (linear in rate, heading
// unwrapped; clamped to the first/last sample outside their span).
class TruthTrack {
 public:
  explicit TruthTrack(std::vector<TruthState> samples);
  double rate_hz(std::int64_t t_ns) const;
  double rate_rad_s(std::int64_t t_ns) const;
  double heading_rad(std::int64_t t_ns) const;  // [0, 2 pi)
  Eigen::Vector3d position_m(std::int64_t t_ns) const;
  const std::vector<TruthState>& samples() const { return samples_; }

 private:
  std::size_t segment(std::int64_t t_ns, double& frac) const;
  std::vector<TruthState> samples_;
  std::vector<double> unwrapped_heading_;
};

}  // namespace flydar::sim
