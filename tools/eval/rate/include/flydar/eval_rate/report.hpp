#pragma once
// Loading estimates for evaluation, and the metrics table.
#include <ostream>
#include <string>
#include <vector>

#include "flydar/eval_rate/figure.hpp"
#include "flydar/eval_rate/metrics.hpp"

namespace flydar::eval {

// est.csv -> series (t in s on the same clock as the truth).
EstimateSeries read_estimate_csv(const std::string& path, double time_offset_s = 0.0);
// Gyro z (Hz) from an IMU file the rate estimator can read (tlog, raw MAVLink, IMU CSV).
GyroTrace read_gyro_trace(const std::string& path, double time_offset_s = 0.0);

struct CrbSettings {
  double amplitude_g = 0, noise_g = 0, mag_hz = 0, window_s = 1.0;  // amplitude 0: no CRB column
};

struct MetricsRow {
  std::string name;
  Metrics m;
  int axes = 2;  // for the CRB: paper = 1, own = 2
};

// Markdown table: one row per estimate.
void print_metrics_table(std::ostream& out, const std::vector<MetricsRow>& rows, const CrbSettings& crb);

}  // namespace flydar::eval
