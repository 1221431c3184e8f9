#pragma once
// flydar-ground's node: subscribes the system's output topics, feeds the core's view model,
// forwards to the Foxglove server, shows the terminal view and writes snapshots.
//
//   reads   flydar/rate, flydar/scan            (best effort with --best-effort)
//           flydar/pose, flydar/map, flydar/health      (reliable; map and health transient local)
//           flydar/truth/rate, flydar/truth/pose (if a simulator publishes them; best effort with --best-effort)
//   writes  flydar/health (its own)
//   serves  ws://bind:port, subprotocol foxglove.websocket.v1 (channels: foxglove/messages.hpp)
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "flydar/common/cli.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/ground/config.hpp"
#include "flydar/ground/foxglove/messages.hpp"
#include "flydar/ground/foxglove/server.hpp"
#include "flydar/ground/view_model.hpp"

namespace flydar::ground {

class GroundNode {
 public:
  // Throws ConfigError (bad DDS profile) or std::runtime_error (Foxglove port taken).
  GroundNode(const GroundConfig& config, const cli::CommonOptions& common);
  ~GroundNode();
  // Runs until SIGINT/SIGTERM, 'q' or the configured duration; writes the exit snapshot.
  int run();
  // Asks for a snapshot from any thread or a signal handler (async-signal-safe).
  static void request_snapshot();

 private:
  template <typename T>
  void subscribe(std::string_view topic, bool best_effort, void (GroundNode::*handler)(const T&));
  void on_rate(const msg::RateEstimate& m);
  void on_scan(const msg::PlanarScan& m);
  void on_pose(const msg::Pose2DStamped& m);
  void on_map(const msg::OccupancyGrid& m);
  void on_health(const msg::Health& m);
  void on_truth_rate(const msg::TruthRate& m);
  void on_truth_pose(const msg::TruthPose& m);
  void accepted(bool ok, const char* topic);
  // Runs feed(arrival_ns) under the lock (it hands the sample to view_) and counts the outcome.
  template <typename Feed>
  bool to_view(const char* topic, Feed&& feed);
  void publish(foxglove::Feed feed, std::int64_t stamp_ns, const std::function<std::string()>& make);
  void snapshot(const char* why);
  void show(bool tty_screen);
  void update_own_health();

  GroundConfig config_;
  dds::Node node_;
  std::mutex mutex_;  // guards view_ and the decimators
  GroundView view_;
  foxglove::Decimator rate_decimator_;
  foxglove::Decimator truth_decimator_;
  foxglove::Decimator trajectory_decimator_;
  std::unique_ptr<foxglove::Server> foxglove_;
  std::map<foxglove::Feed, foxglove::ChannelId> channels_;
  std::vector<std::shared_ptr<void>> readers_;               // destroyed before node_
  std::vector<std::function<std::uint64_t()>> reader_drops_;  // samples a reader's history refused
  std::uint64_t reported_drops_ = 0, reported_fox_drops_ = 0, reported_fox_out_ = 0;
  std::string last_snapshot_;
};

}  // namespace flydar::ground
