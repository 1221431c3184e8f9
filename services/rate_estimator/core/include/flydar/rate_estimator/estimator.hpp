#pragma once
// One interface for every rate estimator ("paper", "own").
//
// Feed IMU samples in time order with add(); ask for the estimate at a tick instant with tick().
// add() screens its input first (shared by every method): samples with a non-finite gyro, or a
// time not after the previous sample, are rejected with a counted reason; a non-finite
// magnetometer keeps the gyro and drops the magnetometer reading; a magnetometer flagged fresh
// with exactly the previous values is a stuck sensor ("mag_repeated") and is not used. Time
// jumping back by more than a second restarts the estimator ("time_reset").
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate {

class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual Method method() const = 0;

  // One IMU sample. Returns false if it was rejected (see counters()).
  bool add(const ImuInput& sample);
  // The estimate at tick instant t_ns (normally within one IMU period of the newest sample).
  virtual RateOutput tick(std::int64_t t_ns) = 0;
  // Forgets everything (as at construction).
  virtual void reset() = 0;

  // Rejected inputs by reason, and events (relock, lock_lost, gyro_inverted, ...), since start.
  const std::map<std::string, std::uint64_t>& rejections() const { return rejections_; }
  const std::map<std::string, std::uint64_t>& events() const { return events_; }
  std::uint64_t samples_accepted() const { return accepted_; }

 protected:
  virtual void add_screened(const ImuInput& sample) = 0;
  void count_event(const char* name) { ++events_[name]; }
  void count_rejection(const char* name) { ++rejections_[name]; }

 private:
  std::map<std::string, std::uint64_t> rejections_;
  std::map<std::string, std::uint64_t> events_;
  std::uint64_t accepted_ = 0;
  bool have_last_ = false;
  std::int64_t last_t_ns_ = 0;
  double last_mag_[3] = {0, 0, 0};
  bool have_mag_ = false;
};

}  // namespace flydar::rate
