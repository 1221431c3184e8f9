#include "flydar/imu_gateway/config.hpp"

#include <numbers>

namespace flydar::imu {

void load(ConfigMap& map, SampleBuilderConfig& c) {
  double range_dps = c.gyro_range_rad_s * 180.0 / std::numbers::pi;
  map.get("gyro_range_dps", range_dps, 1.0, 100000.0);
  c.gyro_range_rad_s = range_dps * std::numbers::pi / 180.0;
  map.get("clip_margin", c.clip_margin, 0.0, 0.5)
      .get("imu_id", c.imu_id, -1, 255)
      .get("sysid", c.sysid, 0, 255)
      .get("reset_jump_s", c.reset_jump_s, 0.001, 3600.0);
  map.get_enum("source", c.source,
               {{"auto", SourceChoice::Auto},
                {"highres", SourceChoice::HighresImu},
                {"scaled", SourceChoice::ScaledImu},
                {"raw", SourceChoice::RawImu}});
  ConfigMap raw = map.section("raw");
  raw.get("accel_m_s2_per_count", c.raw_accel_m_s2_per_count, 1e-9, 1e3)
      .get("gyro_rad_s_per_count", c.raw_gyro_rad_s_per_count, 1e-9, 1e3)
      .get("mag_gauss_per_count", c.raw_mag_gauss_per_count, 1e-9, 1e3);
  ConfigMap clock = map.section("clock");
  clock.get("bucket_s", c.clock.bucket_s, 0.01, 60.0)
      .get("window_buckets", c.clock.window_buckets, 2, 100000)
      .get("reset_jump_s", c.clock.reset_jump_s, 0.01, 3600.0)
      .get("min_latency_s", c.clock.min_latency_s, 0.0, 10.0);
}

}  // namespace flydar::imu
