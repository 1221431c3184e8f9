#pragma once
// The rate estimator's one configuration struct (both methods, the tick) and its YAML loading.
#include <memory>
#include <optional>
#include <string>

#include "flydar/common/config.hpp"
#include "flydar/rate_estimator/estimator.hpp"
#include "flydar/rate_estimator/paper_ekf.hpp"
#include "flydar/rate_estimator/quadrature_tracker.hpp"

namespace flydar::rate {

struct RateEstimatorConfig {
  Method method = Method::Own;
  double tick_hz = 200.0;              // output rate (and the paper EKF's period 1/Ts)
  double gyro_range_rad_s = 34.906585; // when IMU samples do not carry it
  PaperEkfConfig paper;                // tick_hz and gyro range are taken from above
  QuadratureTrackerConfig own;
};

// Reads keys: method, tick_hz, gyro_range_rad_s, paper.{...}, own.{...} (see the shipped
// config/rate_estimator.yaml). Does not call finish(): the caller may read more keys.
void load(ConfigMap& map, RateEstimatorConfig& config);

// Throws std::runtime_error when this CPU cannot run the estimators as built (isa.hpp).
std::unique_ptr<Estimator> make_estimator(const RateEstimatorConfig& config);

std::optional<Method> parse_method(const std::string& name);

}  // namespace flydar::rate
