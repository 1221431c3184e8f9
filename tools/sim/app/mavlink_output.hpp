#pragma once
// The simulated autopilot's MAVLink stream to UDP, a pseudo-terminal, a serial port or files
// (raw bytes, or a QGroundControl .tlog).
#include <memory>
#include <string>
#include <vector>

#include "app_config.hpp"
#include "output.hpp"

namespace flydar::sim::app {

class MavlinkOutput : public Output {
 public:
  // Opens every target; cli::UsageError for a malformed one, std::runtime_error if it cannot be opened.
  MavlinkOutput(const AppConfig& config, const std::vector<std::string>& targets);
  ~MavlinkOutput() override;
  void on_truth(const TruthState& s) override { airborne_ = s.airborne; }
  void on_imu(const ImuMeasurement& m) override;
  void service(std::int64_t now_ns) override;
  void finish(std::int64_t now_ns) override;
  std::string summary() const override;

  struct Target;

 private:
  mavlink::Streamer streamer_;
  std::vector<std::unique_ptr<Target>> targets_;
  bool airborne_ = false;
  std::uint64_t packets_ = 0;
};

}  // namespace flydar::sim::app
