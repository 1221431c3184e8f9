#pragma once
// The airframe's heading as a continuous function of time, from the rate estimator's ticks.
//
// Each tick gives a wrapped heading psi_k in [0, 2 pi) and a rate w_k. Consecutive ticks are
// unwrapped with the rate: the step is the one closest to the rate's prediction,
//     d = D + wrap_pi(psi_b - psi_a - D),  D = (w_a + w_b) / 2 * (t_b - t_a),
// which stays right through the wrap at north and across gaps longer than half a revolution, as
// long as the rate is right. Between ticks the heading is the cubic Hermite interpolant of the
// unwrapped headings with the rates as slopes (C1: no kink at a tick, exact for constant rate and
// for constant angular acceleration up to the tick spacing squared); the rate is interpolated
// linearly.
//
// The track is cut into segments; interpolation never crosses a segment boundary. A new segment
// starts after a gap longer than max_gap_s, after a tick that is not usable (not tracking, no
// heading) and when the estimator restarted (its sequence number stepped back).
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "flydar/scan_assembler/types.hpp"

namespace flydar::scan {

struct TrackConfig {
  double max_gap_s = 0.05;
  double history_s = 2.0;         // points older than the newest minus this are forgotten
  bool require_tracking = true;
};

class HeadingTrack {
 public:
  explicit HeadingTrack(const TrackConfig& config = {});

  enum class AddResult { Accepted, NotUsable, Rejected };
  // Appends a tick. Rejected (counted by the caller with rejection()): time not after the previous
  // tick, or non-finite values. NotUsable: kept as a break in the track.
  AddResult add(const RateSample& sample);
  // Why the last add() was rejected or broke the track ("" if neither).
  const std::string& last_reason() const { return last_reason_; }

  struct Query {
    enum class Status { Ok, Wait, Unresolvable };
    Status status = Status::Wait;
    double heading_rad = 0.0;   // unwrapped within its segment
    double rate_rad_s = 0.0;
    std::uint64_t segment = 0;
    const char* reason = "";    // for Unresolvable
  };
  // Heading at t_ns. Wait: no tick at or after t_ns yet. With extrapolate_s > 0, an instant after
  // the newest tick (and no break since) within extrapolate_s is extrapolated at the newest rate.
  Query at(std::int64_t t_ns, double extrapolate_s = 0.0) const;

  // Forgets points before t_ns (keeping the one bracketing it).
  void forget_before(std::int64_t t_ns);
  // Newest tick of any kind (usable or not); nullopt before the first.
  std::optional<std::int64_t> newest_ns() const { return have_any_ ? std::optional(last_any_ns_) : std::nullopt; }
  std::size_t size() const { return points_.size(); }

 private:
  struct Point {
    std::int64_t t_ns;
    double heading;   // unwrapped
    double rate;
    std::uint64_t segment;
    const char* start_reason;  // why this point starts a segment ("" if it continues one)
  };
  TrackConfig config_;
  std::deque<Point> points_;
  std::uint64_t segment_ = 0;
  bool broken_ = true;            // the next usable tick starts a new segment
  const char* break_reason_ = "rate_before_start";
  bool have_any_ = false;
  std::int64_t last_any_ns_ = 0;
  std::uint32_t last_seq_ = 0;
  std::string last_reason_;
  std::int64_t forgotten_before_ns_ = 0;
};

}  // namespace flydar::scan
