#include "flydar/scan_assembler/assembler.hpp"

#include <cmath>
#include <utility>

#include "flydar/common/time.hpp"

namespace flydar::scan {
namespace {
TrackConfig track_config(const AssemblerConfig& c) {
  TrackConfig t;
  t.max_gap_s = c.max_rate_gap_s;
  t.history_s = c.rate_history_s;
  t.require_tracking = c.require_tracking;
  return t;
}
CutterConfig cutter_config(const AssemblerConfig& c) {
  CutterConfig k;
  k.max_duration_s = 1.0 / c.min_rate_hz;
  k.max_laser_gap_s = c.max_laser_gap_s;
  return k;
}
}  // namespace

ScanAssembler::ScanAssembler(const AssemblerConfig& config)
    : config_(config),
      track_(track_config(config)),
      cutter_(cutter_config(config)) {}

void ScanAssembler::add_rate(const RateSample& sample) {
  ++stats_.rate_in;
  if (track_.add(sample) == HeadingTrack::AddResult::Rejected) ++stats_.rejected[track_.last_reason()];
  process(false);
}

void ScanAssembler::add_laser(const LaserBlock& block) {
  const std::size_t n = block.ranges_m.size();
  if (block.quality.size() != n || (!block.time_offsets_s.empty() && block.time_offsets_s.size() != n)) {
    stats_.rejected["laser_malformed_block"] += n;
    return;
  }
  if (!(block.sample_period_s > 0.0) || !std::isfinite(block.sample_period_s)) {
    stats_.rejected["laser_bad_period"] += n;
    return;
  }
  const double period_ns = block.sample_period_s * 1e9;
  for (std::size_t i = 0; i < n; ++i) {
    double offset_ns = static_cast<double>(i) * period_ns;
    if (!block.time_offsets_s.empty()) offset_ns += static_cast<double>(block.time_offsets_s[i]) * 1e9;
    const std::int64_t t = block.first_ns + static_cast<std::int64_t>(std::llround(offset_ns));
    ++stats_.laser_in;
    if (have_laser_ && t <= last_laser_ns_) {
      ++stats_.rejected["laser_time_not_increasing"];
      continue;
    }
    have_laser_ = true;
    last_laser_ns_ = t;
    pending_.push_back({t, block.ranges_m[i], block.quality[i]});
  }
  process(false);
}

void ScanAssembler::resolve(const Pending& p, const HeadingTrack::Query& q) {
  if (q.status == HeadingTrack::Query::Status::Ok) {
    cutter_.add({p.t_ns, q.heading_rad + config_.mount_yaw_rad, q.rate_rad_s, q.segment, p.range_m, p.quality});
  } else {
    cutter_.unknown(p.t_ns, q.reason);
  }
}

void ScanAssembler::process(bool final) {
  while (!pending_.empty()) {
    const Pending& p = pending_.front();
    HeadingTrack::Query q = track_.at(p.t_ns);
    if (q.status == HeadingTrack::Query::Status::Wait) {
      // The rate stream does not reach this sample yet: wait (bounded in laser time).
      const bool waited_enough = final || ns_to_s(last_laser_ns_ - p.t_ns) > config_.rate_wait_s;
      if (!waited_enough) break;
      q = track_.at(p.t_ns, config_.max_extrapolation_s);
      if (q.status != HeadingTrack::Query::Status::Ok) {
        q.status = HeadingTrack::Query::Status::Unresolvable;
        q.reason = "rate_timeout";
      }
    }
    resolve(p, q);
    pending_.pop_front();
  }
  stats_.pending = pending_.size();
  // Rate history older than the oldest sample still waiting is no longer needed.
  if (!pending_.empty()) {
    track_.forget_before(pending_.front().t_ns);
  } else if (have_laser_) {
    track_.forget_before(last_laser_ns_);
  }
  emit_completed();
}

void ScanAssembler::emit_completed() {
  for (Revolution& rev : cutter_.take_completed()) {
    Scan s = make_scan(rev, config_, &stats_.geometry);
    ++stats_.scans_out;
    stats_.points_out += s.size();
    scans_.push_back(std::move(s));
  }
}

void ScanAssembler::finish() {
  process(true);
  cutter_.finish();
}

std::vector<Scan> ScanAssembler::take_scans() { return std::exchange(scans_, {}); }

AssemblerStats ScanAssembler::stats() const {
  AssemblerStats s = stats_;
  s.dropped_samples = cutter_.dropped_samples();
  s.dropped_revolutions = cutter_.dropped_revolutions();
  return s;
}

}  // namespace flydar::scan
