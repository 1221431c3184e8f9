#pragma once
// YAML loading of the gateway core's configuration (SampleBuilderConfig, including the clock mapper).
#include "flydar/common/config.hpp"
#include "flydar/imu_gateway/sample_builder.hpp"

namespace flydar::imu {

// Keys: gyro_range_dps, clip_margin, imu_id, sysid, source (auto|highres|scaled|raw),
// reset_jump_s, raw.{accel_m_s2_per_count, gyro_rad_s_per_count, mag_gauss_per_count},
// clock.{bucket_s, window_buckets, reset_jump_s, min_latency_s}. Does not call finish().
void load(ConfigMap& map, SampleBuilderConfig& config);

}  // namespace flydar::imu
