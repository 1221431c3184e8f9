// flydar-eval-run on a synthetic recording with known errors.
#include "flydar/eval/run/run_eval.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "ImuBatchPubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "RatePubSubTypes.h"
#include "SlamPubSubTypes.h"
#include "TruthPubSubTypes.h"
#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/mcap/writer.hpp"
#include "flydar/record/cdr.hpp"

namespace flydar {
namespace {

msg::Time stamp(std::int64_t ns) {
  msg::Time t;
  t.sec(static_cast<std::int32_t>(ns / kNsPerSec));
  t.nanosec(static_cast<std::uint32_t>(ns % kNsPerSec));
  return t;
}

class SyntheticRun {
 public:
  explicit SyntheticRun(const std::string& path) : w_(path) {}
  template <typename PubSub, typename T>
  void put(const std::string& topic, const T& sample, std::int64_t t_ns) {
    auto it = channels_.find(topic);
    if (it == channels_.end()) it = channels_.emplace(topic, w_.add_channel(0, topic, "cdr")).first;
    const auto bytes = record::to_cdr<PubSub>(sample);
    w_.write(it->second, seq_++, static_cast<std::uint64_t>(t_ns), static_cast<std::uint64_t>(t_ns), bytes);
  }
  void close() { w_.close(); }

 private:
  mcap::Writer w_;
  std::map<std::string, std::uint16_t> channels_;
  std::uint32_t seq_ = 0;
};

TEST(RunEval, ComputesRateHeadingAteAndLoss) {
  const auto dir = std::filesystem::temp_directory_path() / ("flydar-eval-run-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "run.mcap").string();
  const std::int64_t t0 = 1'800'000'000LL * kNsPerSec;
  {
    SyntheticRun run(path);
    const double f = 6.0;  // Hz, constant spin
    for (int i = 0; i < 2000; ++i) {  // 10 s of truth at 200 Hz
      const std::int64_t t = t0 + i * 5 * kNsPerMs;
      msg::TruthRate tr;
      tr.stamp(stamp(t));
      tr.rate_hz(f);
      tr.heading_rad(wrap_2pi(kTwoPi * f * ns_to_s(t - t0)));
      run.put<msg::TruthRatePubSubType>("flydar/truth/rate", tr, t);
      // Truth pose: a 2 m circle in the world frame, yaw along the path.
      const double a = 0.2 * ns_to_s(t - t0);
      msg::TruthPose tp;
      tp.stamp(stamp(t));
      msg::Vector3 p;
      p.x(2 * std::cos(a));
      p.y(2 * std::sin(a));
      tp.position_m(p);
      run.put<msg::TruthPosePubSubType>("flydar/truth/pose", tp, t);
      // Estimate: +0.01 Hz bias, heading 1 degree ahead; tracking from the start.
      msg::RateEstimate e;
      e.stamp(stamp(t));
      e.seq(static_cast<std::uint32_t>(i));
      e.state(msg::ESTIMATOR_TRACKING);
      e.rate_hz(f + 0.01);
      e.heading_valid(true);
      e.heading_rad(wrap_2pi(tr.heading_rad() + deg_to_rad(1.0)));
      run.put<msg::RateEstimatePubSubType>("flydar/rate", e, t);
      // IMU with two samples missing (seq 100 and 101).
      if (i != 100 && i != 101) {
        msg::ImuSample imu;
        imu.stamp(stamp(t));
        imu.seq(static_cast<std::uint32_t>(i));
        run.put<msg::ImuSamplePubSubType>("flydar/imu", imu, t);
      }
      // SLAM pose every 40th tick: the truth rotated by 30 degrees and shifted (a rigid frame change).
      if (i % 40 == 0) {
        msg::Pose2DStamped ps;
        ps.stamp(stamp(t));
        ps.seq(static_cast<std::uint32_t>(i / 40));
        msg::Pose2D q;
        const double c = std::cos(0.5236), s = std::sin(0.5236);
        q.x(c * p.x() - s * p.y() + 1.0);
        q.y(s * p.x() + c * p.y() - 2.0);
        ps.pose(q);
        run.put<msg::Pose2DStampedPubSubType>("flydar/pose", ps, t);
      }
    }
    run.close();
  }
  eval::run::Options o;
  o.settle_s = 0.5;
  o.out_dir = (dir / "pictures").string();
  const auto s = eval::run::evaluate(path, o);
  EXPECT_NEAR(s.rate_rms_hz, 0.01, 1e-6);
  EXPECT_NEAR(s.heading_rms_deg, 1.0, 1e-3);
  EXPECT_NEAR(s.heading_mean_deg, 1.0, 1e-3);  // the estimate leads by a constant degree
  EXPECT_GT(s.rate_tracking, 1800u);
  EXPECT_EQ(s.poses, 50u);
  EXPECT_EQ(s.ate_matched, 50u);
  EXPECT_LT(s.ate_rms_m, 1e-6);
  EXPECT_EQ(s.topics.at("flydar/imu").seq_gaps, 2u);
  EXPECT_EQ(s.total_lost(), 2u);
  EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/rate.png"));
  const auto text = eval::run::format(s);
  EXPECT_NE(text.find("samples lost      2"), std::string::npos) << text;
  std::filesystem::remove_all(dir);
}

// The onboard set records flydar/imu_batch instead of flydar/imu: its samples count the same, and a
// lost batch shows as a gap of the batch seq.
TEST(RunEval, ReadsBatchedImu) {
  const auto dir = std::filesystem::temp_directory_path() / ("flydar-eval-run-batch-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "run.mcap").string();
  const std::int64_t t0 = 1'800'000'000LL * kNsPerSec;
  {
    SyntheticRun run(path);
    for (std::uint32_t b = 0; b < 100; ++b) {
      if (b == 50) continue;  // one batch lost
      msg::ImuBatch batch;
      batch.seq(b);
      for (std::uint32_t k = 0; k < 4; ++k) {
        msg::ImuSample imu;
        const std::uint32_t seq = 4 * b + k;
        imu.stamp(stamp(t0 + static_cast<std::int64_t>(seq) * kNsPerMs));
        imu.seq(seq);
        imu.gyro_clipping(k == 0 ? 0 : 4);  // three of four saturated
        batch.samples().push_back(imu);
      }
      run.put<msg::ImuBatchPubSubType>("flydar/imu_batch", batch, t0 + static_cast<std::int64_t>(4 * b) * kNsPerMs);
    }
    run.close();
  }
  const auto s = eval::run::evaluate(path, {});
  EXPECT_EQ(s.topics.at("flydar/imu_batch").messages, 99u);
  EXPECT_EQ(s.topics.at("flydar/imu_batch").seq_gaps, 1u);
  EXPECT_NEAR(s.gyro_saturated_fraction, 0.75, 1e-9);
  std::filesystem::remove_all(dir);
}

TEST(RunEval, MissingFileIsAnError) { EXPECT_THROW(eval::run::evaluate("/nonexistent/run.mcap", {}), std::runtime_error); }

}  // namespace
}  // namespace flydar
