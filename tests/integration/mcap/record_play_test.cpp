// flydar-record and flydar-play as separate processes over DDS on this host:
//  - record -> play -> record yields identical messages (every topic, byte for byte);
//  - after SIGKILL during a recording the complete chunks are readable, flydar-play plays the
//    unfinished file and --recover rewrites it into a complete one;
//  - usage and input errors exit 2 with a message naming the culprit.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include "ImuPubSubTypes.h"
#include "flydar/mcap/reader.hpp"
#include "flydar/mcap/writer.hpp"
#include "flydar/record/cdr.hpp"
#include "flydar/record/schema.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {

using namespace std::chrono_literals;
using testing::bin_path;
using testing::ChildProcess;

const std::vector<std::string> kNonHealthTopics = {"flydar/imu",        "flydar/rate",       "flydar/laser",
                                                   "flydar/scan",       "flydar/pose",       "flydar/map",
                                                   "flydar/truth/rate", "flydar/truth/pose", "flydar/truth/laser"};

std::map<std::string, std::string> env(int domain) {
  return {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)}, {"FLYDAR_LOG_LEVEL", "info"}};
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// topic -> the data of its messages, in log-time order.
std::map<std::string, std::vector<mcap::Bytes>> messages_by_topic(const mcap::Reader& r) {
  std::map<std::string, std::vector<mcap::Bytes>> out;
  auto c = r.messages();
  mcap::MessageView v;
  while (c.next(v)) out[v.channel->topic].push_back(v.message.data);
  return out;
}

std::map<std::string, std::string> counters(const mcap::Reader& r) {
  for (const auto& m : r.metadata()) {
    if (m.name == "flydar.counters") return {m.metadata.begin(), m.metadata.end()};
  }
  return {};
}

