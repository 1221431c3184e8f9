// The batched IMU path between real processes (what the onboard set runs, see README):
//  - flydar-imu-gateway --publish both: every sample it builds from UDP MAVLink arrives once on
//    flydar/imu and once inside an flydar/imu_batch message, identical and in order, and the batches
//    really batch (several samples each at 1 kHz with a 20 ms read period);
//  - flydar-rate-estimator gives the same flydar/rate ticks whether the same samples come on
//    flydar/imu, in flydar/imu_batch, or on both at once (duplicates fed once).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "flydar/common/io/udp.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/match_log.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/dds/writer.hpp"
#include "flydar/imu_gateway/messages.hpp"
#include "flydar/testing/process.hpp"

namespace flydar {
namespace {

using namespace std::chrono_literals;
using Info = eprosima::fastdds::dds::SampleInfo;

dds::ParticipantOptions options(const std::string& name, int domain) {
  dds::ParticipantOptions o;
  o.name = name;
  o.domain = domain;
  return o;
}

template <typename Pred>
bool wait_until(Pred&& done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

TEST(ImuBatchPath, GatewayPublishesEverySampleOnBothTopicsIdentically) {
  const int domain = testing::unique_domain();
  auto probe = io::UdpSocket::bind({"127.0.0.1", 0});
  ASSERT_TRUE(probe);
  const std::uint16_t port = probe->local_port();
  probe.reset();

  std::mutex mutex;
  std::vector<msg::ImuSample> singles, batched;
  std::vector<std::uint32_t> batch_seqs;
  std::size_t largest_batch = 0;
  dds::Participant p(options("imu-batch-test", domain));
  dds::Reader<msg::ImuSample> imu(p, topics::kImu, [&](const msg::ImuSample& m, const Info&) {
    std::lock_guard lock(mutex);
    singles.push_back(m);
  });
  dds::Reader<msg::ImuBatch> batches(p, topics::kImuBatch, [&](const msg::ImuBatch& b, const Info&) {
    std::lock_guard lock(mutex);
    batch_seqs.push_back(b.seq());
    largest_batch = std::max(largest_batch, b.samples().size());
    batched.insert(batched.end(), b.samples().begin(), b.samples().end());
  });
  testing::ChildProcess gateway(testing::bin_path("flydar-imu-gateway"),
                                {"--device", "udp://127.0.0.1:" + std::to_string(port), "--publish", "both",
                                 "--read-period-ms", "20"},
                                {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)}, {"FLYDAR_LOG_LEVEL", "debug"}});
  ASSERT_TRUE(imu.wait_for_matched(1, 20s)) << gateway.stderr_text();
  ASSERT_TRUE(batches.wait_for_matched(1, 20s)) << gateway.stderr_text();
  // The gateway's side of the matching too (volatile topics: what it publishes before its writers
  // have matched these readers is never delivered).
  for (const auto topic : {topics::kImu, topics::kImuBatch}) {
    ASSERT_TRUE(gateway.wait_for_stderr(dds::writer_match_line(topic, 1), 20s))
        << gateway.stderr_text();
  }

