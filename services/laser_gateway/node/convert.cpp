#include "convert.hpp"

#include "flydar/dds/convert.hpp"

namespace flydar::laser {

msg::RangeBatch to_msg(const LaserBatch& b, float range_min_m, float range_max_m) {
  msg::RangeBatch m;
  m.first_stamp(dds::to_msg_time(b.first_ns));
  m.first_index(b.first_index);
  m.seq(b.seq);
  m.sample_period_s(b.sample_period_s);
  m.ranges_m(b.ranges_m);
  m.quality(b.quality);
  m.range_min_m(range_min_m);
  m.range_max_m(range_max_m);
  return m;
}

}  // namespace flydar::laser
