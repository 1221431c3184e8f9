#pragma once
// Link statistics of one topic as seen by the ground station: arrival rate, loss from gaps in the
// samples' own sequence numbers, and latency from the sample's measurement stamp to its arrival.
//
// Loss: each publisher numbers its samples +1 (the contract's `seq` fields). After the first sample
// (a late joiner starts anywhere), a jump from s to s + 1 + k counts k lost. A sample older than
// the newest within `reorder_window` is late (reordered by the transport): it is counted as late and
// takes one back from the lost count. A larger step backwards means the publisher restarted: the
// tracking starts over and a reset is counted. Best-effort links show real loss; reliable ones
// should show none (a KEEP_LAST writer overwriting unread samples shows as loss too, rightly).
//
// Latency: arrival - stamp over the last `latency_window` samples. Across hosts it is only as good
// as the clock synchronisation between them; negative values (a clock ahead of ours) are counted.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace flydar::ground {

struct LinkConfig {
  double rate_window_s = 2.0;          // arrival rate over this window
  std::size_t latency_window = 512;    // latency percentiles over the last N samples
  std::uint32_t reorder_window = 64;   // a step back of at most this many seq numbers is a late sample
};

struct SeqCounts {
  std::uint64_t received = 0;
  std::uint64_t lost = 0;       // missing from the sequence (net of late arrivals)
  std::uint64_t late = 0;       // arrived after a newer sample (reordered or duplicated)
  std::uint64_t resets = 0;     // publisher restarts detected
  // lost / (received + lost); 0 with nothing received.
  double loss_ratio() const;
};

class SeqTracker {
 public:
  explicit SeqTracker(std::uint32_t reorder_window = 64) : reorder_window_(reorder_window) {}
  void on_seq(std::uint32_t seq);
  const SeqCounts& counts() const { return counts_; }

 private:
  std::uint32_t reorder_window_;
  std::optional<std::uint32_t> newest_;
  SeqCounts counts_;
};

struct TopicSummary {
  std::uint64_t received = 0;
  bool has_seq = false;           // the topic has a sequence field (loss is known)
  SeqCounts seq;
  double rate_hz = 0.0;           // arrivals per second over the rate window (0 if none lately)
  double age_s = -1.0;            // since the last arrival; -1 if nothing arrived yet
  double latency_p50_ms = 0.0;
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  std::uint64_t negative_latency = 0;  // arrivals stamped after they arrived (clock offset)
};

class TopicMonitor {
 public:
  explicit TopicMonitor(const LinkConfig& config = {}) : config_(config), seq_(config.reorder_window) {}
  void on_sample(std::int64_t arrival_ns, std::int64_t stamp_ns, std::optional<std::uint32_t> seq);
  TopicSummary summary(std::int64_t now_ns) const;

 private:
  LinkConfig config_;
  SeqTracker seq_;
  bool has_seq_ = false;
  std::uint64_t received_ = 0;
  std::uint64_t negative_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  std::deque<std::int64_t> arrivals_;   // within the rate window
  std::deque<double> latency_ms_;       // the last latency_window values
};

}  // namespace flydar::ground
