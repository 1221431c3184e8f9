#pragma once
// What every service node needs besides its core: logging, the participant, health counters
// published at 1 Hz on flydar/health, and shutdown on SIGINT/SIGTERM.
//
//   flydar::dds::Node node("rate-estimator", common_options);   // after parsing the CLI
//   dds::Reader<msg::ImuSample> in(node.participant(), topics::kImu, on_imu);
//   node.health().in(); ...
//   while (!flydar::shutdown::wait_for(100ms)) {}
//   // readers/writers go out of scope before node (declare node first)
#include <condition_variable>
#include <memory>
#include <string>
#include <thread>

#include "flydar/common/cli.hpp"
#include "flydar/common/health.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/writer.hpp"

namespace flydar::dds {

class HealthPublisher {
 public:
  // Publishes a Health sample for `service` every `period_s` from `counters` (own thread).
  HealthPublisher(Participant& participant, std::string service, HealthCounters& counters, double period_s = 1.0);
  ~HealthPublisher();
  // Publishes one sample now (also done once at destruction).
  void publish_now();

 private:
  void run();
  Writer<msg::Health> writer_;
  std::string service_;
  HealthCounters& counters_;
  double period_s_;
  std::int64_t start_ns_;
  bool stop_ = false;  // under stop_mutex_; the thread sleeps a whole period on stop_cv_
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  std::thread thread_;
  std::mutex mutex_;
  double last_cpu_s_ = 0.0;
  std::int64_t last_wall_ns_ = 0;
};

class Node {
 public:
  // Initialises logging (logger named `service`), installs signal handlers, creates the
  // participant from options.dds_profile, starts health publishing.
  Node(const std::string& service, const cli::CommonOptions& options, bool publish_health = true);
  ~Node();
  Participant& participant() { return *participant_; }
  HealthCounters& health() { return health_; }
  const std::string& service() const { return service_; }

 private:
  std::string service_;
  HealthCounters health_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<HealthPublisher> health_publisher_;
};

// CPU time of this process, s; resident set size, MiB.
double process_cpu_seconds();
double process_rss_mb();

}  // namespace flydar::dds
