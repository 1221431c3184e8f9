#pragma once
// The estimator's two IMU inputs as one stream (pure): the gateway publishes its samples on
// flydar/imu, on flydar/imu_batch (several per message), or on both, so the same sample can arrive
// twice. Each gateway sample is fed to the estimator once, in the gateway's order: a sample is new
// when its seq is beyond the newest one fed, or (a restarted gateway counts from 0 again) its stamp
// is later than the newest one fed, or its seq is more than kDuplicateWindow behind (a restarted
// gateway whose clock went back: a duplicate is never that old, the topics keep ~1-5 s of history).
// A duplicate has seq and stamp at or before the newest one fed.
#include <cstdint>
#include <optional>

#include "Imu.h"

namespace flydar::rate {

class ImuMerge {
 public:
  static constexpr std::uint32_t kDuplicateWindow = 16384;  // samples, ~16 s at 1 kHz
  // True if `m` is new (the caller feeds it); false for a sample already fed (counted).
  bool accept(const msg::ImuSample& m);
  std::uint64_t duplicates() const { return duplicates_; }

 private:
  std::optional<std::uint32_t> last_seq_;
  std::int64_t last_stamp_ns_ = 0;
  std::uint64_t duplicates_ = 0;
};

}  // namespace flydar::rate