bool wait_until_exists(const std::string& path, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

TEST(RecordPlay, RecordPlayRecordYieldsIdenticalMessages) {
  const int domain = testing::unique_domain();
  const std::string dir = testing::temp_dir("mcap-rpr");
  const std::string a = dir + "/a.mcap", b = dir + "/b.mcap";

  // 1. Record every topic while flydar-contract publishes 8 samples of every contract type.
  ChildProcess rec_a(bin_path("flydar-record"), {"-o", a, "--no-fsync"}, env(domain));
  ASSERT_TRUE(wait_until_exists(a, 10s));
  ChildProcess pub(bin_path("flydar-contract"), {"publish", "--count", "8", "--period-ms", "2"}, env(domain));
  ASSERT_EQ(pub.wait(60s).value_or(-1), 0) << pub.stderr_text();
  std::this_thread::sleep_for(300ms);
  rec_a.signal(SIGINT);
  ASSERT_EQ(rec_a.wait(20s).value_or(-1), 0) << rec_a.stderr_text();

  // 2. Play it back (every topic but health, which each process publishes itself) into a second recorder.
  ChildProcess rec_b(bin_path("flydar-record"), with({"-o", b, "--no-fsync"}, kNonHealthTopics), env(domain));
  ASSERT_TRUE(wait_until_exists(b, 10s));
  ChildProcess play(bin_path("flydar-play"), with({a, "--fast", "--quiet", "--topics"}, kNonHealthTopics), env(domain));
  ASSERT_EQ(play.wait(60s).value_or(-1), 0) << play.stderr_text();
  EXPECT_NE(play.stderr_text().find("published 72 messages; 0 invalid, 0 acknowledgment timeouts"), std::string::npos)
      << play.stderr_text();
  std::this_thread::sleep_for(300ms);
  rec_b.signal(SIGINT);
  ASSERT_EQ(rec_b.wait(20s).value_or(-1), 0) << rec_b.stderr_text();

  // 3. Same messages, same order, same bytes on every topic.
  const mcap::Reader ra(a), rb(b);
  ASSERT_TRUE(ra.indexed());
  ASSERT_TRUE(rb.indexed());
  const auto ma = messages_by_topic(ra), mb = messages_by_topic(rb);
  for (const auto& topic : kNonHealthTopics) {
    ASSERT_TRUE(ma.count(topic)) << topic;
    ASSERT_TRUE(mb.count(topic)) << topic;
    const auto& first = ma.at(topic);
    const auto& second = mb.at(topic);
    EXPECT_EQ(first.size(), 8u) << topic << "\n" << rec_a.stderr_text();
    ASSERT_EQ(first.size(), second.size()) << topic << "\n" << rec_b.stderr_text() << play.stderr_text();
    for (std::size_t i = 0; i < first.size(); ++i)
      EXPECT_TRUE(first[i] == second[i]) << topic << " message " << i << " differs";
  }
  EXPECT_EQ(mb.count("flydar/health"), 0u);
  const auto cb = counters(rb);
  for (const auto& topic : kNonHealthTopics) {
    EXPECT_EQ(cb.at(topic + ".written"), "8") << topic;
    EXPECT_EQ(cb.at(topic + ".dropped"), "0") << topic;
    EXPECT_EQ(cb.at(topic + ".lost"), "0") << topic;
  }
  std::map<std::string, std::string> recording;
  for (const auto& m : ra.metadata()) {
    if (m.name == "flydar.recording") recording = {m.metadata.begin(), m.metadata.end()};
  }
  EXPECT_NE(recording["command_line"].find("flydar-record -o"), std::string::npos);
  EXPECT_FALSE(recording["host"].empty());
  std::filesystem::remove_all(dir);
}

// A recording of `n` IMU samples at 200 Hz, written with the library.
std::vector<mcap::Bytes> write_imu_source(const std::string& path, int n) {
  mcap::Writer w(path);
  const std::string idl = record::omgidl_schema_text("flydar::msg::ImuSample");
  const auto s = w.add_schema("flydar::msg::ImuSample", "omgidl",
                              mcap::ByteSpan(reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()));
  const auto c = w.add_channel(s, "flydar/imu", "cdr");
  std::vector<mcap::Bytes> out;
  for (int i = 0; i < n; ++i) {
    msg::ImuSample m;
    m.seq(static_cast<std::uint32_t>(i));
    m.device_time_us(static_cast<std::uint64_t>(i) * 5000);
    m.gyro().z(40.0 + 0.001 * i);
    m.mag().x(0.4);
    out.push_back(record::to_cdr<msg::ImuSamplePubSubType>(m));
    const std::uint64_t t = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 5'000'000ull;
    w.write(c, static_cast<std::uint32_t>(i), t, t, out.back());
  }
  w.close();
  return out;
}

TEST(RecordPlay, AfterSigkillTheCompleteChunksStayReadable) {
  const int domain = testing::unique_domain();
  const std::string dir = testing::temp_dir("mcap-kill");
  const std::string src = dir + "/source.mcap", killed = dir + "/killed.mcap", fixed = dir + "/fixed.mcap";
  const auto source = write_imu_source(src, 1200);  // 6 s at 200 Hz

  ChildProcess rec(bin_path("flydar-record"),
                   {"-o", killed, "flydar/imu", "--flush-interval-s", "0.2", "--chunk-size-kib", "8"}, env(domain));
  ASSERT_TRUE(wait_until_exists(killed, 10s));
  ChildProcess play(bin_path("flydar-play"), {src, "--quiet", "--wait-readers", "1"}, env(domain));
  std::this_thread::sleep_for(3s);
  rec.signal(SIGKILL);
  EXPECT_EQ(rec.wait(10s).value_or(-1), 128 + SIGKILL);
  play.signal(SIGTERM);
  play.wait(20s);

  // The unfinished file: no summary, but every complete chunk, in order, byte for byte.
  std::size_t recovered = 0;
  {
    const mcap::Reader r(killed);
    EXPECT_FALSE(r.complete());
    EXPECT_FALSE(r.indexed());
    const auto got = messages_by_topic(r);
    ASSERT_TRUE(got.count("flydar/imu"));
    const auto& imu = got.at("flydar/imu");
    recovered = imu.size();
    EXPECT_GT(recovered, 100u);  // ~2.5 s of playing at 200 Hz, less the last 0.2 s
    ASSERT_LE(recovered, source.size());
    for (std::size_t i = 0; i < recovered; ++i) ASSERT_EQ(imu[i], source[i]) << i;
  }
  // flydar-play plays it as it is.
  ChildProcess replay(bin_path("flydar-play"), {killed, "--fast", "--quiet", "--wait-readers", "0"}, env(domain));
  ASSERT_EQ(replay.wait(30s).value_or(-1), 0) << replay.stderr_text();
  EXPECT_NE(replay.stderr_text().find("unfinished"), std::string::npos);
  EXPECT_NE(replay.stderr_text().find("published " + std::to_string(recovered) + " messages"), std::string::npos)
      << replay.stderr_text();
  // --recover rewrites it into a complete, indexed file.
  ChildProcess fix(bin_path("flydar-record"), {"--recover", killed, "-o", fixed}, env(domain));
  ASSERT_EQ(fix.wait(30s).value_or(-1), 0) << fix.stderr_text();
  const mcap::Reader rf(fixed);
  EXPECT_TRUE(rf.indexed());
  EXPECT_TRUE(rf.problems().empty());
  EXPECT_TRUE(rf.verify().empty());
  EXPECT_EQ(rf.statistics().message_count, recovered);
  std::filesystem::remove_all(dir);
}

TEST(RecordPlay, BadUsageAndBadInputExitTwoNamingTheCulprit) {
  const auto e = env(testing::unique_domain());
  const std::string dir = testing::temp_dir("mcap-usage");
  ChildProcess a(bin_path("flydar-record"), {"-o", dir + "/x.mcap", "flydar/nope"}, e);
  EXPECT_EQ(a.wait(20s).value_or(-1), 2);
  EXPECT_NE(a.stderr_text().find("flydar/nope"), std::string::npos);
  ChildProcess b(bin_path("flydar-play"), {dir + "/missing.mcap"}, e);
  EXPECT_EQ(b.wait(20s).value_or(-1), 2);
  EXPECT_NE(b.stderr_text().find("missing.mcap"), std::string::npos);
  std::ofstream(dir + "/text.mcap") << "not an mcap file, only some text in a file";
  ChildProcess c(bin_path("flydar-play"), {dir + "/text.mcap"}, e);
  EXPECT_EQ(c.wait(20s).value_or(-1), 2);
  EXPECT_NE(c.stderr_text().find("not an MCAP file"), std::string::npos);
  std::ofstream(dir + "/bad.yaml") << "chunk_size_kib: 10\nflush: 1\n";
  ChildProcess d(bin_path("flydar-record"), {"--config", dir + "/bad.yaml", "-o", dir + "/y.mcap"}, e);
  EXPECT_EQ(d.wait(20s).value_or(-1), 2);
  EXPECT_NE(d.stderr_text().find("flush"), std::string::npos);
  ChildProcess f(bin_path("flydar-play"), {dir + "/text.mcap", "--rate", "0"}, e);
  EXPECT_EQ(f.wait(20s).value_or(-1), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flydar
