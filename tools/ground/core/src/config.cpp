#include "flydar/ground/config.hpp"

#include <limits>

namespace flydar::ground {

void load_config(ConfigMap& map, GroundConfig& c) {
  constexpr double kBig = std::numeric_limits<double>::max();
  map.get("best_effort", c.best_effort);
  map.get("snapshot_dir", c.snapshot_dir);
  map.get("snapshot_at_exit", c.snapshot_at_exit);
  map.get_enum("view", c.view,
               {{"auto", ViewMode::Auto}, {"full", ViewMode::Full}, {"status", ViewMode::Status}, {"none", ViewMode::None}});
  map.get("view_period_s", c.view_period_s, 0.05, 60.0);
  map.get("status_period_s", c.status_period_s, 0.1, 3600.0);
  map.get("duration_s", c.duration_s, 0.0, kBig);
  map.get("stale_after_s", c.model.stale_after_s, 0.1, 3600.0);
  map.get("trajectory_max_poses", c.model.trajectory_max_poses, std::size_t{1}, std::size_t{100000000});

  ConfigMap link = map.section("link");
  link.get("rate_window_s", c.model.link.rate_window_s, 0.1, 600.0);
  link.get("latency_window", c.model.link.latency_window, std::size_t{1}, std::size_t{1000000});
  link.get("reorder_window", c.model.link.reorder_window, std::uint32_t{0}, std::uint32_t{1u << 30});

  ConfigMap fox = map.section("foxglove");
  int port = c.foxglove.port;
  fox.get("port", port, 0, 65535);
  c.foxglove.port = static_cast<std::uint16_t>(port);
  fox.get("bind_address", c.foxglove.bind_address);
  fox.get("rate_publish_hz", c.foxglove.rate_publish_hz, 0.1, 100000.0);
  fox.get("trajectory_publish_hz", c.foxglove.trajectory_publish_hz, 0.01, 100.0);
  fox.get("max_clients", c.foxglove.max_clients, std::size_t{1}, std::size_t{1024});
  fox.get("client_queue_max_bytes", c.foxglove.client_queue_max_bytes, std::size_t{4096}, std::size_t{1} << 34);
  fox.get("client_queue_max_frames", c.foxglove.client_queue_max_frames, std::size_t{4}, std::size_t{1000000});
  fox.get("ping_period_s", c.foxglove.ping_period_s, 0.1, 3600.0);
  fox.get("idle_timeout_s", c.foxglove.idle_timeout_s, 0.5, 36000.0);
  if (c.foxglove.idle_timeout_s <= c.foxglove.ping_period_s) {
    fox.fail("idle_timeout_s", "must be longer than ping_period_s");
  }
  map.finish();
}

}  // namespace flydar::ground
