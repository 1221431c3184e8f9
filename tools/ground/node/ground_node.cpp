#include "ground_node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "convert.hpp"
#include "flydar/common/shutdown.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/ground/keyboard.hpp"
#include "flydar/ground/snapshot.hpp"
#include "flydar/ground/terminal_view.hpp"

namespace flydar::ground {
namespace {
constexpr std::size_t kTrajectoryPoses = 5000;  // poses per Foxglove trajectory message
std::atomic<bool> g_snapshot_requested{false};
void on_sigusr1(int) { g_snapshot_requested.store(true); }

// "ground-20261214-203804" from the host clock.
std::string snapshot_base(std::int64_t utc_ns) {
  const std::string iso = format_utc(utc_ns);  // 2026-12-14T20:38:04.123Z
  std::string compact = "ground-";
  for (char c : iso.substr(0, 19)) {
    if (c == 'T') compact += '-';
    else if (c != '-' && c != ':') compact += c;
  }
  return compact;
}
}  // namespace

void GroundNode::request_snapshot() { g_snapshot_requested.store(true); }

GroundNode::GroundNode(const GroundConfig& config, const cli::CommonOptions& common)
    : config_(config),
      node_("ground", common),
      view_(config.model),
      rate_decimator_(config.foxglove.rate_publish_hz),
      truth_decimator_(config.foxglove.rate_publish_hz),
      trajectory_decimator_(config.foxglove.trajectory_publish_hz) {
  if (config_.foxglove.port != 0) {
    ws::ServerOptions o;
    o.bind_address = config_.foxglove.bind_address;
    o.port = config_.foxglove.port;
    o.max_clients = config_.foxglove.max_clients;
    o.queue_max_bytes = config_.foxglove.client_queue_max_bytes;
    o.queue_max_frames = config_.foxglove.client_queue_max_frames;
    o.ping_period_s = config_.foxglove.ping_period_s;
    o.idle_timeout_s = config_.foxglove.idle_timeout_s;
    foxglove_ = std::make_unique<foxglove::Server>(o, "flydar-ground");
    for (const auto& [feed, def] : foxglove::channel_definitions()) {
      channels_[feed] = foxglove_->add_channel({def.topic, def.schema_name, def.schema, def.latched});
    }
    spdlog::info("Foxglove WebSocket server on ws://{}:{} ({})", o.bind_address, foxglove_->port(), foxglove::kSubprotocol);
  }
  const bool be = config_.best_effort;
  subscribe<msg::RateEstimate>(topics::kRate, be, &GroundNode::on_rate);
  subscribe<msg::PlanarScan>(topics::kScan, be, &GroundNode::on_scan);
  subscribe<msg::Pose2DStamped>(topics::kPose, false, &GroundNode::on_pose);
  subscribe<msg::OccupancyGrid>(topics::kMap, false, &GroundNode::on_map);
  subscribe<msg::Health>(topics::kHealth, false, &GroundNode::on_health);
  subscribe<msg::TruthRate>(topics::kTruthRate, be, &GroundNode::on_truth_rate);
  subscribe<msg::TruthPose>(topics::kTruthPose, be, &GroundNode::on_truth_pose);
  spdlog::info("subscribed ({} readers for the streams)", be ? "best-effort" : "reliable");
}

GroundNode::~GroundNode() {
  readers_.clear();   // no callback may run into a half-destroyed node
  foxglove_.reset();
}

template <typename T>
void GroundNode::subscribe(std::string_view topic, bool best_effort, void (GroundNode::*handler)(const T&)) {
  dds::EndpointOptions opt;
  opt.best_effort = best_effort;
  auto reader = std::make_shared<dds::Reader<T>>(
      node_.participant(), topic, [this, handler](const T& m, const auto&) { (this->*handler)(m); }, opt);
  reader_drops_.push_back([r = reader.get()] { return r->rejected(); });
  readers_.push_back(reader);
}

void GroundNode::accepted(bool ok, const char* topic) {
  if (ok) {
    node_.health().in();
  } else {
    node_.health().reject(std::string("invalid ") + topic);
  }
}

void GroundNode::publish(foxglove::Feed feed, std::int64_t stamp_ns, const std::function<std::string()>& make) {
  if (!foxglove_) return;
  foxglove_->publish(channels_.at(feed), static_cast<std::uint64_t>(std::max<std::int64_t>(stamp_ns, 0)), make);
}

template <typename Feed>
bool GroundNode::to_view(const char* topic, Feed&& feed) {
  bool ok;
  {
    std::lock_guard lock(mutex_);
    ok = feed(host_now_ns());
  }
  accepted(ok, topic);
  return ok;
}

void GroundNode::on_rate(const msg::RateEstimate& m) {
  const RateSample s = from_msg(m);
  bool keep = false;
  to_view("rate", [&](std::int64_t now) {
    if (!view_.on_rate(s, now)) return false;
    keep = rate_decimator_.keep(s.stamp_ns);
    return true;
  });
  if (keep) publish(foxglove::Feed::Rate, s.stamp_ns, [&] { return foxglove::encode_rate(s); });
}

void GroundNode::on_scan(const msg::PlanarScan& m) {
  const ScanSample s = from_msg(m);
  std::optional<PoseSample> pose;  // the scan is drawn where SLAM last put the vehicle
  if (to_view("scan", [&](std::int64_t now) {
        pose = view_.pose();
        return view_.on_scan(s, now);
      })) {
    publish(foxglove::Feed::Scan, s.end_ns, [&] { return foxglove::encode_laser_scan(s, pose ? &*pose : nullptr); });
  }
}

void GroundNode::on_pose(const msg::Pose2DStamped& m) {
  const PoseSample s = from_msg(m);
  std::optional<std::vector<PoseSample>> trajectory;  // copied (thinned) under the lock when due, encoded outside
  if (!to_view("pose", [&](std::int64_t now) {
        if (!view_.on_pose(s, now)) return false;
        if (trajectory_decimator_.keep(s.stamp_ns)) trajectory = foxglove::thin_poses(view_.trajectory(), kTrajectoryPoses);
        return true;
      })) {
    return;
  }
  publish(foxglove::Feed::Pose, s.stamp_ns, [&] { return foxglove::encode_pose(s); });
  if (trajectory) {
    publish(foxglove::Feed::Trajectory, s.stamp_ns, [&] { return foxglove::encode_trajectory(*trajectory, s.stamp_ns, kTrajectoryPoses); });
  }
}

void GroundNode::on_map(const msg::OccupancyGrid& m) {
  const MapSample s = from_msg(m);
  if (to_view("map", [&](std::int64_t now) { return view_.on_map(s, now); })) {
    publish(foxglove::Feed::Map, s.stamp_ns, [&] { return foxglove::encode_grid(s); });
  }
}

void GroundNode::on_health(const msg::Health& m) {
  const HealthSample s = from_msg(m);
  if (to_view("health", [&](std::int64_t now) { return view_.on_health(s, now); })) {
    publish(foxglove::Feed::Health, s.stamp_ns, [&] { return foxglove::encode_health(s); });
  }
}

void GroundNode::on_truth_rate(const msg::TruthRate& m) {
  const TruthRateSample s = from_msg(m);
  bool keep = false;  // truth comes at the IMU rate: thinned like the estimate
  to_view("truth/rate", [&](std::int64_t now) {
    if (!view_.on_truth_rate(s, now)) return false;
    keep = truth_decimator_.keep(s.stamp_ns);
    return true;
  });
  if (keep) publish(foxglove::Feed::TruthRate, s.stamp_ns, [&] { return foxglove::encode_truth_rate(s); });
}

void GroundNode::on_truth_pose(const msg::TruthPose& m) {
  const TruthPoseSample s = from_msg(m);
  to_view("truth/pose", [&](std::int64_t now) { return view_.on_truth_pose(s, now); });
}

void GroundNode::snapshot(const char* why) {
  std::optional<OccupancyMap> map;
  std::vector<PoseSample> trajectory;
  {
    std::lock_guard lock(mutex_);
    if (view_.map()) map = view_.map()->map;
    trajectory = view_.trajectory();
  }
  if (!map && trajectory.empty()) {
    spdlog::info("snapshot ({}): no map or trajectory received yet, nothing written", why);
    last_snapshot_ = "(nothing to write yet)";
    return;
  }
  try {
    const std::string name = unique_snapshot_name(config_.snapshot_dir, snapshot_base(host_now_ns()));
    const auto files = write_snapshot(config_.snapshot_dir, name, map ? &*map : nullptr, trajectory);
    last_snapshot_ = config_.snapshot_dir + "/" + name + "_*";
    spdlog::info("snapshot ({}): {}{}{}", why, map ? files.map_yaml + " " + files.map_pgm + " " + files.map_png : std::string(),
                 map && !trajectory.empty() ? " " : "", files.trajectory_tum);
  } catch (const std::exception& e) {
    node_.health().drop("snapshot_failed");
    last_snapshot_ = std::string("FAILED: ") + e.what();
    spdlog::error("snapshot ({}) failed: {}", why, e.what());
  }
}

void GroundNode::show(bool screen) {
  GroundState st;
  {
    std::lock_guard lock(mutex_);
    st = view_.state(host_now_ns());
  }
  if (screen) {
    ScreenInfo info;
    if (foxglove_) {
      info.foxglove = fmt::format("ws://{}:{} ({} client{})", config_.foxglove.bind_address, foxglove_->port(),
                                  foxglove_->clients(), foxglove_->clients() == 1 ? "" : "s");
    }
    info.last_snapshot = last_snapshot_;
    info.color = ::isatty(STDOUT_FILENO);
    std::fputs(render_screen(st, info).c_str(), stdout);
  } else {
    std::fputs((render_status_line(st) + "\n").c_str(), stdout);
  }
  std::fflush(stdout);
}

void GroundNode::update_own_health() {
  std::uint64_t drops = 0;
  for (const auto& f : reader_drops_) drops += f();
  if (drops > reported_drops_) node_.health().drop("reader_history_full", drops - reported_drops_);
  reported_drops_ = std::max(drops, reported_drops_);
  std::size_t stale = 0;
  {
    std::lock_guard lock(mutex_);
    stale = view_.state(host_now_ns()).stale_services;
  }
  if (foxglove_) {
    const auto c = foxglove_->counters();
    if (c.socket.frames_dropped > reported_fox_drops_) node_.health().drop("foxglove_slow_client", c.socket.frames_dropped - reported_fox_drops_);
    if (c.messages_queued > reported_fox_out_) node_.health().out(c.messages_queued - reported_fox_out_);
    reported_fox_drops_ = c.socket.frames_dropped;
    reported_fox_out_ = c.messages_queued;
  }
  if (stale > 0) {
    node_.health().status(1, fmt::format("{} service{} stale", stale, stale == 1 ? "" : "s"));
  } else {
    node_.health().status(0, "");
  }
}

int GroundNode::run() {
  struct sigaction sa{};
  sa.sa_handler = on_sigusr1;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &sa, nullptr);

