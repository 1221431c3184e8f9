#include "flydar/ground/config.hpp"

#include <gtest/gtest.h>

namespace flydar::ground {

TEST(GroundConfig, ShippedFileLoads) {
  ConfigMap map = ConfigMap::load_file(std::string(FLYDAR_SOURCE_DIR) + "/tools/ground/config/ground.yaml");
  GroundConfig c;
  load_config(map, c);
  EXPECT_EQ(c.foxglove.port, 8765);
  EXPECT_EQ(c.foxglove.bind_address, "127.0.0.1");
  EXPECT_EQ(c.snapshot_dir, "snapshots");
  EXPECT_EQ(c.view, ViewMode::Auto);
  EXPECT_DOUBLE_EQ(c.model.stale_after_s, 3.0);
}

TEST(GroundConfig, ReadsEveryKey) {
  ConfigMap map = ConfigMap::from_string(R"(
best_effort: true
snapshot_dir: /tmp/x
snapshot_at_exit: false
view: status
view_period_s: 1.0
status_period_s: 2.0
duration_s: 3.5
stale_after_s: 9
trajectory_max_poses: 50
link: {rate_window_s: 4, latency_window: 10, reorder_window: 5}
foxglove: {port: 0, bind_address: 0.0.0.0, rate_publish_hz: 20, trajectory_publish_hz: 2, max_clients: 2,
           client_queue_max_bytes: 100000, client_queue_max_frames: 10, ping_period_s: 1, idle_timeout_s: 5}
)");
  GroundConfig c;
  load_config(map, c);
  EXPECT_TRUE(c.best_effort);
  EXPECT_FALSE(c.snapshot_at_exit);
  EXPECT_EQ(c.view, ViewMode::Status);
  EXPECT_DOUBLE_EQ(c.duration_s, 3.5);
  EXPECT_EQ(c.model.trajectory_max_poses, 50u);
  EXPECT_EQ(c.model.link.latency_window, 10u);
  EXPECT_EQ(c.model.link.reorder_window, 5u);
  EXPECT_EQ(c.foxglove.port, 0);
  EXPECT_EQ(c.foxglove.bind_address, "0.0.0.0");
  EXPECT_EQ(c.foxglove.client_queue_max_frames, 10u);
  EXPECT_DOUBLE_EQ(c.foxglove.idle_timeout_s, 5.0);
}

TEST(GroundConfig, ErrorsNameTheKey) {
  struct Case {
    const char* yaml;
    const char* key;
  };
  for (const auto& c : std::vector<Case>{{"colour: red", "colour"},
                                         {"foxglove: {port: 70000}", "foxglove.port"},
                                         {"foxglove: {prot: 1}", "foxglove.prot"},
                                         {"view: fancy", "view"},
                                         {"stale_after_s: soon", "stale_after_s"},
                                         {"foxglove: {ping_period_s: 10, idle_timeout_s: 5}", "foxglove.idle_timeout_s"}}) {
    ConfigMap map = ConfigMap::from_string(c.yaml);
    GroundConfig cfg;
    try {
      load_config(map, cfg);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
    }
  }
}

}  // namespace flydar::ground
