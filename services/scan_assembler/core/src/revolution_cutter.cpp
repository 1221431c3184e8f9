#include "flydar/scan_assembler/revolution_cutter.hpp"

#include <cmath>
#include <utility>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::scan {

RevolutionCutter::RevolutionCutter(const CutterConfig& config) : config_(config) {}

void RevolutionCutter::drop(const std::string& reason) {
  if (!current_) return;
  ++dropped_revolutions_[reason];
  dropped_samples_[reason] += current_->samples.size();
  current_.reset();
}

void RevolutionCutter::open(std::int64_t cut_ns, double cut_heading, int direction) {
  current_ = Revolution{};
  current_->cut_ns = cut_ns;
  current_->cut_heading_rad = cut_heading;
  current_->direction = direction;
  current_->number = crossings_;
  current_->samples.reserve(4096);
}

void RevolutionCutter::add(const HeadedSample& s) {
  if (previous_ && ns_to_s(s.t_ns - previous_->t_ns) > config_.max_laser_gap_s) {
    // A hole in the laser stream: the open revolution is incomplete, and so is one opening inside
    // the hole; start over at the next crossing.
    drop("laser_gap");
    previous_ = s;
    ++dropped_samples_["partial_revolution"];
    return;
  }
  if (previous_ && previous_->segment == s.segment) {
    const double k_prev = std::floor(previous_->heading_rad / kTwoPi);
    const double k_now = std::floor(s.heading_rad / kTwoPi);
    if (k_now != k_prev) {
      ++crossings_;
      const int direction = k_now > k_prev ? 1 : -1;
      const double crossed = (direction > 0 ? k_now : k_prev) * kTwoPi;
      const double f = (crossed - previous_->heading_rad) / (s.heading_rad - previous_->heading_rad);
      const std::int64_t cut_ns = previous_->t_ns + static_cast<std::int64_t>(
                                                        std::llround(f * static_cast<double>(s.t_ns - previous_->t_ns)));
      if (current_ && current_->direction == direction &&
          std::abs(crossed - (current_->cut_heading_rad + direction * kTwoPi)) < 1e-6) {
        current_->end_cut_ns = cut_ns;
        completed_.push_back(std::move(*current_));
        current_.reset();
      } else {
        drop("direction_change");
      }
      open(cut_ns, crossed, direction);
    }
  } else if (previous_) {
    drop("rate_gap");  // a new heading segment without a reported unknown sample in between
  }
  previous_ = s;
  if (!current_) {
    ++dropped_samples_["partial_revolution"];
    return;
  }
  if (ns_to_s(s.t_ns - current_->cut_ns) > config_.max_duration_s) {
    drop("too_slow");
    ++dropped_samples_["partial_revolution"];
    return;
  }
  current_->samples.push_back(s);
}

void RevolutionCutter::unknown(std::int64_t, const std::string& reason) {
  drop(reason);
  previous_.reset();
  ++dropped_samples_[reason];
}

void RevolutionCutter::finish() {
  drop("end_of_input");
  previous_.reset();
}

std::vector<Revolution> RevolutionCutter::take_completed() { return std::exchange(completed_, {}); }

}  // namespace flydar::scan
