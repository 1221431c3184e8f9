// flydar-ground in its own process, fed by this test process over DDS (a unique domain per test
// process), watched through its Foxglove WebSocket server, its status lines and its snapshots.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/ground/base64.hpp"
#include "flydar/ground/snapshot.hpp"
#include "flydar/ground/ws/client.hpp"
#include "flydar/map/map_io.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using testing::bin_path;
using testing::ChildProcess;

constexpr int kMapWidth = 60, kMapHeight = 40;
constexpr std::size_t kScanPoints = 720;

// A port that was free a moment ago (the kernel hands out ephemeral ports in turn).
std::uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  socklen_t len = sizeof sa;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
  ::close(fd);
  return ntohs(sa.sin_port);
}

std::map<std::string, std::string> child_env() {
  return {{"FLYDAR_DDS_DOMAIN", std::to_string(testing::unique_domain())}, {"FLYDAR_LOG_LEVEL", "info"}};
}

msg::OccupancyGrid make_map(std::uint32_t seq) {
  msg::OccupancyGrid g;
  g.stamp(dds::to_msg_time(host_now_ns()));
  g.seq(seq);
  g.resolution_m(0.05f);
  g.width(kMapWidth);
  g.height(kMapHeight);
  g.origin().x(-1.5);
  g.origin().y(-1.0);
  std::vector<std::int8_t> cells(kMapWidth * kMapHeight, 0);
  for (int c = 0; c < kMapWidth; ++c) cells[std::size_t(c)] = 100;                  // a wall along the bottom
  for (int r = 20; r < kMapHeight; ++r) cells[std::size_t(r * kMapWidth + 5)] = -1;  // an unknown strip
  g.data(cells);
  return g;
}

msg::PlanarScan make_scan(std::uint32_t seq) {
  msg::PlanarScan s;
  const std::int64_t end = host_now_ns();
  s.start_stamp(dds::to_msg_time(end - 150'000'000));
  s.end_stamp(dds::to_msg_time(end));
  s.seq(seq);
  s.revolution(seq);
  std::vector<float> angles, ranges;
  for (std::size_t i = 0; i < kScanPoints; ++i) {
    angles.push_back(static_cast<float>(M_PI / 2 - 2 * M_PI * double(i) / kScanPoints));
    ranges.push_back(2.0f);
  }
  s.angles_rad(angles);
  s.ranges_m(ranges);
  s.quality(std::vector<std::uint8_t>(kScanPoints, 100));
  s.range_min_m(0.1f);
  s.range_max_m(12.0f);
  return s;
}

msg::Pose2DStamped make_pose(std::uint32_t seq) {
  msg::Pose2DStamped p;
  p.stamp(dds::to_msg_time(host_now_ns()));
  p.seq(seq);
  p.pose().x(0.1 * seq);
  p.pose().y(0.5);
  p.pose().yaw(0.2);
  return p;
}

// The test's publisher: the topics flydar-ground reads.
struct Publisher {
  Publisher() : participant(options()), map(participant, topics::kMap), scan(participant, topics::kScan),
                pose(participant, topics::kPose), rate(participant, topics::kRate), health(participant, topics::kHealth) {}
  static dds::ParticipantOptions options() {
    dds::ParticipantOptions o;
    o.name = "ground-test-publisher";
    o.domain = testing::unique_domain();
    return o;
  }
  dds::Participant participant;
  dds::Writer<msg::OccupancyGrid> map;
  dds::Writer<msg::PlanarScan> scan;
  dds::Writer<msg::Pose2DStamped> pose;
  dds::Writer<msg::RateEstimate> rate;
  dds::Writer<msg::Health> health;
};

bool wait_for_stderr(ChildProcess& p, const std::string& needle, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (p.stderr_text().find(needle) != std::string::npos) return true;
    if (!p.running()) return p.stderr_text().find(needle) != std::string::npos;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// A Foxglove client on the ground station's server: reads serverInfo and the channels.
struct Foxglove {
  explicit Foxglove(std::uint16_t port) : client("127.0.0.1", port, {"foxglove.websocket.v1"}) {
    for (int i = 0; i < 2; ++i) {
      auto m = client.receive(5s);
      if (!m) break;
      const json j = json::parse(m->payload);
      if (j["op"] == "serverInfo") server_name = j["name"];
      if (j["op"] == "advertise") {
        for (const auto& c : j["channels"]) channels[c["topic"]] = {c["id"].get<std::uint32_t>(), c["schemaName"].get<std::string>()};
      }
    }
  }
  void subscribe(const std::string& topic, std::uint32_t id) {
    client.send(ground::ws::Opcode::Text,
                json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channels.at(topic).first}}}}}.dump());
  }
  // The next Message Data payload for subscription `id` (others are skipped), or null JSON.
  json next(std::uint32_t id, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      auto m = client.receive(100ms);
      if (!m || m->opcode != ground::ws::Opcode::Binary || m->payload.size() < 13) continue;
      std::uint32_t sub = 0;
      for (int k = 0; k < 4; ++k) sub |= std::uint32_t(std::uint8_t(m->payload[std::size_t(1 + k)])) << (8 * k);
      if (sub == id) return json::parse(m->payload.substr(13));
    }
    return json();
  }
  ground::ws::Client client;
  std::string server_name;
  std::map<std::string, std::pair<std::uint32_t, std::string>> channels;  // topic -> (id, schema name)
};

