#pragma once
// Evaluation of a whole recorded run (an MCAP file written by flydar-record): spin-rate and heading
// error of the estimator against the simulator's truth, SLAM position error (ATE after SE(2)
// alignment) against the truth pose, and every sample lost on the way (sequence gaps per topic,
// the recorder's own drop and loss counters, the drops each service reported in its Health).
// Pure: reads the file, computes, optionally draws PNGs; no DDS.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace flydar::eval::run {

struct TopicLoss {
  std::uint64_t messages = 0;       // in the file
  std::uint64_t seq_gaps = 0;       // samples missing from the topic's seq numbering
  std::uint64_t recorder_dropped = 0;
  std::uint64_t recorder_lost = 0;
};

struct RunSummary {
  // rate estimator (TRACKING ticks only)
  std::uint64_t rate_ticks = 0, rate_tracking = 0;
  double rate_rms_hz = 0.0, rate_max_abs_hz = 0.0;
  double heading_rms_deg = 0.0;
  double heading_mean_deg = 0.0;  // mean signed error (estimate - truth): a constant lag shows here
  double imu_mapping_max_step_us = 0.0;  // largest change of (host stamp - device time) between IMU samples
  std::uint64_t imu_mapping_steps = 0;   // changes over 100 us
  std::uint64_t heading_samples = 0;
  double gyro_saturated_fraction = 0.0;
  // scans and SLAM
  std::uint64_t scans = 0;
  double mean_points_per_scan = 0.0;
  std::uint64_t poses = 0, loop_closures = 0;
  std::uint64_t ate_matched = 0;
  double ate_rms_m = 0.0, ate_max_m = 0.0;
  bool have_map = false;
  std::uint32_t map_width = 0, map_height = 0;
  // loss
  std::map<std::string, TopicLoss> topics;
  std::map<std::string, std::uint64_t> service_dropped;  // last Health of each service
  std::map<std::string, std::string> service_drop_reasons;  // "reason n, reason n" of that Health
  std::uint64_t total_lost() const;
  double duration_s = 0.0;
  std::vector<std::string> notes;  // e.g. "no truth in the recording"
};

struct Options {
  std::string out_dir;            // PNGs written here when not empty
  double tolerance_s = 0.003;     // pose <-> truth stamp matching
  double settle_s = 2.0;          // estimates this soon after first lock are not scored
};

// Throws std::runtime_error if the file cannot be read as MCAP.
RunSummary evaluate(const std::string& mcap_path, const Options& options);

// Human-readable table.
std::string format(const RunSummary& s);

}  // namespace flydar::eval::run
