#include "flydar/laser_gateway/sample_stamper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace flydar::laser {
namespace {
// 0 means "as the device says"; without an answer the A3's 16 kHz is assumed.
double period_ns_of(double rate_hz) { return 1e9 / (rate_hz > 0.0 ? rate_hz : 16000.0); }
}  // namespace

SampleStamper::SampleStamper(const StamperConfig& config)
    : config_(config), period_ns_(period_ns_of(config.sample_rate_hz)) {}

std::int64_t SampleStamper::device_ns(std::uint64_t index) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(index) * period_ns_));
}

double SampleStamper::min_latency_ns() const {
  if (config_.min_latency_s >= 0) return config_.min_latency_s * 1e9;
  // The frame's bytes take this long on the line after its last sample; an ultra capsule can only
  // be encoded once the next capsule's first sample exists (its last prediction refers to it).
  double ns = static_cast<double>(frame_size(format_) * 10) * 1e9 / static_cast<double>(config_.baud);
  if (format_ == FrameFormat::CapsuleUltra) ns += period_ns_;
  return ns;
}

std::uint64_t SampleStamper::corrected(std::uint64_t parser_index) const {
  return parser_index + (parser_index >= offset_slot_ ? offset_ : previous_offset_);
}

void SampleStamper::finish_stream() {
  resolve_hold();
  if (window_) mapper_.update(window_->device_ns, window_->arrival_ns);
  window_.reset();
  close_open();
  stamp_closed();
  for (const LaserBatch& b : closed_) stats_.unstamped_dropped += b.ranges_m.size();
  closed_.clear();
}

void SampleStamper::begin_stream(std::uint64_t stream, FrameFormat format) {
  finish_stream();
  stream_ = stream;
  format_ = format;
  period_ns_ = period_ns_of(config_.sample_rate_hz);
  ++stats_.streams;
  ClockMapper::Config c;
  c.bucket_s = config_.clock_bucket_s;
  c.window_buckets = config_.clock_window_buckets;
  c.min_latency_s = min_latency_ns() * 1e-9;
  stats_.clock_resets += mapper_.stats().resets;
  mapper_ = ClockMapper(c);
  next_index_ = 0;
  offset_ = previous_offset_ = 0;
  offset_slot_ = 0;
}

void SampleStamper::gap(const StreamGap& g) {
  if (!stream_ || g.stream != *stream_) return;
  resolve_hold();
  if (format_ == FrameFormat::Standard || config_.gap_check_frames == 0) return;  // one node: 62 us, not worth holding
  hold_ = Hold{g, {}, {}};
}

void SampleStamper::add(const IndexedSample& s) {
  if (hold_ && s.index >= hold_->gap.slot) {
    hold_->samples.push_back(s);
    return;
  }
  append(corrected(s.index), s.sample);
}

void SampleStamper::append(std::uint64_t index, const Sample& sample) {
  if (!open_.ranges_m.empty() && index != next_index_) {
    ++stats_.gaps;
    close_open();
  }
  if (open_.ranges_m.empty()) open_.first_index = index;
  open_.ranges_m.push_back(sample.range_m);
  open_.quality.push_back(sample.range_m > 0.0f ? sample.quality : std::uint8_t{0});
  next_index_ = index + 1;
  ++stats_.samples;
  if (open_.ranges_m.size() >= config_.batch_samples) close_open();
}

void SampleStamper::feed_mapper(const Pair& p) {
  if (!mapper_.initialised()) {
    mapper_.update(p.device_ns, p.arrival_ns);
    window_start_ns_ = p.device_ns;
    return;
  }
  if (window_ && p.device_ns - window_start_ns_ >= s_to_ns(config_.prefilter_s)) {
    mapper_.update(window_->device_ns, window_->arrival_ns);
    window_.reset();
    window_start_ns_ = p.device_ns;
  }
  if (!window_ || p.arrival_ns - p.device_ns < window_->arrival_ns - window_->device_ns) window_ = p;
}

void SampleStamper::resolve_hold() {
  if (!hold_) return;
  Hold h = std::move(*hold_);
  hold_.reset();
  const std::size_t spf = samples_per_frame(format_);
  std::int64_t extra = 0;
  if (mapper_.initialised() && !h.pairs.empty()) {
    const double frame_ns = static_cast<double>(spf) * period_ns_;
    const double min_latency_ns = this->min_latency_ns();
    double residual = std::numeric_limits<double>::max();
    for (const Pair& p : h.pairs) {
      residual = std::min(residual, static_cast<double>(p.arrival_ns - mapper_.map(p.device_ns)) - min_latency_ns);
    }
    extra = static_cast<std::int64_t>(std::floor((residual + frame_ns / 4.0) / frame_ns));
    extra = std::max(extra, -static_cast<std::int64_t>(h.gap.lost_frames));
  }
  if (extra != 0) ++stats_.gap_corrections;
  previous_offset_ = offset_;
  offset_slot_ = h.gap.slot;
  offset_ = static_cast<std::uint64_t>(static_cast<std::int64_t>(offset_) + extra * static_cast<std::int64_t>(spf));
  const std::int64_t shift_ns = device_ns(offset_) - device_ns(previous_offset_);
  for (const Pair& p : h.pairs) feed_mapper({p.device_ns + shift_ns, p.arrival_ns});
  for (const IndexedSample& s : h.samples) append(corrected(s.index), s.sample);
}

void SampleStamper::close_open() {
  if (open_.ranges_m.empty()) return;
  closed_.push_back(std::move(open_));
  open_ = LaserBatch{};
  open_arrival_ns_.reset();
}

void SampleStamper::stamp_closed() {
  if (!mapper_.initialised()) return;
  const double period_s = period_ns_ * 1e-9 * (1.0 + mapper_.stats().drift_ppm * 1e-6);
  while (!closed_.empty()) {
    LaserBatch b = std::move(closed_.front());
    closed_.pop_front();
    b.first_ns = mapper_.map(device_ns(b.first_index));
    b.sample_period_s = period_s;
    b.seq = seq_++;
    ++stats_.batches;
    ready_.push_back(std::move(b));
  }
}

void SampleStamper::acquired(std::uint64_t acquired, std::int64_t arrival_ns) {
  if (!stream_) return;
  if (acquired > 0) {
    const std::uint64_t last = acquired - 1;
    if (hold_ && last >= hold_->gap.slot) {
      hold_->pairs.push_back({device_ns(last + offset_), arrival_ns});
      if (hold_->pairs.size() >= config_.gap_check_frames) resolve_hold();
    } else {
      feed_mapper({device_ns(corrected(last)), arrival_ns});
    }
  }
  if (!open_.ranges_m.empty() && !open_arrival_ns_) open_arrival_ns_ = arrival_ns;
  stats_.drift_ppm = mapper_.stats().drift_ppm;
  stamp_closed();
}

void SampleStamper::poll(std::int64_t now_ns) {
  if (open_arrival_ns_ && now_ns - *open_arrival_ns_ >= s_to_ns(config_.max_batch_delay_s)) close_open();
  stamp_closed();
}

void SampleStamper::flush() {
  resolve_hold();
  close_open();
  stamp_closed();
}

std::vector<LaserBatch> SampleStamper::take_batches() { return std::exchange(ready_, {}); }

std::optional<std::int64_t> SampleStamper::time_of(std::uint64_t index) const {
  if (!mapper_.initialised()) return std::nullopt;
  return mapper_.map(device_ns(index));
}

}  // namespace flydar::laser
