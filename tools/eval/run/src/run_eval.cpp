#include "flydar/eval/run/run_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "CommonPubSubTypes.h"
#include "HealthPubSubTypes.h"
#include "ImuBatchPubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "LaserPubSubTypes.h"
#include "RatePubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "SlamPubSubTypes.h"
#include "TruthPubSubTypes.h"
#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/eval/slam/metrics.hpp"
#include "flydar/mcap/reader.hpp"
#include "flydar/plot/figure.hpp"
#include "flydar/plot/map_render.hpp"
#include "flydar/record/cdr.hpp"

namespace flydar::eval::run {
namespace {

std::int64_t ns(const msg::Time& t) { return static_cast<std::int64_t>(t.sec()) * kNsPerSec + t.nanosec(); }

// Missing sequence numbers in a set of received seq values (wrap-free: 32-bit counters from 0).
std::uint64_t gaps(std::vector<std::uint32_t> seqs) {
  if (seqs.size() < 2) return 0;
  std::sort(seqs.begin(), seqs.end());
  seqs.erase(std::unique(seqs.begin(), seqs.end()), seqs.end());
  return static_cast<std::uint64_t>(seqs.back() - seqs.front() + 1) - seqs.size();
}

struct Series {
  std::vector<std::int64_t> t;
  std::vector<double> v;
  // Linear interpolation; NaN outside the covered span.
  double at(std::int64_t q) const {
    if (t.empty() || q < t.front() || q > t.back()) return std::nan("");
    auto it = std::lower_bound(t.begin(), t.end(), q);
    const std::size_t i = static_cast<std::size_t>(it - t.begin());
    if (t[i] == q || i == 0) return v[i];
    const double a = static_cast<double>(q - t[i - 1]) / static_cast<double>(t[i] - t[i - 1]);
    return v[i - 1] + a * (v[i] - v[i - 1]);
  }
};

// Heading interpolation across the wrap: interpolate the unwrapped angle.
Series unwrap(Series s) {
  for (std::size_t i = 1; i < s.v.size(); ++i) s.v[i] = s.v[i - 1] + wrap_pi(s.v[i] - s.v[i - 1]);
  return s;
}

template <typename PubSub, typename T>
bool decode(const mcap::MessageView& m, T& out) {
  auto s = record::from_cdr<PubSub, T>(std::span<const std::uint8_t>(m.message.data.data(), m.message.data.size()));
  if (!s) return false;
  out = std::move(*s);
  return true;
}

void draw(const RunSummary& s, const Options& o, const Series& truth_rate, const std::vector<double>& est_t,
          const std::vector<double>& est_hz, const std::vector<double>& gyro_t, const std::vector<double>& gyro_hz,
          std::int64_t t0, const msg::OccupancyGrid* map, const std::vector<eval::slam::StampedPose2>& est,
          const std::vector<eval::slam::StampedPose2>& truth, const eval::slam::AteResult& ate) {
  std::filesystem::create_directories(o.out_dir);
  {
    plot::Figure fig(1400, 700);
    fig.title("Spin rate: truth, saturated gyro and the estimate");
    auto& p = fig.add_panel("", "time (s)", "rate (Hz)");
    std::vector<double> tt, tv;
    for (std::size_t i = 0; i < truth_rate.t.size(); i += 4) {
      tt.push_back(ns_to_s(truth_rate.t[i] - t0));
      tv.push_back(truth_rate.v[i]);
    }
    p.line(tt, tv, "truth", plot::colors::kBlack, 2.0);
    p.line(gyro_t, gyro_hz, "gyro (saturated)", plot::colors::cycle(1), 1.0);
    p.line(est_t, est_hz, "estimate", plot::colors::cycle(0), 1.5);
    fig.save_png(o.out_dir + "/rate.png");
  }
  if (map && map->width() > 0) {
    plot::GridView g{static_cast<int>(map->width()), static_cast<int>(map->height()), map->resolution_m(),
                     map->origin().x(), map->origin().y(),
                     map->data().data()};
    plot::MapStyle style;
    style.title = "SLAM map and trajectory (ATE " + std::to_string(s.ate_rms_m).substr(0, 5) + " m)";
    plot::MapImage img(g, style);
    // Truth brought into the SLAM frame with the inverse of the ATE alignment.
    const auto& T = ate.T_truth_estimate;
    const double c = std::cos(T.theta), sn = std::sin(T.theta);
    std::vector<plot::Point> tp, ep;
    for (const auto& p : truth) {
      const double dx = p.pose.x - T.x, dy = p.pose.y - T.y;
      tp.push_back({c * dx + sn * dy, -sn * dx + c * dy});
    }
    for (const auto& p : est) ep.push_back({p.pose.x, p.pose.y});
    img.trajectory(tp, "truth", plot::colors::kBlack, 1.5);
    img.trajectory(ep, "SLAM", plot::colors::cycle(3), 2.0);
    img.save_png(o.out_dir + "/map.png");
  }
}

}  // namespace

std::uint64_t RunSummary::total_lost() const {
  std::uint64_t n = 0;
  for (const auto& [name, t] : topics) n += t.seq_gaps + t.recorder_dropped + t.recorder_lost;
  for (const auto& [name, d] : service_dropped) n += d;
  return n;
}

RunSummary evaluate(const std::string& mcap_path, const Options& o) {
  if (!std::filesystem::exists(mcap_path)) throw std::runtime_error(mcap_path + ": no such recording");
  mcap::Reader reader(mcap_path);
  RunSummary s;
  Series truth_rate, truth_heading;
  std::vector<msg::RateEstimate> rates;
  std::vector<eval::slam::StampedPose2> poses, truth_poses;
  msg::OccupancyGrid last_map;
  std::map<std::string, std::vector<std::uint32_t>> seqs;
  std::map<std::string, msg::Health> health;
  std::vector<double> gyro_t, gyro_hz;
  std::uint64_t points = 0, saturated = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  bool have_offset = false;
  std::int64_t last_offset = 0;

  // One IMU sample, from flydar/imu or inside flydar/imu_batch (a recording of a gateway that
  // publishes both holds every sample twice: taken once, by its seq).
  std::set<std::uint32_t> imu_seen;
  auto take_imu = [&](const msg::ImuSample& e) {
    if (!imu_seen.insert(e.seq()).second) return;
    if (e.gyro_clipping() & 4) saturated++;
    // The host stamp minus the device clock changes only by the drift (ppm) between samples
    // of a good clock mapping; a step moves every later stamp and shows as a rate spike.
    const std::int64_t offset = ns(e.stamp()) - static_cast<std::int64_t>(e.device_time_us()) * 1000;
    if (have_offset) {
      const double step_us = std::abs(static_cast<double>(offset - last_offset)) / 1e3;
      s.imu_mapping_max_step_us = std::max(s.imu_mapping_max_step_us, step_us);
      if (step_us > 100.0) s.imu_mapping_steps++;
    }
    have_offset = true;
    last_offset = offset;
    if (e.seq() % 4 == 0) {
      gyro_t.push_back(static_cast<double>(ns(e.stamp())));
      gyro_hz.push_back(rad_s_to_hz(e.gyro().z()));
    }
  };

  mcap::MessageView m;
  auto cursor = reader.messages();
  while (cursor.next(m)) {
    const std::string& topic = m.channel->topic;
    s.topics[topic].messages++;
    const auto t_log = static_cast<std::int64_t>(m.message.log_time);
    if (!first_ns) first_ns = t_log;
    last_ns = t_log;
    if (topic == "flydar/rate") {
      msg::RateEstimate e;
      if (decode<msg::RateEstimatePubSubType>(m, e)) {
        seqs[topic].push_back(e.seq());
        rates.push_back(e);
      }
    } else if (topic == "flydar/truth/rate") {
      msg::TruthRate e;
      if (decode<msg::TruthRatePubSubType>(m, e)) {
        truth_rate.t.push_back(ns(e.stamp()));
        truth_rate.v.push_back(e.rate_hz());
        truth_heading.t.push_back(ns(e.stamp()));
        truth_heading.v.push_back(e.heading_rad());
      }
    } else if (topic == "flydar/pose") {
      msg::Pose2DStamped e;
      if (decode<msg::Pose2DStampedPubSubType>(m, e)) {
        seqs[topic].push_back(e.seq());
        poses.push_back({ns(e.stamp()), {e.pose().x(), e.pose().y(), e.pose().yaw()}});
        if (e.loop_closed()) s.loop_closures++;
      }
    } else if (topic == "flydar/truth/pose") {
      msg::TruthPose e;
      if (decode<msg::TruthPosePubSubType>(m, e))
        truth_poses.push_back({ns(e.stamp()), {e.position_m().x(), e.position_m().y(), e.yaw_rad()}});
    } else if (topic == "flydar/map") {
      msg::OccupancyGrid e;
      if (decode<msg::OccupancyGridPubSubType>(m, e)) {
        last_map = std::move(e);
        s.have_map = true;
      }
    } else if (topic == "flydar/scan") {
      msg::PlanarScan e;
      if (decode<msg::PlanarScanPubSubType>(m, e)) {
        seqs[topic].push_back(e.seq());
        points += e.ranges_m().size();
        s.scans++;
      }
    } else if (topic == "flydar/imu") {
      msg::ImuSample e;
      if (decode<msg::ImuSamplePubSubType>(m, e)) {
        seqs[topic].push_back(e.seq());
        take_imu(e);
      }
    } else if (topic == "flydar/imu_batch") {
      // The onboard set's batched IMU path (one message per gateway read): the batches' own seq
      // shows lost messages; the samples inside count as IMU samples like flydar/imu's.
      msg::ImuBatch b;
      if (decode<msg::ImuBatchPubSubType>(m, b)) {
        seqs[topic].push_back(b.seq());
        for (const auto& e : b.samples()) take_imu(e);
      }
    } else if (topic == "flydar/laser") {
      msg::RangeBatch e;
      if (decode<msg::RangeBatchPubSubType>(m, e)) seqs[topic].push_back(e.seq());
    } else if (topic == "flydar/health") {
      msg::Health e;
      if (decode<msg::HealthPubSubType>(m, e)) health[e.service().to_string()] = e;
    }
  }
  s.duration_s = ns_to_s(last_ns - first_ns);
  for (auto& [topic, v] : seqs) s.topics[topic].seq_gaps = gaps(v);
  for (const auto& md : reader.metadata()) {
    if (md.name != "flydar.counters") continue;
    for (const auto& [k, v] : md.metadata) {
      const auto dot = k.rfind('.');
      if (dot == std::string::npos) continue;
      const std::string topic = k.substr(0, dot), what = k.substr(dot + 1);
      const std::uint64_t n = std::strtoull(v.c_str(), nullptr, 10);
      if (what == "dropped") s.topics[topic].recorder_dropped = n;
      if (what == "lost") s.topics[topic].recorder_lost = n;
    }
  }
  for (const auto& [name, h] : health) {
    if (name == "recorder") continue;  // its drops are counted per topic above
    s.service_dropped[name] = h.dropped();
    std::string reasons;
    for (const auto& c : h.dropped_by_reason()) {
      if (!reasons.empty()) reasons += ", ";
      reasons += std::string(c.name().c_str()) + " " + std::to_string(c.value());
    }
    s.service_drop_reasons[name] = reasons;
  }
  if (s.scans) s.mean_points_per_scan = static_cast<double>(points) / static_cast<double>(s.scans);
  if (!imu_seen.empty())
    s.gyro_saturated_fraction = static_cast<double>(saturated) / static_cast<double>(imu_seen.size());

  // Rate and heading against truth, from the first lock + settle time on.
  const Series heading_u = unwrap(truth_heading);
  std::int64_t lock_ns = 0;
  double se = 0, she = 0, shm = 0;
  std::vector<double> est_t, est_hz;
  const std::int64_t t0 = truth_rate.t.empty() ? first_ns : truth_rate.t.front();
  for (const auto& e : rates) {
    s.rate_ticks++;
    const std::int64_t t = ns(e.stamp());
    if (e.seq() % 4 == 0) {
      est_t.push_back(ns_to_s(t - t0));
      est_hz.push_back(e.state() == msg::ESTIMATOR_TRACKING ? e.rate_hz() : std::nan(""));
    }
    if (e.state() != msg::ESTIMATOR_TRACKING) continue;
    if (!lock_ns) lock_ns = t;
    if (t - lock_ns < s_to_ns(o.settle_s)) continue;
    const double tr = truth_rate.at(t);
    if (!std::isfinite(tr)) continue;
    s.rate_tracking++;
    const double err = e.rate_hz() - tr;
    se += err * err;
    s.rate_max_abs_hz = std::max(s.rate_max_abs_hz, std::abs(err));
    if (e.heading_valid()) {
      const double th = heading_u.at(t);
      if (std::isfinite(th)) {
        const double he = wrap_pi(e.heading_rad() - th);
        she += he * he;
        shm += he;
        s.heading_samples++;
      }
    }
  }
  for (auto& g : gyro_t) g = ns_to_s(static_cast<std::int64_t>(g) - t0);
  if (s.rate_tracking) s.rate_rms_hz = std::sqrt(se / static_cast<double>(s.rate_tracking));
  if (s.heading_samples) {
    s.heading_rms_deg = rad_to_deg(std::sqrt(she / static_cast<double>(s.heading_samples)));
    s.heading_mean_deg = rad_to_deg(shm / static_cast<double>(s.heading_samples));
  }
  if (truth_rate.t.empty()) s.notes.push_back("no flydar/truth/rate in the recording: rate error not computed");

  s.poses = poses.size();
  eval::slam::AteResult ate;
  if (!poses.empty() && !truth_poses.empty()) {
    ate = eval::slam::absolute_trajectory_error(poses, truth_poses, s_to_ns(o.tolerance_s));
    s.ate_matched = ate.matched;
    s.ate_rms_m = ate.rms_m;
    s.ate_max_m = ate.max_m;
  } else {
    s.notes.push_back("no poses or no truth poses: SLAM error not computed");
  }
  if (s.have_map) {
    s.map_width = last_map.width();
    s.map_height = last_map.height();
  }
  if (!o.out_dir.empty())
    draw(s, o, truth_rate, est_t, est_hz, gyro_t, gyro_hz, t0, s.have_map ? &last_map : nullptr, poses, truth_poses,
         ate);
  return s;
}

std::string format(const RunSummary& s) {
  std::ostringstream o;
  char b[256];
  std::snprintf(b, sizeof b, "Run summary: %.1f s recorded\n", s.duration_s);
  o << b;
  std::snprintf(b, sizeof b, "  rate estimate     RMS error %.4f Hz (max %.3f Hz) over %llu tracking ticks of %llu\n",
                s.rate_rms_hz, s.rate_max_abs_hz, static_cast<unsigned long long>(s.rate_tracking),
                static_cast<unsigned long long>(s.rate_ticks));
  o << b;
  std::snprintf(b, sizeof b, "  heading           RMS error %.2f deg (mean %+.2f) over %llu ticks; gyro saturated in %.0f%% of IMU samples\n",
                s.heading_rms_deg, s.heading_mean_deg, static_cast<unsigned long long>(s.heading_samples), 100.0 * s.gyro_saturated_fraction);
  o << b;
  std::snprintf(b, sizeof b, "  IMU clock mapping largest step %.0f us, %llu steps over 100 us\n", s.imu_mapping_max_step_us,
                static_cast<unsigned long long>(s.imu_mapping_steps));
  o << b;
  std::snprintf(b, sizeof b, "  scans             %llu, %.0f points each on average\n",
                static_cast<unsigned long long>(s.scans), s.mean_points_per_scan);
  o << b;
  std::snprintf(b, sizeof b, "  SLAM position     ATE RMS %.3f m (max %.3f m) over %llu poses; %llu loop closures; map %ux%u\n",
                s.ate_rms_m, s.ate_max_m, static_cast<unsigned long long>(s.ate_matched),
                static_cast<unsigned long long>(s.loop_closures), s.map_width, s.map_height);
  o << b;
  std::snprintf(b, sizeof b, "  samples lost      %llu\n", static_cast<unsigned long long>(s.total_lost()));
  o << b;
  for (const auto& [topic, t] : s.topics) {
    if (!t.seq_gaps && !t.recorder_dropped && !t.recorder_lost) continue;
    std::snprintf(b, sizeof b, "    %s: %llu missing by seq, %llu dropped and %llu lost by the recorder\n", topic.c_str(),
                  static_cast<unsigned long long>(t.seq_gaps), static_cast<unsigned long long>(t.recorder_dropped),
                  static_cast<unsigned long long>(t.recorder_lost));
    o << b;
  }
  for (const auto& [svc, d] : s.service_dropped) {
    if (!d) continue;
    std::snprintf(b, sizeof b, "    %s reported %llu dropped", svc.c_str(), static_cast<unsigned long long>(d));
    o << b;
    const auto r = s.service_drop_reasons.find(svc);
    if (r != s.service_drop_reasons.end() && !r->second.empty()) o << " (" << r->second << ")";
    o << "\n";
  }
  for (const auto& n : s.notes) o << "  note: " << n << "\n";
  return o.str();
}

}  // namespace flydar::eval::run
