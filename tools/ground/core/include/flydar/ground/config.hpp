#pragma once
// Configuration of flydar-ground: one defaulted struct, loaded from YAML (tools/ground/config/
// ground.yaml shows every key) and overridden by flags. Units in the names.
#include <cstdint>
#include <string>

#include "flydar/common/config.hpp"
#include "flydar/ground/link_stats.hpp"

namespace flydar::ground {

enum class ViewMode {
  Auto,    // full screen on a terminal, a status line otherwise
  Full,    // ANSI full-screen redraw every view_period_s
  Status,  // one compact line every status_period_s
  None     // no view (logs only)
};

struct FoxgloveConfig {
  std::uint16_t port = 8765;                        // 0: no Foxglove server
  std::string bind_address = "127.0.0.1";           // "0.0.0.0" to serve other hosts
  double rate_publish_hz = 50.0;                    // the rate stream is thinned to this (plots need no more)
  double trajectory_publish_hz = 1.0;               // whole-trajectory channel
  std::size_t max_clients = 16;
  std::size_t client_queue_max_bytes = 16u << 20;   // per client; beyond, oldest data messages are dropped
  std::size_t client_queue_max_frames = 1024;
  double ping_period_s = 10.0;
  double idle_timeout_s = 30.0;
};

struct ViewConfig {
  double stale_after_s = 3.0;                 // a service without Health for this long is stale
  std::size_t trajectory_max_poses = 1000000; // oldest poses are forgotten beyond (and counted)
  LinkConfig link;
};

struct GroundConfig {
  bool best_effort = false;              // best-effort readers for the high-rate streams (rate, scan, truth)
  std::string snapshot_dir = "snapshots";
  bool snapshot_at_exit = true;
  ViewMode view = ViewMode::Auto;
  double view_period_s = 0.5;            // full-screen redraw period
  double status_period_s = 5.0;          // status-line period
  double duration_s = 0.0;               // > 0: exit after this long (tests, scripted runs)
  ViewConfig model;
  FoxgloveConfig foxglove;
};

// Reads every key present (unknown keys, wrong types, out-of-range values -> ConfigError).
void load_config(ConfigMap& map, GroundConfig& config);

}  // namespace flydar::ground