std::string find_file(const std::string& dir, const std::string& suffix) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().string();
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) return name;
  }
  return "";
}
}  // namespace

// The map is published before the ground station starts (transient local): the late joiner gets
// it at once and serves it as a foxglove.Grid; scans arrive as foxglove.LaserScan placed at the
// SLAM pose; SIGUSR1 writes a snapshot that parses back; SIGTERM ends cleanly with another one.
TEST(GroundTwoProcess, LateJoinMapFoxgloveScanAndGridSnapshots) {
  Publisher pub;
  const auto published_map = make_map(7);
  ASSERT_TRUE(pub.map.write(published_map));

  const std::string dir = testing::temp_dir("ground-snap");
  const std::uint16_t port = free_port();
  ChildProcess ground(bin_path("flydar-ground"),
                      {"--view", "status", "--foxglove-port", std::to_string(port), "--snapshot-dir", dir, "--duration-s", "90"},
                      child_env());
  ASSERT_TRUE(wait_for_stderr(ground, "Foxglove WebSocket server on", 15s)) << ground.stderr_text();

  Foxglove fox(port);
  EXPECT_EQ(fox.server_name, "flydar-ground");
  ASSERT_TRUE(fox.channels.count("/flydar/map"));
  EXPECT_EQ(fox.channels["/flydar/map"].second, "foxglove.Grid");
  EXPECT_EQ(fox.channels["/flydar/scan"].second, "foxglove.LaserScan");
  EXPECT_EQ(fox.channels["/flydar/pose"].second, "foxglove.PoseInFrame");
  fox.subscribe("/flydar/map", 1);
  fox.subscribe("/flydar/scan", 2);

  // Late join: the map written before the ground station existed arrives without a new write.
  const json grid = fox.next(1, 20s);
  ASSERT_FALSE(grid.is_null()) << "no Grid within 20 s\n" << ground.stderr_text();
  EXPECT_EQ(grid["column_count"], kMapWidth);
  EXPECT_EQ(grid["frame_id"], "map");
  EXPECT_DOUBLE_EQ(grid["pose"]["position"]["x"].get<double>(), -1.5);
  const auto cells = ground::base64_decode(grid["data"].get<std::string>());
  ASSERT_TRUE(cells.has_value());
  ASSERT_EQ(cells->size(), published_map.data().size());
  for (std::size_t i = 0; i < cells->size(); ++i) {
    ASSERT_EQ(static_cast<std::int8_t>((*cells)[i]), published_map.data()[i]) << "cell " << i;
  }

  // Poses and scans: the scan is drawn where SLAM says the vehicle is.
  ASSERT_TRUE(pub.scan.wait_for_matched(1, 15s));
  ASSERT_TRUE(pub.pose.wait_for_matched(1, 15s));
  json scan;
  for (std::uint32_t k = 0; k < 100 && scan.is_null(); ++k) {
    pub.pose.write(make_pose(k));
    std::this_thread::sleep_for(20ms);
    pub.scan.write(make_scan(k));
    scan = fox.next(2, 200ms);
  }
  ASSERT_FALSE(scan.is_null()) << "no LaserScan\n" << ground.stderr_text();
  EXPECT_EQ(scan["ranges"].size(), kScanPoints);
  EXPECT_FLOAT_EQ(scan["ranges"][0].get<float>(), 2.0f);
  EXPECT_EQ(scan["frame_id"], "map");
  EXPECT_DOUBLE_EQ(scan["pose"]["position"]["y"].get<double>(), 0.5);

  // SIGUSR1: a snapshot that parses back.
  ASSERT_TRUE(pub.pose.wait_for_acknowledgments(5s));
  ground.signal(SIGUSR1);
  ASSERT_TRUE(wait_for_stderr(ground, "snapshot (SIGUSR1)", 10s)) << ground.stderr_text();
  const std::string yaml = find_file(dir, "_map.yaml");
  ASSERT_FALSE(yaml.empty()) << ground.stderr_text();
  const OccupancyMap back = load_map(yaml);
  EXPECT_EQ(back.width, kMapWidth);
  EXPECT_EQ(back.height, kMapHeight);
  EXPECT_EQ(back.cells, published_map.data());
  const auto tum = ground::read_tum(find_file(dir, "_trajectory.tum"));
  ASSERT_FALSE(tum.empty());
  EXPECT_NEAR(tum.back().y, 0.5, 1e-9);
  EXPECT_NEAR(2 * std::atan2(tum.back().qz, tum.back().qw), 0.2, 1e-8);
  EXPECT_FALSE(find_file(dir, "_map.png").empty());

  // SIGTERM: exit 0 with the exit snapshot (a second set of files, nothing overwritten).
  ground.signal(SIGTERM);
  const auto rc = ground.wait(15s);
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << ground.stderr_text();
  EXPECT_NE(ground.stderr_text().find("snapshot (exit)"), std::string::npos) << ground.stderr_text();
  std::size_t yamls = 0;
  for (const auto& e : fs::directory_iterator(dir)) yamls += e.path().string().ends_with("_map.yaml") ? 1 : 0;
  EXPECT_EQ(yamls, 2u);
  fs::remove_all(dir);
}

