#pragma once
// Sample times from the sample index, and batching into RangeBatch-shaped blocks.
//
// A laser sample's instant is its device time, index / sample_rate_hz, mapped to the host clock by
// flydar::ClockMapper (common/time.hpp) from (device time of the newest received sample, arrival
// time of the bytes that completed it) pairs: the lower envelope of those pairs rejects transport
// jitter and USB buffering, and the fit follows the device clock's drift. Arrival stamps are never
// used as sample times. Pairs are pre-filtered to the least-delayed one per `prefilter_s` (one
// mapper window by default), so the mapper's fit only ever sees whole-window minima: a window that
// has so far seen only delayed arrivals (a loaded host) cannot tilt the fit. The newest sample of a frame can only be
// complete once the whole frame has been sent, so one frame's transmission time at the baud rate
// (plus one sample for ultra capsules, which wait for the next capsule's first sample) is
// subtracted from arrivals (min_latency_s < 0 selects exactly that).
//
// Lost frames: after discarded bytes the parser guesses how many frames were lost (bytes / frame
// size, rounded), which is wrong by one when bytes were dropped rather than corrupted. For capsule
// streams (6 ms per ultra capsule) the guess is checked against time: the samples after the gap
// are held until `gap_check_frames` frames arrived, and the lost count is the one that puts the
// least-delayed of those arrivals back on the mapping (residual within [-T/4, 3T/4) of a frame T).
//
// Batches hold consecutive indexes of one stream: an index gap or a new stream starts a new batch.
// A batch is closed when full or when its first sample waited max_batch_delay_s, and stamped once
// the mapping has seen the data that completed it.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "flydar/common/time.hpp"
#include "flydar/laser_gateway/frames.hpp"
#include "flydar/laser_gateway/response_parser.hpp"

namespace flydar::laser {

struct StamperConfig {
  double sample_rate_hz = 16000.0;   // device sample rate (RPLIDAR A3 ultra modes: 16 kHz)
  std::size_t batch_samples = 400;   // samples per batch (25 ms at 16 kHz)
  double max_batch_delay_s = 0.05;   // a partial batch is published after waiting this long
  double min_latency_s = -1.0;       // known minimum arrival delay, s; < 0: one frame's transmission time (+1 sample, ultra)
  std::uint32_t baud = 256000;       // for the automatic min_latency_s (10 bits per byte)
  double clock_bucket_s = 0.5;       // ClockMapper lower-envelope window, s
  int clock_window_buckets = 40;     // ClockMapper windows kept for the drift fit
  double prefilter_s = 0.5;          // one (least-delayed) pair per this much device time goes to the mapper
  std::size_t gap_check_frames = 8;  // frames after a gap used to check the lost-frame count
};

struct LaserBatch {
  std::int64_t first_ns = 0;         // host time of sample 0
  std::uint64_t first_index = 0;     // device index of sample 0 (counts from the stream start)
  std::uint32_t seq = 0;             // +1 per batch
  double sample_period_s = 0.0;      // host-clock spacing of samples (nominal period x drift)
  std::vector<float> ranges_m;       // 0 = no return
  std::vector<std::uint8_t> quality; // 0 = no return
};

struct StamperStats {
  std::uint64_t samples = 0;
  std::uint64_t batches = 0;
  std::uint64_t gaps = 0;              // index jumps inside a stream (lost frames)
  std::uint64_t gap_corrections = 0;   // gaps whose lost-frame count the timing check changed
  std::uint64_t streams = 0;
  std::uint64_t unstamped_dropped = 0; // samples of a stream that ended before any timing was known
  std::uint64_t clock_resets = 0;      // device-time discontinuities seen by the clock mapper
  double drift_ppm = 0.0;
};

class SampleStamper {
 public:
  explicit SampleStamper(const StamperConfig& config = {});

  // Stream `stream` of `format` begins (indexes restart at 0): the open batch of the previous
  // stream is closed and stamped, the clock mapping restarts.
  void begin_stream(std::uint64_t stream, FrameFormat format);
  std::optional<std::uint64_t> stream() const { return stream_; }
  // Changes the nominal sample rate (takes effect with the next begin_stream()).
  void set_sample_rate_hz(double hz) { config_.sample_rate_hz = hz; }
  // The parser found a frame after discarded bytes (call before adding that frame's samples).
  void gap(const StreamGap& gap);
  // Appends one sample of the current stream (parser indexes, increasing).
  void add(const IndexedSample& sample);
  // Parser slots 0 .. acquired-1 of the current stream had arrived by arrival_ns: updates the clock
  // mapping and stamps closed batches.
  void acquired(std::uint64_t acquired, std::int64_t arrival_ns);
  // Closes a partial batch older than max_batch_delay_s.
  void poll(std::int64_t now_ns);
  // Closes and stamps everything (end of input).
  void flush();

  std::vector<LaserBatch> take_batches();
  // Host time of a (corrected) device index of the current stream (requires one acquired() call).
  std::optional<std::int64_t> time_of(std::uint64_t index) const;
  const StamperStats& stats() const { return stats_; }
  double sample_period_s() const { return period_ns_ * 1e-9; }

 private:
  struct Pair {
    std::int64_t device_ns;
    std::int64_t arrival_ns;
  };
  struct Hold {
    StreamGap gap;
    std::vector<Pair> pairs;  // device times with the offset before the gap
    std::vector<IndexedSample> samples;
  };
  std::int64_t device_ns(std::uint64_t index) const;
  double min_latency_ns() const;
  std::uint64_t corrected(std::uint64_t parser_index) const;
  void append(std::uint64_t index, const Sample& sample);
  void feed_mapper(const Pair& p);
  void resolve_hold();
  void close_open();
  void stamp_closed();
  void finish_stream();

  StamperConfig config_;
  double period_ns_;
  std::optional<std::uint64_t> stream_;
  FrameFormat format_ = FrameFormat::CapsuleUltra;
  ClockMapper mapper_;
  std::optional<Pair> window_;          // least-delayed pair of the open pre-filter window
  std::int64_t window_start_ns_ = 0;
  std::uint64_t offset_ = 0;            // added to parser indexes at and after offset_slot_
  std::uint64_t offset_slot_ = 0;
  std::uint64_t previous_offset_ = 0;   // for parser indexes before offset_slot_
  std::optional<Hold> hold_;
  LaserBatch open_;
  std::optional<std::int64_t> open_arrival_ns_;
  std::uint64_t next_index_ = 0;
  std::deque<LaserBatch> closed_;       // waiting for a stamp
  std::vector<LaserBatch> ready_;
  std::uint32_t seq_ = 0;
  StamperStats stats_;
};

}  // namespace flydar::laser
