#pragma once
// Monitor of flydar/imu_batch for the soak (the TopicMonitor of tests/fault counts the per-sample
// topics): batches, the IMU samples they carry, and gaps in both sequence numbers (a missing batch,
// or samples missing between consecutive batches: lost before or inside the gateway).
#include <memory>

#include "flydar/fault/live_set.hpp"

namespace flydar::load {

class BatchMonitor {
 public:
  explicit BatchMonitor(int domain);
  ~BatchMonitor();
  // messages = batches, items = samples, seq_gaps = missing batches + missing samples.
  fault::TopicStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace flydar::load
