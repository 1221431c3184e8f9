#include "flydar/scan_assembler/heading_track.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::scan {

HeadingTrack::HeadingTrack(const TrackConfig& config) : config_(config) {}

HeadingTrack::AddResult HeadingTrack::add(const RateSample& s) {
  last_reason_.clear();
  if (have_any_ && s.t_ns <= last_any_ns_) {
    last_reason_ = "rate_time_not_increasing";
    return AddResult::Rejected;
  }
  if (!std::isfinite(s.rate_rad_s) || !std::isfinite(s.heading_rad)) {
    last_reason_ = "rate_not_finite";
    return AddResult::Rejected;
  }
  const bool restarted = have_any_ && s.seq < last_seq_;
  have_any_ = true;
  last_any_ns_ = s.t_ns;
  last_seq_ = s.seq;
  if (restarted) {
    broken_ = true;
    break_reason_ = "rate_restart";
  }
  const bool usable = !config_.require_tracking || (s.state == RateState::Tracking && s.heading_valid);
  if (!usable) {
    broken_ = true;
    break_reason_ = "rate_not_tracking";
    last_reason_ = break_reason_;
    return AddResult::NotUsable;
  }
  const double psi = wrap_2pi(s.heading_rad);
  if (!broken_ && !points_.empty() && ns_to_s(s.t_ns - points_.back().t_ns) > config_.max_gap_s) {
    broken_ = true;
    break_reason_ = "rate_gap";
  }
  if (broken_ || points_.empty()) {
    ++segment_;
    points_.push_back({s.t_ns, psi, s.rate_rad_s, segment_, break_reason_});
    last_reason_ = restarted ? "rate_restart" : "";
    broken_ = false;
  } else {
    const Point& a = points_.back();
    const double predicted = 0.5 * (a.rate + s.rate_rad_s) * ns_to_s(s.t_ns - a.t_ns);
    const double step = predicted + wrap_pi(psi - wrap_2pi(a.heading) - predicted);
    points_.push_back({s.t_ns, a.heading + step, s.rate_rad_s, segment_, ""});
  }
  // Bounded memory: forget what is older than the history window.
  const std::int64_t horizon = s.t_ns - s_to_ns(config_.history_s);
  while (points_.size() > 2 && points_[1].t_ns < horizon) {
    forgotten_before_ns_ = points_[1].t_ns;
    points_.pop_front();
  }
  return AddResult::Accepted;
}

HeadingTrack::Query HeadingTrack::at(std::int64_t t_ns, double extrapolate_s) const {
  Query q;
  auto unresolvable = [&](const char* reason) {
    q.status = Query::Status::Unresolvable;
    q.reason = reason;
    return q;
  };
  if (!points_.empty() && t_ns < points_.front().t_ns) {
    return unresolvable(forgotten_before_ns_ > 0 ? "laser_late" : "rate_before_start");
  }
  if (points_.empty() || t_ns > points_.back().t_ns) {
    // After the newest usable point. If ticks since then broke the track, instants up to the
    // newest tick have no heading; later ones must wait for the next usable tick.
    if (broken_) {
      if (have_any_ && t_ns <= last_any_ns_) return unresolvable(break_reason_);
      q.status = Query::Status::Wait;
      return q;
    }
    const Point& last = points_.back();
    if (extrapolate_s > 0.0 && ns_to_s(t_ns - last.t_ns) <= extrapolate_s) {
      q.status = Query::Status::Ok;
      q.heading_rad = last.heading + last.rate * ns_to_s(t_ns - last.t_ns);
      q.rate_rad_s = last.rate;
      q.segment = last.segment;
      return q;
    }
    q.status = Query::Status::Wait;
    return q;
  }
  // Bracket: the first point at or after t_ns, and the one before it.
  auto it = std::lower_bound(points_.begin(), points_.end(), t_ns,
                             [](const Point& p, std::int64_t t) { return p.t_ns < t; });
  const Point& b = *it;
  if (b.t_ns == t_ns) {
    q.status = Query::Status::Ok;
    q.heading_rad = b.heading;
    q.rate_rad_s = b.rate;
    q.segment = b.segment;
    return q;
  }
  const Point& a = *(it - 1);
  if (a.segment != b.segment) {
    q.status = Query::Status::Unresolvable;
    q.reason = b.start_reason;
    return q;
  }
  const double h = ns_to_s(b.t_ns - a.t_ns);
  const double s = ns_to_s(t_ns - a.t_ns) / h;
  const double s2 = s * s, s3 = s2 * s;
  q.status = Query::Status::Ok;
  q.heading_rad = (2 * s3 - 3 * s2 + 1) * a.heading + (s3 - 2 * s2 + s) * h * a.rate + (-2 * s3 + 3 * s2) * b.heading +
                  (s3 - s2) * h * b.rate;
  q.rate_rad_s = a.rate + s * (b.rate - a.rate);
  q.segment = a.segment;
  return q;
}

void HeadingTrack::forget_before(std::int64_t t_ns) {
  while (points_.size() > 2 && points_[1].t_ns <= t_ns) {
    forgotten_before_ns_ = points_[1].t_ns;
    points_.pop_front();
  }
}

}  // namespace flydar::scan
