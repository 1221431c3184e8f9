// The DDS wrappers in one process: typed round trip, QoS families (late joiners, keyed health),
// XML profiles, bad profiles as errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "flydar/dds/convert.hpp"
#include "flydar/dds/node.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"

using namespace std::chrono_literals;

// Inside namespace flydar so that dds:: means flydar::dds (Fast DDS also declares a global ::dds).
namespace flydar {

namespace {
// Each test process gets its own domain so concurrent CTest jobs never hear each other.
int test_domain() { return 100 + static_cast<int>(getpid() % 120); }

dds::ParticipantOptions opts(const std::string& name) {
  dds::ParticipantOptions o;
  o.name = name;
  o.domain = test_domain();
  return o;
}

template <typename T>
std::vector<T> take_for(dds::Reader<T>& r, std::size_t n, std::chrono::milliseconds timeout) {
  std::vector<T> out;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    r.wait(20ms);
    r.take(out);
  }
  return out;
}
}  // namespace

TEST(Convert, TimeRoundTrip) {
  for (std::int64_t ns : {0LL, 1LL, 999'999'999LL, 1'700'000'000'123'456'789LL, -1LL, -1'500'000'000LL}) {
    const auto t = dds::to_msg_time(ns);
    EXPECT_LT(t.nanosec(), 1'000'000'000u);
    EXPECT_EQ(dds::from_msg_time(t), ns);
  }
}

TEST(Dds, TypedRoundTripPolling) {
  dds::Participant a(opts("writer")), b(opts("reader"));
  dds::Writer<msg::RateEstimate> w(a, topics::kRate);
  dds::Reader<msg::RateEstimate> r(b, topics::kRate);
  ASSERT_TRUE(w.wait_for_matched(1, 5s));
  ASSERT_TRUE(r.wait_for_matched(1, 5s));
  for (std::uint32_t i = 0; i < 50; ++i) {
    msg::RateEstimate e;
    e.seq(i);
    e.rate_hz(5.8 + i * 0.01);
    e.state(msg::ESTIMATOR_TRACKING);
    e.method(msg::ESTIMATOR_METHOD_OWN);
    e.stamp(dds::to_msg_time(1'000'000'000LL * i));
    ASSERT_TRUE(w.write(e));
  }
  auto got = take_for(r, 50, 5s);
  ASSERT_EQ(got.size(), 50u);
  for (std::uint32_t i = 0; i < 50; ++i) {
    EXPECT_EQ(got[i].seq(), i);
    EXPECT_DOUBLE_EQ(got[i].rate_hz(), 5.8 + i * 0.01);
    EXPECT_EQ(got[i].state(), msg::ESTIMATOR_TRACKING);
  }
  EXPECT_EQ(r.lost(), 0u);
}

TEST(Dds, CallbackModeAndLargeSample) {
  dds::Participant a(opts("writer")), b(opts("reader"));
  std::mutex m;
  std::vector<std::size_t> sizes;
  dds::Reader<msg::PlanarScan> r(b, topics::kScan, [&](const msg::PlanarScan& s, const auto&) {
    std::lock_guard lock(m);
    sizes.push_back(s.ranges_m().size());
  });
  dds::Writer<msg::PlanarScan> w(a, topics::kScan);
  ASSERT_TRUE(w.wait_for_matched(1, 5s));
  msg::PlanarScan s;
  s.ranges_m().assign(20000, 1.5f);  // 80 kB: larger than one UDP datagram
  s.angles_rad().assign(20000, 0.1f);
  ASSERT_TRUE(w.write(s));
  for (int i = 0; i < 250; ++i) {
    {
      std::lock_guard lock(m);
      if (!sizes.empty()) break;
    }
    std::this_thread::sleep_for(20ms);
  }
  std::lock_guard lock(m);
  ASSERT_EQ(sizes.size(), 1u);
  EXPECT_EQ(sizes[0], 20000u);
}

TEST(Dds, MapIsTransientLocalForLateJoiners) {
  dds::Participant a(opts("slam")), b(opts("ground"));
  dds::Writer<msg::OccupancyGrid> w(a, topics::kMap);
  for (std::uint32_t i = 1; i <= 3; ++i) {
    msg::OccupancyGrid g;
    g.seq(i);
    g.width(500);
    g.height(400);
    g.data().assign(500 * 400, static_cast<std::int8_t>(i));  // 200 kB
    ASSERT_TRUE(w.write(g));
  }
  // The reader joins after the writes and still gets the newest map, once.
  dds::Reader<msg::OccupancyGrid> r(b, topics::kMap);
  auto got = take_for(r, 1, 5s);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].seq(), 3u);
  EXPECT_EQ(got[0].data().size(), 200000u);
  EXPECT_EQ(got[0].data()[1234], 3);
}

TEST(Dds, HealthKeyedPerServiceLatestEach) {
  dds::Participant a(opts("svc")), b(opts("ground"));
  dds::Writer<msg::Health> w(a, topics::kHealth);
  for (const char* name : {"imu-gateway", "rate-estimator", "slam"}) {
    for (std::uint64_t k = 1; k <= 3; ++k) {
      msg::Health h;
      h.service(name);
      h.samples_in(k);
      ASSERT_TRUE(w.write(h));
    }
  }
  dds::Reader<msg::Health> r(b, topics::kHealth);
  auto got = take_for(r, 3, 5s);
  ASSERT_EQ(got.size(), 3u);
  for (const auto& h : got) EXPECT_EQ(h.samples_in(), 3u) << h.service();
}

TEST(Dds, NodePublishesHealthPeriodically) {
  setenv("FLYDAR_DDS_DOMAIN", std::to_string(test_domain()).c_str(), 1);
  dds::Participant ground(opts("ground"));
  dds::Reader<msg::Health> r(ground, topics::kHealth);
  {
    cli::CommonOptions o;
    o.log_level = "warn";
    dds::Node node("test-service", o);
    node.health().in(7);
    node.health().reject("nan", 2);
    node.health().latency_s(0.004);
    auto got = take_for(r, 1, 5s);
    ASSERT_FALSE(got.empty());
  }
  // The final sample published at destruction carries the totals.
  std::vector<msg::Health> all = take_for(r, 10, 1500ms);
  ASSERT_FALSE(all.empty());
  const auto& h = all.back();
  EXPECT_EQ(h.service(), "test-service");
  EXPECT_EQ(h.samples_in(), 7u);
  EXPECT_EQ(h.rejected(), 2u);
  ASSERT_EQ(h.rejected_by_reason().size(), 1u);
  EXPECT_EQ(h.rejected_by_reason()[0].name(), "nan");
  EXPECT_EQ(h.pid(), static_cast<std::uint32_t>(getpid()));
  unsetenv("FLYDAR_DDS_DOMAIN");
}

TEST(Dds, XmlProfileOverridesTopicQos) {
  const auto path = std::filesystem::temp_directory_path() / ("flydar_qos_" + std::to_string(getpid()) + ".xml");
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="test_participant" is_default_profile="true">
    <rtps><name>from-xml</name></rtps>
  </participant>
  <data_reader profile_name="flydar/pose">
    <qos><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    <topic><historyQos><kind>KEEP_LAST</kind><depth>3</depth></historyQos></topic>
  </data_reader>
</profiles>
)";
  auto o = opts("");
  o.profile_file = path.string();
  dds::Participant p(o);
  dds::Reader<msg::Pose2DStamped> r(p, topics::kPose);
  eprosima::fastdds::dds::DataReaderQos q;
  r.raw()->get_qos(q);
  EXPECT_EQ(q.reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(q.history().depth, 3);
  // A topic without a profile keeps the family default.
  dds::Reader<msg::RateEstimate> r2(p, topics::kRate);
  r2.raw()->get_qos(q);
  EXPECT_EQ(q.reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(q.history().depth, topics::stream_depth(topics::kRate));
  std::filesystem::remove(path);
}

TEST(Dds, BadProfileFileIsAClearError) {
  auto o = opts("x");
  o.profile_file = "/nonexistent/profile.xml";
  try {
    dds::Participant p(o);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.xml"), std::string::npos);
  }
}

TEST(Dds, QosFamilies) {
  EXPECT_EQ(topics::family_of(topics::kMap), topics::QosFamily::Latest);
  EXPECT_EQ(topics::family_of(topics::kHealth), topics::QosFamily::Health);
  EXPECT_EQ(topics::family_of(topics::kImu), topics::QosFamily::Stream);
  EXPECT_GE(topics::stream_depth(topics::kImu), 1000);
}

}  // namespace flydar
