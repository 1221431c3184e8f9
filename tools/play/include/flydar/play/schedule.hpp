#pragma once
// Playback timing (no DDS, no clock): which part of a recording to play, when each message is
// due on the wall clock, and when to let reliable readers catch up.
//
// A message logged at t is due at wall_start + (t - first) / rate, where `first` is the log time
// the playback starts from (the file's first message plus --start). With --fast nothing waits for
// the clock; the pacer makes the player wait for every matched reliable reader to acknowledge
// before the writer's bounded history could overwrite a sample not yet delivered.
#include <cstdint>

namespace flydar::play {

struct PlayWindow {
  std::uint64_t start_log_ns = 0;  // inclusive
  std::uint64_t end_log_ns = 0;    // inclusive
};

// start_s / end_s: offsets from the file's first message, s; end_s < 0 means the end of the file.
// Throws std::invalid_argument for a negative start or end before start.
PlayWindow play_window(std::uint64_t file_start_ns, std::uint64_t file_end_ns, double start_s, double end_s);

class Schedule {
 public:
  // rate > 0 (2 = twice as fast). Throws std::invalid_argument otherwise.
  Schedule(std::uint64_t first_log_ns, std::int64_t wall_start_ns, double rate);
  std::int64_t due_ns(std::uint64_t log_ns) const;

 private:
  std::uint64_t first_;
  std::int64_t wall_start_;
  double rate_;
};

// Counts writes on one topic; says when to wait for acknowledgments (every half history depth).
class AckPacer {
 public:
  explicit AckPacer(int history_depth) : every_(history_depth > 2 ? history_depth / 2 : 1) {}
  // True when the caller should now wait for acknowledgments (the count restarts).
  bool wrote() {
    if (++since_ < every_) return false;
    since_ = 0;
    return true;
  }
  int every() const { return every_; }

 private:
  int every_;
  int since_ = 0;
};

}  // namespace flydar::play