// Sequence gaps show as link loss, a service that stops reporting is flagged stale.
TEST(GroundTwoProcess, StatusLineShowsLossAndStaleServices) {
  Publisher pub;
  const std::string dir = testing::temp_dir("ground-status");
  const std::string config = dir + "/ground.yaml";
  std::ofstream(config) << "view: status\nstatus_period_s: 0.3\nstale_after_s: 1.0\nsnapshot_at_exit: false\n"
                           "foxglove: {port: 0}\n";
  ChildProcess ground(bin_path("flydar-ground"), {"--config", config, "--duration-s", "60"}, child_env());
  ASSERT_TRUE(pub.rate.wait_for_matched(1, 15s)) << ground.stderr_text();
  ASSERT_TRUE(pub.health.wait_for_matched(1, 15s));
  msg::Health h;
  h.service("test-service");
  h.stamp(dds::to_msg_time(host_now_ns()));
  pub.health.write(h);
  for (std::uint32_t seq = 0; seq < 110; ++seq) {
    if (seq >= 50 && seq < 60) continue;  // ten lost on the way
    msg::RateEstimate r;
    r.stamp(dds::to_msg_time(host_now_ns()));
    r.seq(seq);
    r.rate_hz(7.25);
    r.state(msg::ESTIMATOR_TRACKING);
    pub.rate.write(r);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(pub.rate.wait_for_acknowledgments(5s));
  EXPECT_TRUE(ground.wait_for_output("rate 7.250 Hz tracking", 10s)) << ground.stdout_text();
  EXPECT_TRUE(ground.wait_for_output("lost rate 10 ", 10s)) << ground.stdout_text();
  // test-service reported once; after stale_after_s it is flagged (the ground's own Health keeps coming).
  EXPECT_TRUE(ground.wait_for_output("(1 STALE)", 10s)) << ground.stdout_text();
  EXPECT_EQ(ground.stop(), 0);
  fs::remove_all(dir);
}

// An independent WebSocket implementation (Node's built-in client) speaks foxglove.websocket.v1
// with the ground station and decodes a Grid.
TEST(GroundTwoProcess, IndependentClientReceivesTheGrid) {
  if (std::system("node --experimental-websocket -e 'process.exit(typeof WebSocket === \"function\" ? 0 : 1)' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "Node.js >= 20 with a built-in WebSocket is not installed (tools/setup.sh installs nodejs); "
                    "the independent-client check needs it";
  }
  Publisher pub;
  ASSERT_TRUE(pub.map.write(make_map(3)));
  const std::uint16_t port = free_port();
  ChildProcess ground(bin_path("flydar-ground"),
                      {"--view", "none", "--foxglove-port", std::to_string(port), "--no-exit-snapshot", "--duration-s", "60"},
                      child_env());
  ASSERT_TRUE(wait_for_stderr(ground, "Foxglove WebSocket server on", 15s)) << ground.stderr_text();
  ChildProcess js("/usr/bin/env",
                  {"node", "--experimental-websocket", "--no-warnings", FLYDAR_GROUND_JS_CLIENT,
                   "ws://127.0.0.1:" + std::to_string(port), "/flydar/map"});
  const auto rc = js.wait(30s);
  ASSERT_TRUE(rc.has_value());
  const std::string out = js.stdout_text();
  EXPECT_EQ(*rc, 0) << out << js.stderr_text();
  EXPECT_NE(out.find("open protocol=foxglove.websocket.v1"), std::string::npos) << out;
  EXPECT_NE(out.find("serverInfo name=flydar-ground"), std::string::npos) << out;
  EXPECT_NE(out.find("advertised /flydar/map schemaName=foxglove.Grid encoding=json"), std::string::npos) << out;
  EXPECT_NE(out.find("\"opcode\":1,\"subscription\":7"), std::string::npos) << out;
  EXPECT_NE(out.find("\"frame_id\":\"map\",\"column_count\":60,\"data_bytes\":2400"), std::string::npos) << out;
  EXPECT_NE(out.find("closed code=1000"), std::string::npos) << out;
  EXPECT_EQ(ground.stop(), 0);
}

// On a terminal: the full-screen view, 's' writes a snapshot, 'q' quits with exit code 0.
TEST(GroundTwoProcess, TerminalKeysSnapshotAndQuit) {
  Publisher pub;
  ASSERT_TRUE(pub.map.write(make_map(1)));
  const std::string dir = testing::temp_dir("ground-keys");
  const std::string exe = bin_path("flydar-ground");
  const std::string domain = std::to_string(testing::unique_domain());
  winsize size{50, 160, 0, 0};
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, &size);
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setenv("FLYDAR_DDS_DOMAIN", domain.c_str(), 1);
    ::execl(exe.c_str(), exe.c_str(), "--foxglove-port", "0", "--snapshot-dir", dir.c_str(), "--no-exit-snapshot",
            "--duration-s", "60", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::string screen;
  // Reads what the terminal shows until `needle` appears (the child must never block on a full pty).
  auto read_until = [&](const std::string& needle, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 50) > 0) {
        char buf[4096];
        const ssize_t n = ::read(master, buf, sizeof buf);
        if (n <= 0) return screen.find(needle) != std::string::npos;
        screen.append(buf, static_cast<std::size_t>(n));
      }
      if (screen.find(needle) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(read_until("MAP       60 x 40 cells", 20s)) << screen.substr(screen.size() > 3000 ? screen.size() - 3000 : 0);
  EXPECT_NE(screen.find("\x1b[H\x1b[2J"), std::string::npos);  // redrawn in place
  // The frame may arrive in pieces: the key line comes after the map line.
  EXPECT_TRUE(read_until("[s] snapshot   [q] quit", 5s));
  ASSERT_EQ(::write(master, "s", 1), 1);
  EXPECT_TRUE(read_until("snapshot (key)", 10s));
  EXPECT_FALSE(find_file(dir, "_map.yaml").empty());
  ASSERT_EQ(::write(master, "q", 1), 1);
  int status = -1;
  bool ended = false;
  for (const auto end = std::chrono::steady_clock::now() + 10s; !ended && std::chrono::steady_clock::now() < end;) {
    ended = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!ended) read_until("\x01never", 20ms);  // keep draining; returns at once when the pty is gone
    std::this_thread::sleep_for(5ms);
  }
  if (!ended) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    ADD_FAILURE() << "'q' did not end flydar-ground";
  } else {
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  ::close(master);
  fs::remove_all(dir);
}

TEST(GroundTwoProcess, ExitCodes) {
  const auto env = child_env();
  ChildProcess help(bin_path("flydar-ground"), {"--help"}, env);
  EXPECT_EQ(help.wait(10s).value_or(-1), 0);
  EXPECT_NE(help.stdout_text().find("--foxglove-port"), std::string::npos);

  const std::string dir = testing::temp_dir("ground-codes");
  std::ofstream(dir + "/bad.yaml") << "foxglove:\n  prot: 9\n";
  ChildProcess bad(bin_path("flydar-ground"), {"--config", dir + "/bad.yaml"}, env);
  EXPECT_EQ(bad.wait(10s).value_or(-1), 2);
  EXPECT_NE(bad.stderr_text().find("foxglove.prot"), std::string::npos) << bad.stderr_text();

  ChildProcess flag(bin_path("flydar-ground"), {"--foxglove-port", "70000"}, env);
  EXPECT_EQ(flag.wait(10s).value_or(-1), 2);

  // The Foxglove port is taken: a runtime failure naming it.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  ::listen(fd, 1);
  socklen_t len = sizeof sa;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
  const std::string port = std::to_string(ntohs(sa.sin_port));
  ChildProcess taken(bin_path("flydar-ground"), {"--foxglove-port", port, "--view", "none"}, env);
  EXPECT_EQ(taken.wait(20s).value_or(-1), 1);
  EXPECT_NE(taken.stderr_text().find("127.0.0.1:" + port), std::string::npos) << taken.stderr_text();
  ::close(fd);
  fs::remove_all(dir);
}

}  // namespace flydar
