#pragma once
// The laser as an RPLIDAR device: on a pseudo-terminal it answers requests as the device does
// (and can be unplugged and plugged in again at scheduled instants); to a file it writes the byte
// stream a scan request in the configured mode produces.
#include <cstdio>
#include <memory>
#include <string>

#include "app_config.hpp"
#include "output.hpp"
#include "pty_link.hpp"

namespace flydar::sim::app {

class LaserOutput : public Output {
 public:
  LaserOutput(const AppConfig& config, std::int64_t start_ns);
  ~LaserOutput() override;
  void on_laser(const LaserSample& s) override;
  void service(std::int64_t now_ns) override;
  void finish(std::int64_t now_ns) override;
  std::string summary() const override;

 private:
  void forward_output();
  AppConfig cfg_;
  std::int64_t start_ns_;
  rplidar::Device device_;
  std::unique_ptr<PtyLink> link_;
  std::FILE* file_ = nullptr;
  std::uint64_t file_bytes_ = 0;
  std::size_t next_unplug_ = 0;
  std::int64_t replug_at_ns_ = 0;
  int unplugs_ = 0;
};

}  // namespace flydar::sim::app
