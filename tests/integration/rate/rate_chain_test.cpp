// End to end: an autopilot's MAVLink over UDP -> flydar-imu-gateway -> flydar/imu ->
// flydar-rate-estimator -> flydar/rate -> this process, which checks the rate against the truth
// while the spin goes through the gyro's range (4 Hz, then 8 Hz with the gyro clipped).
//
// The autopilot is flydar-sim (--scenario custom with a rate profile, real time, MAVLink over UDP,
// truth to a folder) when it is built, else a synthetic PX4-like stream sent from here (same
// wire format; see rate_estimator/core/testing), with a printed note.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "flydar/common/frames.hpp"
#include "flydar/common/io/udp.hpp"
#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/eval_rate/truth_csv.hpp"
#include "flydar/testing/process.hpp"
#include "mavlink_stream.hpp"
#include "synthetic.hpp"

using namespace flydar;
using namespace std::chrono_literals;
using flydar::testing::ChildProcess;

namespace {

struct Received {
  std::int64_t stamp_ns;
  double rate_hz;
  bool tracking, saturated;
  int method;
};

class RateChain : public ::testing::TestWithParam<const char*> {};

TEST_P(RateChain, TracksThroughGyroSaturationOverDds) {
  const std::string method = GetParam();
  // The domain this process claimed (unique_domain's lock). Not + 1 for the second method: that
  // one is another test process's claim under ctest -j (it heard the other method's estimates).
  // Run in one process, the methods follow each other and the first one's nodes have exited.
  const int domain = flydar::testing::unique_domain();
  const std::map<std::string, std::string> env = {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)},
                                                  {"FLYDAR_LOG_LEVEL", "warn"}};
  // A free UDP port for the gateway.
  std::uint16_t port = 0;
  {
    auto probe = io::UdpSocket::bind({"127.0.0.1", 0});
    ASSERT_TRUE(probe);
    port = probe->local_port();
  }
  ChildProcess gateway(flydar::testing::bin_path("flydar-imu-gateway"),
                       {"--device", "udp://127.0.0.1:" + std::to_string(port)}, env);
  ChildProcess estimator(flydar::testing::bin_path("flydar-rate-estimator"), {"--method", method}, env);

  flydar::dds::ParticipantOptions po;
  po.name = "rate-chain-test";
  po.domain = domain;
  flydar::dds::Participant participant(po);
  std::mutex mutex;
  std::vector<Received> got;
  flydar::dds::Reader<msg::RateEstimate> reader(participant, topics::kRate,
                                        [&](const msg::RateEstimate& m, const eprosima::fastdds::dds::SampleInfo&) {
                                          std::lock_guard lock(mutex);
                                          got.push_back({flydar::dds::from_msg_time(m.stamp()), m.rate_hz(),
                                                         m.state() == msg::ESTIMATOR_TRACKING, m.gyro_saturated(),
                                                         static_cast<int>(m.method())});
                                        });
  // The gateway's stamps, to tell clock-mapping trouble from estimation trouble.
  std::vector<std::pair<std::uint64_t, std::int64_t>> imu_stamps;  // device us, stamp
  flydar::dds::Reader<msg::ImuSample> imu_reader(participant, topics::kImu,
                                                 [&](const msg::ImuSample& m, const eprosima::fastdds::dds::SampleInfo&) {
                                                   std::lock_guard lock(mutex);
                                                   imu_stamps.emplace_back(m.device_time_us(),
                                                                           flydar::dds::from_msg_time(m.stamp()));
                                                 });
  ASSERT_TRUE(reader.wait_for_matched(1, 20s)) << "the estimator did not appear on " << topics::kRate
                                               << "\n" << estimator.stderr_text();

  // The flight: 4 Hz (gyro in range), then 8 Hz (clipped), through first-order dynamics.
  std::function<double(double)> truth_hz;  // truth at a host instant (s)
  std::int64_t host0 = 0;                  // host instant of the flight's t = 0
  const std::string sim = flydar::testing::bin_path("flydar-sim");
  if (std::filesystem::exists(sim)) {
    const std::string dir = flydar::testing::temp_dir("rate_chain_" + method);
    {
      std::ofstream profile(dir + "/rate.csv");
      profile << "t_s,rate_hz\n0,0\n0.5,4\n7,4\n7.01,8\n17,8\n";
    }
    host0 = host_now_ns();
    ChildProcess autopilot(sim, {"--scenario", "custom", "--rate-profile", dir + "/rate.csv", "--duration", "16",
                                 "--mavlink", "udp://127.0.0.1:" + std::to_string(port), "--truth", dir + "/truth",
                                 "--quiet"},
                           env);
    const auto rc = autopilot.wait(60s);
    ASSERT_TRUE(rc.has_value()) << "flydar-sim did not finish";
    ASSERT_EQ(*rc, 0) << autopilot.stderr_text();
    const auto truth = std::make_shared<eval::TruthSeries>(eval::read_truth_csv(dir + "/truth/rate.csv"));
    host0 = static_cast<std::int64_t>(truth->start() * 1e9);
    truth_hz = [truth, host0](double t) { return truth->rate_hz(t + ns_to_s(host0)); };
    std::filesystem::remove_all(dir);
  } else {
    std::printf("flydar-sim is not built: a synthetic PX4-like stream stands in for it\n");
    rate::testing::SyntheticConfig c;
    c.command = {{0.0, 4.0}, {7.0, 8.0}};
    c.duration_s = 16.0;
    c.imu_hz = 200;
    c.mag_hz = 100;
    c.mag_clock_ppm = 0;
    c.mag_latency_s = 5e-4;
    c.mag_jitter_s = 1e-4;
    c.tau_s = 0.4;
    const auto run = std::make_shared<rate::testing::SyntheticRun>(rate::testing::generate(c));
    const auto frames = rate::testing::encode_stream(run->samples);
    auto sock = io::UdpSocket::bind({"127.0.0.1", 0});
    ASSERT_TRUE(sock);
    ASSERT_TRUE(sock->connect({"127.0.0.1", port}));
    // Sent when due on the host clock.
    host0 = host_now_ns() + 200 * kNsPerMs;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::int64_t due = host0 + run->samples[i].t_ns;
      const std::int64_t now = host_now_ns();
      if (due > now) std::this_thread::sleep_for(std::chrono::nanoseconds(due - now));
      sock->send(frames[i]);
    }
    truth_hz = [run](double t) { return rad_s_to_hz(run->truth.rate_at(t)); };
  }
  std::this_thread::sleep_for(500ms);
  estimator.stop();
  gateway.stop();

  std::lock_guard lock(mutex);
  ASSERT_GT(got.size(), 2000u) << "too few estimates\n" << estimator.stderr_text() << gateway.stderr_text();
  // Compare from 2 s after each change of the command (acquisition, then the step).
  // Bounds: a few times what the offline benchmark sees on such a flight (own: ~3 mHz RMS,
  // spikes of ~0.05 Hz when a manoeuvre is suspected; paper: ~30 mHz RMS).
  const bool own = method == std::string("own");
  const double max_bound_hz = own ? 0.1 : 0.25, rms_bound_hz = own ? 0.01 : 0.06;
  int checked = 0, saturated = 0;
  double worst = 0, worst_t = 0, sum2 = 0;
  for (const auto& r : got) {
    EXPECT_EQ(r.method, method == std::string("own") ? msg::ESTIMATOR_METHOD_OWN : msg::ESTIMATOR_METHOD_PAPER);
    const double t = ns_to_s(r.stamp_ns - host0);
    if (!((t > 3.0 && t < 7.0) || (t > 9.0 && t < 15.5))) continue;
    ASSERT_TRUE(r.tracking) << "not tracking at " << t << " s";
    const double err = std::abs(r.rate_hz - truth_hz(t));
    if (err > worst) worst_t = t;
    worst = std::max(worst, err);
    sum2 += err * err;
    ++checked;
    saturated += r.saturated;
  }
  // Clock mapping: stamp - device time should be nearly constant (spread printed).
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = imu_stamps.size() / 5; i < imu_stamps.size(); ++i) {
    const auto& [dev, stamp] = imu_stamps[i];
    const double off = ns_to_s(stamp - imu_stamps.front().second) - static_cast<double>(dev - imu_stamps.front().first) * 1e-6;
    lo = std::min(lo, off);
    hi = std::max(hi, off);
  }
  std::printf("gateway stamps: %zu samples, clock mapping spread %.3f ms\n", imu_stamps.size(), (hi - lo) * 1e3);
  EXPECT_GT(checked, 1500);
  EXPECT_GT(saturated, 1000);  // the 8 Hz part really was beyond the gyro
  const double rms = std::sqrt(sum2 / std::max(checked, 1));
  EXPECT_LT(worst, max_bound_hz) << method;
  EXPECT_LT(rms, rms_bound_hz) << method;
  std::printf("%s: %d estimates checked (%d with the gyro saturated), RMS %.4f Hz, worst %.4f Hz at %.2f s\n",
              method.c_str(), checked, saturated, rms, worst, worst_t);
}

INSTANTIATE_TEST_SUITE_P(Methods, RateChain, ::testing::Values("own", "paper"));

}  // namespace
