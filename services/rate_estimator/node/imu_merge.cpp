#include "imu_merge.hpp"

#include "flydar/dds/convert.hpp"

namespace flydar::rate {

bool ImuMerge::accept(const msg::ImuSample& m) {
  const std::int64_t stamp_ns = dds::from_msg_time(m.stamp());
  if (last_seq_ && m.seq() <= *last_seq_ && *last_seq_ - m.seq() < kDuplicateWindow && stamp_ns <= last_stamp_ns_) {
    ++duplicates_;
    return false;
  }
  last_seq_ = m.seq();
  last_stamp_ns_ = stamp_ns;
  return true;
}

}  // namespace flydar::rate
