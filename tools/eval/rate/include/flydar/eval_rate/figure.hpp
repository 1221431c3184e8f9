#pragma once
// The Fig. 6 / Fig. 7-like picture of the paper: truth, the saturated gyro and the estimates
// against time, with their errors below, a zoom on one rate step and the heading errors.
#include <string>
#include <vector>

#include "flydar/eval_rate/metrics.hpp"

namespace flydar::eval {

struct NamedEstimate {
  std::string name;
  EstimateSeries series;
};

struct GyroTrace {
  std::vector<double> t_s, rate_hz;  // gyro z as it was delivered (clipped), Hz
};

struct FigureOptions {
  std::string title;
  double gyro_limit_hz = 5.556;
  int zoom_step = -1;         // command step to zoom on (-1: the first one that saturates the gyro)
  double zoom_before_s = 0.5;
  double zoom_after_s = 3.0;
  int width_px = 1600, height_px = 1500;
};

// Writes the PNG; returns an error message, empty on success.
std::string write_rate_figure(const std::string& path, const TruthSeries& truth, const GyroTrace& gyro,
                              const std::vector<NamedEstimate>& estimates, const FigureOptions& options);

}  // namespace flydar::eval
