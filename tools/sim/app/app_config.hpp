#pragma once
// Configuration of the flydar-sim executable: the simulation (SimConfig), the autopilot's
// MAVLink stream, the RPLIDAR device, and where the outputs go. One YAML file holds it all
// (top-level SimConfig keys, plus sections mavlink, rplidar and output); flags override it.
#include <cstdint>
#include <string>
#include <vector>

#include "flydar/common/cli.hpp"
#include "flydar/common/config.hpp"
#include "flydar/sim/config.hpp"
#include "flydar/sim/mavlink.hpp"
#include "flydar/sim/rplidar.hpp"

namespace flydar::sim::app {

struct OutputConfig {
  std::vector<std::string> mavlink;   // udp://host:port, udpout://host:port, serial:///dev/x:baud, pty, FILE(.tlog)
  std::string mavlink_link;           // stable symlink to the MAVLink pty
  std::uint32_t mavlink_baud = 921600;  // pacing of the MAVLink pty (Pixracer USB/TELEM rate)
  std::string laser;                  // pty or FILE (raw RPLIDAR bytes after a scan request)
  std::string laser_link;             // stable symlink to the laser pty
  std::string laser_mode = "sensitivity";  // FILE output: standard | express | boost | sensitivity
  std::vector<double> laser_unplug_at_s;   // instants (since the start) the laser pty disappears ...
  double laser_unplug_for_s = 1.0;         // ... and reappears after this long (same link)
  std::string imu_csv;                // IMU stream as CSV
  std::string truth_dir;              // truth CSVs (rate, pose, laser), TUM trajectory, config
  std::string picture;                // PNG: world, flown trajectory, one revolution of laser hits
  bool dds = false;                   // publish ImuSample, RangeBatch and truth on DDS
  bool dds_truth_only = false;        // with dds: truth only (the device streams go through the gateways)
  int laser_batch = 400;              // samples per RangeBatch (25 ms at 16 kHz)
  bool fast = false;                  // as fast as possible instead of real time
  std::string start = "";             // now | epoch | <ns>; default: now in real time, epoch with --fast
  bool quiet = false;                 // no progress bar
};

struct AppConfig {
  SimConfig sim;
  mavlink::MavlinkConfig mavlink;
  rplidar::DeviceConfig rplidar;
  OutputConfig output;
};

// Loads `path` (empty: defaults only) with the scenario preset chosen by `scenario_override`
// or the file. ConfigError on any bad or unknown key.
AppConfig load_app_config(const std::string& path, const std::string& scenario_override);

// Scan mode id for a name (standard, express, boost, sensitivity); -1 if unknown.
int scan_mode_id(const std::string& name);

}  // namespace flydar::sim::app
