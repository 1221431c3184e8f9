#pragma once
// Collects the samples of one device read into flydar/imu_batch messages (pure, no DDS calls):
// add() each sample as it is built, flush() after the read; a batch that reaches
// msg::IMU_BATCH_MAX_SAMPLES is handed on at once, so a long read becomes several batches.
#include <cstdint>
#include <functional>

#include "ImuBatch.h"

namespace flydar::imu {

class Batcher {
 public:
  // `emit` gets every completed batch (seq +1 each, samples oldest first, 1..IMU_BATCH_MAX_SAMPLES).
  explicit Batcher(std::function<void(const msg::ImuBatch&)> emit) : emit_(std::move(emit)) {}
  void add(const msg::ImuSample& sample);
  void flush();                                      // emits what was added since the last flush
  std::size_t pending() const { return batch_.samples().size(); }
  std::uint32_t batches() const { return next_seq_; }  // emitted so far

 private:
  std::function<void(const msg::ImuBatch&)> emit_;
  msg::ImuBatch batch_;
  std::uint32_t next_seq_ = 0;
};

}  // namespace flydar::imu
