#pragma once
// An output of flydar-sim: a Sink fed the simulation's events, serviced regularly so it can
// read requests and write what is due (device pacing), and finished at the end.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flydar/sim/types.hpp"

namespace flydar::sim::app {

class Output : public Sink {
 public:
  // Called after each simulation chunk with the simulated time reached (live: the host clock).
  virtual void service(std::int64_t /*now_ns*/) {}
  // End of the run: flush and report. `now_ns` is the final simulated time.
  virtual void finish(std::int64_t /*now_ns*/) {}
  // One line for the log.
  virtual std::string summary() const = 0;
};

// Forwards every event to several outputs.
class Fanout : public Sink {
 public:
  void add(std::unique_ptr<Output> o) { outputs_.push_back(std::move(o)); }
  void on_truth(const TruthState& s) override {
    for (auto& o : outputs_) o->on_truth(s);
  }
  void on_imu(const ImuMeasurement& m) override {
    for (auto& o : outputs_) o->on_imu(m);
  }
  void on_laser(const LaserSample& l) override {
    for (auto& o : outputs_) o->on_laser(l);
  }
  std::vector<std::unique_ptr<Output>>& outputs() { return outputs_; }

 private:
  std::vector<std::unique_ptr<Output>> outputs_;
};

}  // namespace flydar::sim::app
