#include "flydar/ground/terminal_view.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "flydar/common/time.hpp"

namespace flydar::ground {
namespace {
constexpr const char* kClear = "\x1b[H\x1b[2J";
constexpr const char* kBold = "\x1b[1m";
constexpr const char* kYellow = "\x1b[33m";
constexpr const char* kRed = "\x1b[31m";
constexpr const char* kReset = "\x1b[0m";

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

struct Painter {
  bool color;
  std::string paint(const std::string& text, const char* code) const {
    return color ? std::string(code) + text + kReset : text;
  }
};

std::string age_text(double age_s) { return age_s < 0 ? "-" : fmt::format("{:.1f}", age_s); }

std::string link_row(const char* name, const TopicSummary& t, const Painter& p) {
  const std::string loss = t.has_seq ? fmt::format("{:>7} {:>6.2f}", t.seq.lost, 100.0 * t.seq.loss_ratio()) : fmt::format("{:>7} {:>6}", "-", "-");
  std::string row = fmt::format("  {:<18} {:>8.1f} {:>9} {} {:>6} {:>8.1f}/{:<8.1f} {:>6}", name, t.rate_hz, t.received, loss,
                                t.has_seq ? std::to_string(t.seq.late) : "-", t.latency_p50_ms, t.latency_p99_ms, age_text(t.age_s));
  if (t.seq.lost > 0) return p.paint(row, kYellow);
  return row;
}
}  // namespace

std::string render_screen(const GroundState& s, const ScreenInfo& info, bool clear) {
  const Painter p{info.color};
  std::string out = clear ? kClear : "";
  out += p.paint("flydar-ground", kBold) + "  " + format_utc(s.now_ns);
  if (!info.foxglove.empty()) out += "   foxglove " + info.foxglove;
  out += "\n\n";

  // Rate and heading.
  if (s.rate) {
    const auto& r = *s.rate;
    std::string state = to_string(r.state);
    if (r.state == EstimatorState::Lost) state = p.paint(state, kRed);
    else if (r.state == EstimatorState::Initialising) state = p.paint(state, kYellow);
    out += fmt::format("RATE      {:8.4f} Hz ({:7.2f} rad/s)  heading {}  {}  {}{}", r.rate_hz, r.rate_rad_s,
                       r.heading_valid ? fmt::format("{:6.1f} deg", deg(r.heading_rad)) : std::string("   -      "), state,
                       to_string(r.method), r.gyro_saturated ? "  gyro saturated" : "");
    if (s.truth_rate) out += fmt::format("   truth {:.4f} Hz (error {:+.4f})", s.truth_rate->rate_hz, r.rate_hz - s.truth_rate->rate_hz);
    out += "\n";
  } else {
    out += "RATE      (nothing received)\n";
  }
  // Scans.
  if (s.scan) {
    out += fmt::format("SCAN      {:6.2f} /s  {} points ({} returns)  revolution {}  mean {:.0f} points/scan\n",
                       s.topic(Topic::Scan).rate_hz, s.scan->points, s.scan->returns, s.scan->revolution, s.scan_points_mean);
  } else {
    out += "SCAN      (nothing received)\n";
  }
  // Pose.
  if (s.pose) {
    out += fmt::format("POSE      x {:8.3f} m  y {:8.3f} m  yaw {:7.2f} deg  poses {}  loop closures {}  path {:.1f} m",
                       s.pose->x_m, s.pose->y_m, deg(s.pose->yaw_rad), s.poses, s.loop_closures, s.path_length_m);
    if (s.truth_pose) {
      out += fmt::format("   truth ({:.3f}, {:.3f})", s.truth_pose->x_m, s.truth_pose->y_m);
    }
    out += "\n";
  } else {
    out += "POSE      (nothing received)\n";
  }
  // Map.
  if (s.map) {
    const auto& m = *s.map;
    out += fmt::format("MAP       {} x {} cells @ {:.3f} m ({:.1f} x {:.1f} m)  known {:.1f} m2  occupied {}  seq {}  age {}\n",
                       m.width, m.height, m.resolution_m, m.width * m.resolution_m, m.height * m.resolution_m, m.known_area_m2,
                       m.occupied_cells, m.seq, age_text(s.topic(Topic::Map).age_s));
  } else {
    out += "MAP       (nothing received)\n";
  }

  // Link: rate, loss from sequence gaps, latency stamp -> arrival.
  out += "\n" + p.paint("LINK", kBold) + "  (latency = arrival - sample stamp; across hosts it assumes synchronised clocks)\n";
  out += fmt::format("  {:<18} {:>8} {:>9} {:>7} {:>6} {:>6} {:>17} {:>6}\n", "topic", "Hz", "received", "lost", "loss%",
                     "late", "latency p50/p99 ms", "age s");
  for (int i = 0; i < kTopicCount; ++i) {
    const auto t = static_cast<Topic>(i);
    const auto& sum = s.topic(t);
    if (sum.received == 0 && (t == Topic::TruthRate || t == Topic::TruthPose)) continue;
    out += link_row(topic_name(t), sum, p) + "\n";
  }

  // Services.
  out += "\n" + p.paint("SERVICES", kBold) + fmt::format("  ({} reporting, {} stale)\n", s.services.size(), s.stale_services);
  if (!s.services.empty()) {
    out += fmt::format("  {:<22} {:<6} {:>10} {:>10} {:>8} {:>8} {:>17} {:>6} {:>7} {:>6}\n", "service", "level", "in", "out",
                       "rejected", "dropped", "latency p50/p99 ms", "cpu %", "rss MB", "age s");
  }
  for (const auto& v : s.services) {
    const auto& h = v.last;
    std::string row = fmt::format("  {:<22} {:<6} {:>10} {:>10} {:>8} {:>8} {:>8.2f}/{:<8.2f} {:>6.1f} {:>7.1f} {:>6}", h.service,
                                  to_string(h.level), h.samples_in, h.samples_out, h.rejected, h.dropped, h.latency_p50_ms,
                                  h.latency_p99_ms, h.cpu_percent, h.rss_mb, age_text(v.age_s));
    if (v.stale) row = p.paint(row + "  STALE", kRed);
    else if (h.level == HealthLevel::Error) row = p.paint(row, kRed);
    else if (h.level == HealthLevel::Warn) row = p.paint(row, kYellow);
    out += row + "\n";
    if (!h.message.empty()) out += "      " + h.message + "\n";
  }

  if (s.rejected_total > 0) {
    out += "\n" + p.paint("REJECTED", kBold) + fmt::format("  {} samples\n", s.rejected_total);
    for (const auto& [reason, n] : s.rejected) out += fmt::format("  {:<50} {}\n", reason, n);
  }
  if (!info.last_snapshot.empty()) out += "\nlast snapshot: " + info.last_snapshot + "\n";
  if (info.keys) out += "\n[s] snapshot   [q] quit\n";
  return out;
}

std::string render_status_line(const GroundState& s) {
  std::string out;
  if (s.rate) {
    out += fmt::format("rate {:.3f} Hz {}", s.rate->rate_hz, to_string(s.rate->state));
    if (s.rate->heading_valid) out += fmt::format(" hdg {:.0f}", deg(s.rate->heading_rad));
  } else {
    out += "rate -";
  }
  if (s.scan) {
    out += fmt::format(" | scan {:.1f}/s {} pts", s.topic(Topic::Scan).rate_hz, s.scan->points);
  } else {
    out += " | scan -";
  }
  if (s.pose) {
    out += fmt::format(" | pose ({:.2f}, {:.2f}) {} loops", s.pose->x_m, s.pose->y_m, s.loop_closures);
  } else {
    out += " | pose -";
  }
  if (s.map) {
    out += fmt::format(" | map {}x{}", s.map->width, s.map->height);
  } else {
    out += " | map -";
  }
  out += " | lost";
  for (Topic t : {Topic::Rate, Topic::Scan, Topic::Pose}) {
    const auto& sum = s.topic(t);
    out += fmt::format(" {} {}", std::string(topic_name(t)).substr(7), sum.seq.lost);
  }
  const auto& scan = s.topic(Topic::Scan);
  if (scan.received > 0) out += fmt::format(" | scan latency p50 {:.1f} ms", scan.latency_p50_ms);
  out += fmt::format(" | services {}", s.services.size());
  if (s.stale_services) out += fmt::format(" ({} STALE)", s.stale_services);
  if (s.rejected_total) out += fmt::format(" | rejected {}", s.rejected_total);
  return out;
}

}  // namespace flydar::ground
