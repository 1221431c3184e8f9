#pragma once
// Turns decoded MAVLink IMU messages into ImuSamples on the host clock.
//
//  - Device time (HIGHRES_IMU/RAW_IMU time_usec, SCALED_IMU time_boot_ms) is mapped to host time
//    by flydar::ClockMapper from (device time, arrival time) pairs, never by stamping arrival.
//  - Fresh fields: HIGHRES_IMU says so (fields_updated bits 0-8). SCALED_IMU and RAW_IMU have no
//    such bits: a group (accel, gyro, mag) is fresh when any of its three values changed. The
//    magnetometer has no timestamp of its own in any of them: a fresh value was measured at some
//    instant since the previous message (the rate estimator models that).
//  - Gyro clipping per axis: |w| >= range * (1 - clip_margin).
//  - Rejected with a counted reason: non-finite gyro/accel ("non_finite"), device time earlier
//    than the previous sample ("out_of_order"), the same device time again ("duplicate"). A
//    non-finite magnetometer keeps the sample but drops the mag reading ("mag_non_finite").
//    Device time jumping back by more than reset_jump_s is an autopilot reboot: state restarts
//    ("device_reset", counted in events).
//  - When several IMU message types arrive, one is used: the configured one, or in "auto" mode
//    HIGHRES_IMU if present, else the first type seen; others are ignored ("other_source").
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "flydar/common/time.hpp"
#include "flydar/imu_gateway/frame.hpp"
#include "flydar/imu_gateway/imu_sample.hpp"
#include "flydar/imu_gateway/messages.hpp"

namespace flydar::imu {

enum class SourceChoice { Auto, HighresImu, ScaledImu, RawImu };

struct SampleBuilderConfig {
  double gyro_range_rad_s = 34.906585;   // +-2000 deg/s (ICM-20602/20689 and most PX4 IMUs)
  double clip_margin = 0.01;             // fraction of the range counted as clipping
  int imu_id = 0;                        // IMU instance to use (HIGHRES_IMU/RAW_IMU id); -1 any
  int sysid = 0;                         // MAVLink system to listen to; 0 any
  SourceChoice source = SourceChoice::Auto;
  double reset_jump_s = 1.0;             // device time going back further than this: a reboot
  // RAW_IMU scale factors (counts -> SI). Defaults: the milli-units autopilots actually put in
  // RAW_IMU (mG, mrad/s, mgauss), as SCALED_IMU. Note that int16 mrad/s tops out at 32.767 rad/s
  // (5.2 Hz): such a source clips below the sensor's range, and the gateway says so.
  double raw_accel_m_s2_per_count = 9.80665e-3;
  double raw_gyro_rad_s_per_count = 1e-3;
  double raw_mag_gauss_per_count = 1e-3;
  ClockMapper::Config clock;
};

class SampleBuilder {
 public:
  struct Result {
    std::optional<ImuSample> sample;
    const char* rejected = nullptr;    // reason, if the frame was an IMU frame and was rejected
  };

  explicit SampleBuilder(const SampleBuilderConfig& config = {});

  // One verified frame that arrived at host time `arrival_ns`. Without an arrival time (a raw
  // recording) the device time itself is used as arrival, shifted by synthetic_offset_ns.
  Result add(const mavlink::Frame& frame, std::optional<std::int64_t> arrival_ns);
  void set_synthetic_offset_ns(std::int64_t offset) { synthetic_offset_ns_ = offset; }

  // Counters by name: rejections (see above) and events (heartbeat, device_reset, other_source,
  // other_imu, other_system, stamp_adjusted).
  const std::map<std::string, std::uint64_t>& rejections() const { return rejected_; }
  const std::map<std::string, std::uint64_t>& events() const { return events_; }
  std::uint64_t heartbeats() const { return heartbeats_; }
  std::optional<mavlink::Heartbeat> last_heartbeat() const { return heartbeat_; }
  const ClockMapper& clock() const { return clock_; }
  const SampleBuilderConfig& config() const { return config_; }

 private:
  struct Decoded {
    std::uint64_t device_us;
    Source source;
    Vec3 gyro, accel, mag;
    std::optional<std::uint16_t> fresh;  // from the message, if it says
    float temperature_c;
    int imu_id;
  };
  std::optional<Decoded> decode(const mavlink::Frame& frame) const;
  bool source_allowed(Source s);
  std::uint16_t infer_fresh(const Decoded& d) const;
  Result reject(const char* reason);
  void event(const char* name) { ++events_[name]; }

  SampleBuilderConfig config_;
  ClockMapper clock_;
  std::int64_t synthetic_offset_ns_ = 0;
  std::optional<Source> locked_source_;
  std::optional<Decoded> previous_;       // last accepted sample's values
  std::int64_t last_stamp_ns_ = 0;
  std::uint32_t next_seq_ = 0;
  Vec3 last_good_mag_;
  std::map<std::string, std::uint64_t> rejected_;
  std::map<std::string, std::uint64_t> events_;
  std::uint64_t heartbeats_ = 0;
  std::optional<mavlink::Heartbeat> heartbeat_;
};

}  // namespace flydar::imu
