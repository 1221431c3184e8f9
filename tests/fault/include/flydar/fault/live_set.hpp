#pragma once
// A running onboard service set for fault and load tests: flydar-sim (real time, hovering at a
// constant spin, MAVLink over UDP and the RPLIDAR protocol on a pty) feeding flydar-imu-gateway,
// flydar-laser-gateway, flydar-rate-estimator and flydar-scan-assembler, all started by
// flydar-launch from a set file written at test time (optionally flydar-record as well), on the
// test's own DDS domain. TopicMonitor subscribes to the set's outputs and keeps, per topic, the
// message count, sequence gaps (lost samples on a reliable topic) and the arrival time of the
// last message, so a test can see a consumer resume after a fault.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "flydar/testing/process.hpp"

namespace flydar::fault {

struct SetOptions {
  std::string dir;               // folder for the set file, sim config, logs (created)
  int domain = 0;                // DDS domain of every process
  double imu_rate_hz = 200.0;    // HIGHRES_IMU rate of the simulated autopilot
  double hover_s = 30.0;         // length of the hover (the sim adds ~10 s of spin-up and landing)
  bool record = false;           // also run flydar-record -o <record_path>
  std::string record_path;
  std::vector<std::string> record_args;  // extra recorder arguments
  std::string restart = "always";        // restart policy of the onboard services
  std::vector<std::string> sim_args;     // extra simulator arguments (e.g. --laser-unplug-at 8)
  // Extra arguments per onboard service (e.g. {"imu-gateway", {"--read-period-ms", "0"}}).
  std::map<std::string, std::vector<std::string>> service_args;
  std::map<std::string, std::string> env;  // extra environment of the launcher and every service
};

class LiveSet {
 public:
  explicit LiveSet(const SetOptions& options);
  ~LiveSet();
  LiveSet(const LiveSet&) = delete;
  LiveSet& operator=(const LiveSet&) = delete;

  // The newest pid the launcher reported for `service` ("started NAME (pid N...)"), if any.
  std::optional<pid_t> pid_of(const std::string& service) const;
  // Waits until the launcher has started `service` more than `starts` times; its new pid.
  std::optional<pid_t> wait_for_start(const std::string& service, int starts, std::chrono::milliseconds timeout) const;
  int starts_of(const std::string& service) const;
  flydar::testing::ChildProcess& launcher() { return *launcher_; }
  const std::string& log_dir() const { return log_dir_; }
  // Names of the onboard services in the set (and "recorder" when recording).
  static std::vector<std::string> onboard_services();

 private:
  std::string log_dir_;
  std::unique_ptr<flydar::testing::ChildProcess> launcher_;
};

struct TopicStats {
  std::uint64_t messages = 0;
  std::uint64_t items = 0;          // samples carried (flydar/laser: ranges; others: messages)
  std::uint64_t seq_gaps = 0;       // messages missing between consecutive sequence numbers
  std::uint64_t seq_restarts = 0;   // sequence went back (the publisher restarted)
  std::int64_t last_arrival_ns = 0; // monotonic_now_ns() of the last message (0: none yet)
  std::int64_t last_good_arrival_ns = 0;  // of the last useful one (flydar/rate: tracking)
};

class TopicMonitor {
 public:
  // Subscribes (reliable, as the services publish) to flydar/imu, flydar/rate, flydar/laser,
  // flydar/scan and flydar/health on `domain`. Without `streams`, only to flydar/scan and
  // flydar/health: the publishers then carry their deployed load (one consumer per stream).
  explicit TopicMonitor(int domain, bool streams = true);
  ~TopicMonitor();
  TopicStats stats(const std::string& topic) const;
  // Waits until `topic` gets a useful message (flydar/rate: state tracking; others: any) that
  // arrived after `after_ns` (monotonic); its arrival time, or nullopt on timeout.
  std::optional<std::int64_t> wait_for_message_after(const std::string& topic, std::int64_t after_ns,
                                                     std::chrono::milliseconds timeout) const;
  // Newest Health counters per service: samples_in, samples_out, rejected, dropped.
  struct HealthView {
    std::uint64_t samples_in = 0, samples_out = 0, rejected = 0, dropped = 0;
    double cpu_percent = 0.0, rss_mb = 0.0;
    std::uint32_t pid = 0;
    std::map<std::string, std::uint64_t> dropped_by_reason;
  };
  std::map<std::string, HealthView> health() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace flydar::fault
