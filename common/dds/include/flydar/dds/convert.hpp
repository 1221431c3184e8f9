#pragma once
// Pure conversions between contract types and the project's plain values.
#include <cstdint>

#include "Common.h"
#include "flydar/common/time.hpp"

namespace flydar::dds {

inline msg::Time to_msg_time(std::int64_t ns) {
  msg::Time t;
  std::int64_t sec = ns / kNsPerSec;
  std::int64_t rem = ns % kNsPerSec;
  if (rem < 0) {
    rem += kNsPerSec;
    --sec;
  }
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(rem));
  return t;
}

inline std::int64_t from_msg_time(const msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * kNsPerSec + static_cast<std::int64_t>(t.nanosec());
}

}  // namespace flydar::dds