  auto sender = io::UdpSocket::bind({"127.0.0.1", 0});
  ASSERT_TRUE(sender);
  constexpr int kSamples = 600;
  for (int i = 0; i < kSamples; ++i) {
    mavlink::HighresImu m;
    m.time_usec = 5'000'000 + 1000ull * static_cast<std::uint64_t>(i);
    m.zgyro = 30.0f;
    m.xmag = 0.2f;
    m.zacc = -9.8f;
    m.fields_updated = 0x1ff;
    const auto frame = mavlink::encode_message(m, static_cast<std::uint8_t>(i));
    ASSERT_TRUE(sender->send_to(frame, {"127.0.0.1", port}).ok());
    std::this_thread::sleep_for(1ms);
  }
  // Every sample, the same on both topics (before the gateway's writers matched, ~55 of the first
  // 600 were lost here). Wait until both are complete, equal and settled.
  std::size_t last_n = 0;
  int stable = 0;
  const bool settled = wait_until(
      [&] {
        std::lock_guard lock(mutex);
        const bool equal = singles.size() == batched.size() && singles.size() >= kSamples;
        stable = (equal && singles.size() == last_n) ? stable + 1 : 0;
        last_n = singles.size();
        return stable >= 30;  // 300 ms without change
      },
      20s);
  std::lock_guard lock(mutex);
  ASSERT_TRUE(settled) << singles.size() << " on flydar/imu, " << batched.size() << " in batches\n"
                       << gateway.stderr_text();
  ASSERT_EQ(singles.size(), batched.size());
  EXPECT_EQ(singles.size(), static_cast<std::size_t>(kSamples));
  for (std::size_t i = 0; i < singles.size(); ++i) {
    EXPECT_EQ(singles[i].seq(), batched[i].seq()) << i;
    EXPECT_EQ(singles[i].device_time_us(), batched[i].device_time_us()) << i;
    EXPECT_EQ(dds::from_msg_time(singles[i].stamp()), dds::from_msg_time(batched[i].stamp())) << i;
    EXPECT_EQ(singles[i].gyro().z(), batched[i].gyro().z()) << i;
    if (i > 0) {
      EXPECT_EQ(batched[i].seq(), batched[i - 1].seq() + 1) << i;
    }
  }
  for (std::size_t k = 1; k < batch_seqs.size(); ++k) {
    EXPECT_EQ(batch_seqs[k], batch_seqs[k - 1] + 1);
  }
  // 600 samples over >= 0.6 s, read every 20 ms: far fewer batches than samples (bound with margin
  // for a loaded machine, where reads only come later and batches grow).
  EXPECT_LE(batch_seqs.size() * 2, batched.size()) << batch_seqs.size() << " batches";
  EXPECT_LE(largest_batch, msg::IMU_BATCH_MAX_SAMPLES);
}

// 0.8 s of a 5 Hz spin at 1 kHz (gyro z and a magnetometer turning with it), stamped from base_ns.
std::vector<msg::ImuSample> spin_samples(std::int64_t base_ns) {
  std::vector<msg::ImuSample> samples;
  for (std::uint32_t i = 0; i < 800; ++i) {
    const double t = i * 1e-3, psi = 2 * 3.141592653589793 * 5.0 * t;
    msg::ImuSample m;
    m.seq(i);
    m.stamp(dds::to_msg_time(base_ns + static_cast<std::int64_t>(i) * kNsPerMs));
    m.device_time_us(1'000'000 + 1000ull * i);
    m.gyro().z(2 * 3.141592653589793 * 5.0);
    m.accel().z(-9.81);
    m.mag().x(0.2 * std::cos(psi));
    m.mag().y(-0.2 * std::sin(psi));
    m.mag().z(0.4);
    m.fresh(msg::IMU_FRESH_ACCEL | msg::IMU_FRESH_GYRO | msg::IMU_FRESH_MAG);
    m.gyro_range_rad_s(34.9);
    m.temperature_c(25.0f);
    samples.push_back(m);
  }
  return samples;
}

// flydar/rate ticks of one estimator run, by tick seq; stamps relative to the samples' base.
struct Tick {
  std::int64_t stamp_ns;
  double rate_rad_s, heading_rad;
  int state;
};

std::map<std::uint32_t, Tick> run_estimator(int domain, bool singles, bool batches) {
  std::mutex mutex;
  std::map<std::uint32_t, Tick> ticks;
  dds::Participant p(options("imu-batch-feeder", domain));
  dds::Writer<msg::ImuSample> imu(p, topics::kImu);
  dds::Writer<msg::ImuBatch> batch(p, topics::kImuBatch);
  dds::Reader<msg::RateEstimate> rate(p, topics::kRate, [&](const msg::RateEstimate& r, const Info&) {
    std::lock_guard lock(mutex);
    ticks[r.seq()] = {dds::from_msg_time(r.stamp()), r.rate_rad_s(), r.heading_rad(), static_cast<int>(r.state())};
  });
  testing::ChildProcess estimator(testing::bin_path("flydar-rate-estimator"), {},
                                  {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)}, {"FLYDAR_LOG_LEVEL", "debug"}});
  EXPECT_TRUE(imu.wait_for_matched(1, 20s) && batch.wait_for_matched(1, 20s) && rate.wait_for_matched(1, 20s))
      << estimator.stderr_text();
  // Matching is two-sided: this reader seeing the estimator's writer does not mean the writer has
  // seen this reader yet, and flydar/rate is volatile, so ticks published before that are never
  // delivered here (under load the estimator can run through every sample first). Wait for the
  // estimator's side too; likewise its readers for the feeder's writers.
  EXPECT_TRUE(estimator.wait_for_stderr(dds::writer_match_line(topics::kRate, 1), 20s))
      << estimator.stderr_text();
  // Stamps from the next whole second but one: the same tick grid in every run, and ahead of the
  // host clock, so the estimator's ticking on the host clock (after 200 ms without input, e.g. a
  // slow delivery on a loaded machine) can never overtake them.
  const std::int64_t base_ns = (host_now_ns() / 1'000'000'000 + 2) * 1'000'000'000;
  const auto samples = spin_samples(base_ns);
  msg::ImuBatch b;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (singles) imu.write(samples[i]);
    b.samples().push_back(samples[i]);
    if (b.samples().size() == 5 || i + 1 == samples.size()) {
      if (batches) batch.write(b);
      b.seq(b.seq() + 1);
      b.samples().clear();
    }
  }
  EXPECT_TRUE(imu.wait_for_acknowledgments(10s));
  EXPECT_TRUE(batch.wait_for_acknowledgments(10s));
  const std::int64_t last_ns = dds::from_msg_time(samples.back().stamp());
  wait_until(
      [&] {
        std::lock_guard lock(mutex);
        return !ticks.empty() && ticks.rbegin()->second.stamp_ns >= last_ns - 10 * kNsPerMs;
      },
      10s);
  estimator.stop();
  std::lock_guard lock(mutex);
  // Only the ticks the samples drove.
  std::map<std::uint32_t, Tick> out;
  for (auto [seq, t] : ticks) {
    if (t.stamp_ns > last_ns - 10 * kNsPerMs) continue;
    t.stamp_ns -= base_ns;
    out[seq] = t;
  }
  return out;
}

TEST(ImuBatchPath, EstimatorGivesTheSameTicksFromSamplesBatchesOrBoth) {
  const int domain = testing::unique_domain();
  const auto from_singles = run_estimator(domain, true, false);
  const auto from_batches = run_estimator(domain, false, true);
  const auto from_both = run_estimator(domain, true, true);
  ASSERT_GE(from_singles.size(), 100u);  // 200 Hz ticks over ~0.8 s
  for (const auto* other : {&from_batches, &from_both}) {
    ASSERT_EQ(other->size(), from_singles.size());
    for (const auto& [seq, t] : from_singles) {
      ASSERT_TRUE(other->count(seq)) << seq;
      const Tick& u = other->at(seq);
      EXPECT_EQ(u.stamp_ns, t.stamp_ns) << seq;
      EXPECT_EQ(u.state, t.state) << seq;
      EXPECT_EQ(u.rate_rad_s, t.rate_rad_s) << seq;
      EXPECT_EQ(u.heading_rad, t.heading_rad) << seq;
    }
  }
}

}  // namespace
}  // namespace flydar
