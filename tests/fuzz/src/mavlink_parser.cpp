// Fuzz harness: MAVLink parser + IMU sample builder, and the tlog reader on the same bytes.
#include <sstream>
#include <string>

#include "chunks.hpp"
#include "flydar/imu_gateway/parser.hpp"
#include "flydar/imu_gateway/sample_builder.hpp"
#include "flydar/imu_gateway/tlog.hpp"

namespace flydar::fuzz {

void mavlink_parser(Input data) {
  mavlink::Parser parser;
  imu::SampleBuilder builder;
  std::int64_t arrival_ns = 1'000'000'000;
  auto on_frame = [&](const mavlink::Frame& f) {
    arrival_ns += 1'000'000;  // 1 kHz arrivals
    (void)builder.add(f, (f.seq & 1u) ? std::optional<std::int64_t>(arrival_ns) : std::nullopt);
  };
  for_each_chunk(data, [&](Input chunk) { parser.feed(chunk, on_frame); });
  parser.flush(on_frame);

  std::istringstream tlog(std::string(data.begin(), data.end()));
  mavlink::TlogReader reader(tlog);
  mavlink::Parser replay;
  while (auto record = reader.next()) replay.feed(record->frame, on_frame);
}

}  // namespace flydar::fuzz
