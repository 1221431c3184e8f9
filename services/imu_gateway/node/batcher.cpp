#include "batcher.hpp"

namespace flydar::imu {

void Batcher::add(const msg::ImuSample& sample) {
  batch_.samples().push_back(sample);
  if (batch_.samples().size() >= msg::IMU_BATCH_MAX_SAMPLES) flush();
}

void Batcher::flush() {
  if (batch_.samples().empty()) return;
  batch_.seq(next_seq_++);
  emit_(batch_);
  batch_.samples().clear();
}

}  // namespace flydar::imu
