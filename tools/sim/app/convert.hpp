#pragma once
// Simulator events -> contract messages (pure functions, tested in convert_test.cpp).
#include <vector>

#include "Imu.h"
#include "Laser.h"
#include "Truth.h"
#include "flydar/sim/types.hpp"

namespace flydar::sim::app {

// ImuSample as a gateway would publish it, but stamped with the true measurement instant and
// marked IMU_SOURCE_SIMULATOR; fresh = fields_updated bits 0-8.
msg::ImuSample to_imu_sample(const ImuMeasurement& m);
msg::TruthRate to_truth_rate(const TruthState& s);
msg::TruthPose to_truth_pose(const TruthState& s);

// Groups consecutive laser samples into RangeBatch + TruthLaser pairs of `size` samples.
class LaserBatcher {
 public:
  LaserBatcher(std::size_t size, double sample_period_s, float range_min_m, float range_max_m);
  // Adds a sample; true when a batch is complete (then read batch() / truth() before the next add).
  bool add(const LaserSample& s);
  // Completes a partial batch; false if it is empty.
  bool flush();
  const msg::RangeBatch& batch() const { return batch_; }
  const msg::TruthLaser& truth() const { return truth_; }

 private:
  void complete();
  std::size_t size_;
  double period_s_;
  float range_min_, range_max_;
  std::uint32_t seq_ = 0;
  std::vector<LaserSample> pending_;
  msg::RangeBatch batch_;
  msg::TruthLaser truth_;
};

}  // namespace flydar::sim::app
