#include "flydar/ground/link_stats.hpp"

#include <algorithm>

#include "flydar/common/health.hpp"
#include "flydar/common/time.hpp"

namespace flydar::ground {

double SeqCounts::loss_ratio() const {
  const double total = static_cast<double>(received + lost);
  return total > 0 ? static_cast<double>(lost) / total : 0.0;
}

void SeqTracker::on_seq(std::uint32_t seq) {
  ++counts_.received;
  if (!newest_) {
    newest_ = seq;
    return;
  }
  // Signed distance on the 32-bit circle, so wrap-around at 2^32 is a step of +1.
  const auto step = static_cast<std::int32_t>(seq - *newest_);
  if (step > 0) {
    counts_.lost += static_cast<std::uint32_t>(step) - 1u;
    newest_ = seq;
  } else if (step >= -static_cast<std::int64_t>(reorder_window_)) {
    ++counts_.late;  // includes duplicates (step 0)
    if (step < 0 && counts_.lost > 0) --counts_.lost;
  } else {
    ++counts_.resets;
    newest_ = seq;
  }
}

void TopicMonitor::on_sample(std::int64_t arrival_ns, std::int64_t stamp_ns, std::optional<std::uint32_t> seq) {
  ++received_;
  if (seq) {
    has_seq_ = true;
    seq_.on_seq(*seq);
  }
  last_arrival_ns_ = arrival_ns;
  arrivals_.push_back(arrival_ns);
  const std::int64_t window_ns = s_to_ns(config_.rate_window_s);
  while (!arrivals_.empty() && arrivals_.front() < arrival_ns - window_ns) arrivals_.pop_front();
  const double latency_ms = static_cast<double>(arrival_ns - stamp_ns) / 1e6;
  if (latency_ms < 0) ++negative_;
  latency_ms_.push_back(latency_ms);
  while (latency_ms_.size() > config_.latency_window) latency_ms_.pop_front();
}

TopicSummary TopicMonitor::summary(std::int64_t now_ns) const {
  TopicSummary s;
  s.received = received_;
  s.has_seq = has_seq_;
  s.seq = seq_.counts();
  s.negative_latency = negative_;
  if (received_ == 0) return s;
  s.age_s = ns_to_s(now_ns - last_arrival_ns_);
  // Rate from the arrivals within the window ending now: (n - 1) intervals over their span; once
  // the stream falls silent for longer than its mean interval, the silence counts too, so the rate
  // decays to 0 as the window empties.
  const std::int64_t window_ns = s_to_ns(config_.rate_window_s);
  const auto first = std::find_if(arrivals_.begin(), arrivals_.end(), [&](std::int64_t t) { return t > now_ns - window_ns; });
  const auto n = std::distance(first, arrivals_.end());
  if (n >= 2) {
    const double intervals = static_cast<double>(n - 1);
    const double span_s = ns_to_s(arrivals_.back() - *first);
    const double silent_s = ns_to_s(now_ns - arrivals_.back());
    if (span_s > 0) s.rate_hz = intervals / (silent_s > span_s / intervals ? span_s + silent_s : span_s);
  }
  std::vector<double> lat(latency_ms_.begin(), latency_ms_.end());
  s.latency_max_ms = lat.empty() ? 0.0 : *std::max_element(lat.begin(), lat.end());
  s.latency_p99_ms = percentile(lat, 0.99);
  s.latency_p50_ms = percentile(lat, 0.50);
  return s;
}

}  // namespace flydar::ground