  const bool tty = ::isatty(STDOUT_FILENO);
  const bool screen = config_.view == ViewMode::Full || (config_.view == ViewMode::Auto && tty);
  const bool status = config_.view == ViewMode::Status || (config_.view == ViewMode::Auto && !tty);
  Keyboard keys;  // raw key presses while it lives (terminal on stdin only)
  const std::int64_t start = monotonic_now_ns();
  const std::int64_t period = s_to_ns(screen ? config_.view_period_s : config_.status_period_s);
  std::int64_t next_view = start + (screen ? 0 : period), next_health = start;
  bool quit = false;
  while (!quit && !shutdown::wait_for(std::chrono::milliseconds(50))) {
    const std::int64_t now = monotonic_now_ns();
    if (config_.duration_s > 0 && now - start >= s_to_ns(config_.duration_s)) break;
    while (auto key = keys.poll()) {
      if (*key == 's' || *key == 'S') snapshot("key");
      if (*key == 'q' || *key == 'Q') quit = true;
    }
    if (g_snapshot_requested.exchange(false)) snapshot("SIGUSR1");
    if ((screen || status) && now >= next_view) {
      show(screen);
      next_view = now + period;
    }
    if (now >= next_health) {
      update_own_health();
      next_health = now + kNsPerSec;
    }
  }
  if (shutdown::signal_number() != 0) spdlog::info("signal {}: shutting down", shutdown::signal_number());
  if (config_.snapshot_at_exit) snapshot("exit");
  if (screen || status) show(false);  // a last status line stays on the terminal / in the log
  return cli::kExitOk;
}

}  // namespace flydar::ground
