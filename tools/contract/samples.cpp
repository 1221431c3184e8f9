#include "flydar/contract/samples.hpp"

#include <cstdio>

namespace flydar::contract {
namespace {

// Values that exercise sign, fraction and magnitude; exactly representable in float where a
// float field holds them.
double dv(std::uint32_t k, int field) { return (static_cast<double>(k) + 1.0) * (field % 2 ? -1.0 : 1.0) * 0.125 + field * 1000.0; }
float fv(std::uint32_t k, int field) { return static_cast<float>(dv(k, field)); }

msg::Time time_of(std::uint32_t k) {
  msg::Time t;
  t.sec(1'800'000'000 + static_cast<std::int32_t>(k));
  t.nanosec(123'456'789u + k);
  return t;
}
msg::Vector3 vec(std::uint32_t k, int f) {
  msg::Vector3 v;
  v.x(dv(k, f));
  v.y(dv(k, f + 1));
  v.z(dv(k, f + 2));
  return v;
}
msg::Pose2D pose(std::uint32_t k, int f) {
  msg::Pose2D p;
  p.x(dv(k, f));
  p.y(dv(k, f + 1));
  p.yaw(dv(k, f + 2) * 1e-3);
  return p;
}
std::vector<float> floats(std::uint32_t k, int f, std::size_t n) {
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = fv(k, f + static_cast<int>(i));
  return v;
}
std::vector<std::uint8_t> bytes(std::uint32_t k, std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((k * 31 + i * 7) & 0xFF);
  return v;
}
std::size_t len(std::uint32_t k) { return 3 + k % 5; }

// ---- digest formatting ----
struct Out {
  std::string s;
  void sep() {
    if (!s.empty()) s += ' ';
  }
  Out& i(long long v) {
    sep();
    s += std::to_string(v);
    return *this;
  }
  Out& u(unsigned long long v) {
    sep();
    s += std::to_string(v);
    return *this;
  }
  Out& d(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    sep();
    s += b;
    return *this;
  }
  Out& f(float v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
    sep();
    s += b;
    return *this;
  }
  Out& str(const std::string& v) {
    sep();
    s += "\"" + v + "\"";
    return *this;
  }
  Out& t(const msg::Time& v) { return i(v.sec()).u(v.nanosec()); }
  Out& v3(const msg::Vector3& v) { return d(v.x()).d(v.y()).d(v.z()); }
  Out& p2(const msg::Pose2D& v) { return d(v.x()).d(v.y()).d(v.yaw()); }
  template <typename Seq, typename Fn>
  Out& seq(const Seq& v, Fn each) {
    sep();
    s += "[";
    bool first = true;
    for (const auto& e : v) {
      if (!first) s += ",";
      first = false;
      Out o;
      each(o, e);
      s += o.s;
    }
    s += "]";
    return *this;
  }
};
auto ff = [](Out& o, float v) { o.f(v); };
auto fu = [](Out& o, auto v) { o.u(static_cast<unsigned long long>(v)); };
auto fi = [](Out& o, auto v) { o.i(static_cast<long long>(v)); };
auto fd = [](Out& o, double v) { o.d(v); };
auto fc = [](Out& o, const msg::Counter& c) { o.str(c.name().to_string()).u(c.value()); };

}  // namespace

template <>
msg::ImuSample make<msg::ImuSample>(std::uint32_t k) {
  msg::ImuSample s;
  s.stamp(time_of(k));
  s.device_time_us(5'000'000'000ull + k);
  s.seq(k);
  s.link_seq(static_cast<std::uint8_t>(k & 0xFF));
  s.source(static_cast<msg::ImuSource>(k % 4));
  s.gyro(vec(k, 1));
  s.accel(vec(k, 4));
  s.mag(vec(k, 7));
  s.fresh(static_cast<std::uint16_t>(0x1FF & (k * 37)));
  s.gyro_clipping(static_cast<std::uint8_t>(k % 8));
  s.gyro_range_rad_s(34.9 + k);
  s.temperature_c(fv(k, 10));
  return s;
}

template <>
msg::RateEstimate make<msg::RateEstimate>(std::uint32_t k) {
  msg::RateEstimate s;
  s.stamp(time_of(k));
  s.seq(k);
  s.method(static_cast<msg::EstimatorMethod>(k % 2));
  s.state(static_cast<msg::EstimatorState>(k % 3));
  s.rate_rad_s(dv(k, 1));
  s.rate_hz(dv(k, 2));
  s.heading_rad(dv(k, 3));
  s.heading_valid(k % 2 == 0);
  s.gyro_bias_rad_s(dv(k, 4));
  s.rate_variance(dv(k, 5));
  s.heading_variance(dv(k, 6));
  s.gyro_saturated(k % 3 == 0);
  s.revolution(k * 3);
  return s;
}

template <>
msg::RangeBatch make<msg::RangeBatch>(std::uint32_t k) {
  msg::RangeBatch s;
  s.first_stamp(time_of(k));
  s.first_index(10'000'000'000ull + k);
  s.seq(k);
  s.sample_period_s(1.0 / 16000.0);
  s.time_offsets_s(floats(k, 1, len(k)));
  s.ranges_m(floats(k, 2, len(k)));
  s.quality(bytes(k, len(k)));
  s.range_min_m(0.2f);
  s.range_max_m(fv(k, 3));
  return s;
}

template <>
msg::PlanarScan make<msg::PlanarScan>(std::uint32_t k) {
  msg::PlanarScan s;
  s.start_stamp(time_of(k));
  s.end_stamp(time_of(k + 1));
  s.revolution(k + 7);
  s.seq(k);
  s.angle_mode(static_cast<msg::ScanAngleMode>(k % 2));
  s.angles_rad(floats(k, 1, len(k)));
  s.ranges_m(floats(k, 2, len(k)));
  s.time_offsets_s(floats(k, 3, len(k)));
  s.quality(bytes(k, len(k)));
  s.mean_rate_rad_s(dv(k, 4));
  s.angular_resolution_rad(dv(k, 5));
  s.range_min_m(fv(k, 6));
  s.range_max_m(fv(k, 7));
  return s;
}

template <>
msg::Pose2DStamped make<msg::Pose2DStamped>(std::uint32_t k) {
  msg::Pose2DStamped s;
  s.stamp(time_of(k));
  s.seq(k);
  s.scan_revolution(k + 7);
  s.pose(pose(k, 1));
  std::array<double, 9> c{};
  for (int i = 0; i < 9; ++i) c[static_cast<std::size_t>(i)] = dv(k, 10 + i);
  s.covariance(c);
  s.loop_closed(k % 4 == 1);
  return s;
}

template <>
msg::OccupancyGrid make<msg::OccupancyGrid>(std::uint32_t k) {
  msg::OccupancyGrid s;
  s.stamp(time_of(k));
  s.seq(k);
  s.resolution_m(0.05f);
  s.width(4 + k % 3);
  s.height(3);
  s.origin(pose(k, 1));
  std::vector<std::int8_t> cells(s.width() * s.height());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int v = static_cast<int>((k + i) % 103) - 1;  // -1 .. 101 wraps into -1..100 range below
    cells[i] = static_cast<std::int8_t>(v > 100 ? -1 : v);
  }
  s.data(cells);
  return s;
}

template <>
msg::Health make<msg::Health>(std::uint32_t k) {
  msg::Health s;
  s.service("service-" + std::to_string(k));  // one instance per sample: Health is keyed, KEEP_LAST 1
  s.stamp(time_of(k));
  s.host("host-a");
  s.pid(4000 + k);
  s.level(static_cast<msg::HealthLevel>(k % 3));
  s.message(k % 2 ? "" : "sample message " + std::to_string(k));
  s.uptime_s(dv(k, 1));
  s.samples_in(1000ull * k);
  s.samples_out(999ull * k);
  s.rejected(k);
  s.dropped(k / 2);
  std::vector<msg::Counter> rej;
  for (std::uint32_t i = 0; i < k % 3 + 1; ++i) {
    msg::Counter c;
    c.name("reason_" + std::to_string(i));
    c.value(k + i);
    rej.push_back(c);
  }
  s.rejected_by_reason(rej);
  std::vector<msg::Counter> drop(1);
  drop[0].name("queue_full");
  drop[0].value(k / 2);
  s.dropped_by_reason(drop);
  s.latency_p50_ms(dv(k, 2));
  s.latency_p99_ms(dv(k, 3));
  s.latency_max_ms(dv(k, 4));
  s.cpu_percent(dv(k, 5));
  s.rss_mb(dv(k, 6));
  return s;
}

template <>
msg::TruthRate make<msg::TruthRate>(std::uint32_t k) {
  msg::TruthRate s;
  s.stamp(time_of(k));
  s.rate_rad_s(dv(k, 1));
  s.rate_hz(dv(k, 2));
  s.heading_rad(dv(k, 3));
  s.rate_command_hz(dv(k, 4));
  return s;
}

template <>
msg::TruthPose make<msg::TruthPose>(std::uint32_t k) {
  msg::TruthPose s;
  s.stamp(time_of(k));
  s.position_m(vec(k, 1));
  s.roll_rad(dv(k, 4));
  s.pitch_rad(dv(k, 5));
  s.yaw_rad(dv(k, 6));
  return s;
}

template <>
msg::TruthLaser make<msg::TruthLaser>(std::uint32_t k) {
  msg::TruthLaser s;
  s.first_stamp(time_of(k));
  s.first_index(10'000'000'000ull + k);
  s.sample_period_s(1.0 / 16000.0);
  s.beam_angle_rad(floats(k, 1, len(k)));
  s.true_range_m(floats(k, 2, len(k)));
  return s;
}

std::string digest(const msg::ImuSample& s) {
  Out o;
  o.t(s.stamp()).u(s.device_time_us()).u(s.seq()).u(s.link_seq()).i(s.source());
  o.v3(s.gyro()).v3(s.accel()).v3(s.mag()).u(s.fresh()).u(s.gyro_clipping()).d(s.gyro_range_rad_s()).f(s.temperature_c());
  return o.s;
}
std::string digest(const msg::RateEstimate& s) {
  Out o;
  o.t(s.stamp()).u(s.seq()).i(s.method()).i(s.state()).d(s.rate_rad_s()).d(s.rate_hz()).d(s.heading_rad());
  o.u(s.heading_valid()).d(s.gyro_bias_rad_s()).d(s.rate_variance()).d(s.heading_variance()).u(s.gyro_saturated());
  o.u(s.revolution());
  return o.s;
}
std::string digest(const msg::RangeBatch& s) {
  Out o;
  o.t(s.first_stamp()).u(s.first_index()).u(s.seq()).d(s.sample_period_s());
  o.seq(s.time_offsets_s(), ff).seq(s.ranges_m(), ff).seq(s.quality(), fu).f(s.range_min_m()).f(s.range_max_m());
  return o.s;
}
std::string digest(const msg::PlanarScan& s) {
  Out o;
  o.t(s.start_stamp()).t(s.end_stamp()).u(s.revolution()).u(s.seq()).i(s.angle_mode());
  o.seq(s.angles_rad(), ff).seq(s.ranges_m(), ff).seq(s.time_offsets_s(), ff).seq(s.quality(), fu);
  o.d(s.mean_rate_rad_s()).d(s.angular_resolution_rad()).f(s.range_min_m()).f(s.range_max_m());
  return o.s;
}
std::string digest(const msg::Pose2DStamped& s) {
  Out o;
  o.t(s.stamp()).u(s.seq()).u(s.scan_revolution()).p2(s.pose()).seq(s.covariance(), fd).u(s.loop_closed());
  return o.s;
}
std::string digest(const msg::OccupancyGrid& s) {
  Out o;
  o.t(s.stamp()).u(s.seq()).f(s.resolution_m()).u(s.width()).u(s.height()).p2(s.origin()).seq(s.data(), fi);
  return o.s;
}
std::string digest(const msg::Health& s) {
  Out o;
  o.str(s.service().to_string()).t(s.stamp()).str(s.host().to_string()).u(s.pid()).i(s.level()).str(s.message().to_string());
  o.d(s.uptime_s()).u(s.samples_in()).u(s.samples_out()).u(s.rejected()).u(s.dropped());
  o.seq(s.rejected_by_reason(), fc).seq(s.dropped_by_reason(), fc);
  o.d(s.latency_p50_ms()).d(s.latency_p99_ms()).d(s.latency_max_ms()).d(s.cpu_percent()).d(s.rss_mb());
  return o.s;
}
std::string digest(const msg::TruthRate& s) {
  Out o;
  o.t(s.stamp()).d(s.rate_rad_s()).d(s.rate_hz()).d(s.heading_rad()).d(s.rate_command_hz());
  return o.s;
}
std::string digest(const msg::TruthPose& s) {
  Out o;
  o.t(s.stamp()).v3(s.position_m()).d(s.roll_rad()).d(s.pitch_rad()).d(s.yaw_rad());
  return o.s;
}
std::string digest(const msg::TruthLaser& s) {
  Out o;
  o.t(s.first_stamp()).u(s.first_index()).d(s.sample_period_s()).seq(s.beam_angle_rad(), ff).seq(s.true_range_m(), ff);
  return o.s;
}

namespace {
std::uint32_t from_time(const msg::Time& t) { return static_cast<std::uint32_t>(t.sec() - 1'800'000'000); }
}  // namespace
std::uint32_t index_of(const msg::ImuSample& s) { return s.seq(); }
std::uint32_t index_of(const msg::RateEstimate& s) { return s.seq(); }
std::uint32_t index_of(const msg::RangeBatch& s) { return s.seq(); }
std::uint32_t index_of(const msg::PlanarScan& s) { return s.seq(); }
std::uint32_t index_of(const msg::Pose2DStamped& s) { return s.seq(); }
std::uint32_t index_of(const msg::OccupancyGrid& s) { return s.seq(); }
std::uint32_t index_of(const msg::Health& s) { return from_time(s.stamp()); }
std::uint32_t index_of(const msg::TruthRate& s) { return from_time(s.stamp()); }
std::uint32_t index_of(const msg::TruthPose& s) { return from_time(s.stamp()); }
std::uint32_t index_of(const msg::TruthLaser& s) { return from_time(s.first_stamp()); }

}  // namespace flydar::contract
