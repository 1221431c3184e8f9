#pragma once
// Cuts a time-ordered stream of laser samples with known beam heading into revolutions at
// magnetic north: a revolution opens when the unwrapped beam heading crosses a multiple of 2 pi
// and closes at the next multiple in the same direction (heading increasing for the usual
// clockwise spin, decreasing for a reversed one). The crossing instant is interpolated linearly
// between the two samples around it (62.5 us apart at 16 kHz).
//
// A revolution is dropped, with a counted reason, when the heading reverses inside it
// ("direction_change"), when the heading becomes unknown ("rate_*": from the heading track), when
// the laser stream has a hole ("laser_gap") or when it lasts too long ("too_slow"). Samples before
// the first crossing, or between a drop and the next crossing, belong to no revolution
// ("partial_revolution").
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace flydar::scan {

struct HeadedSample {
  std::int64_t t_ns = 0;
  double heading_rad = 0.0;  // beam compass heading, unwrapped within `segment`
  double rate_rad_s = 0.0;
  std::uint64_t segment = 0;
  float range_m = 0.0f;
  std::uint8_t quality = 0;
};

struct Revolution {
  std::int64_t cut_ns = 0;      // opening north crossing
  std::int64_t end_cut_ns = 0;  // closing north crossing
  double cut_heading_rad = 0.0; // the multiple of 2 pi crossed at cut_ns
  int direction = 1;
  std::uint32_t number = 0;     // crossings seen when it opened
  std::vector<HeadedSample> samples;
};

struct CutterConfig {
  double max_duration_s = 0.5;   // 1 / min_rate_hz
  double max_laser_gap_s = 0.02;
};

class RevolutionCutter {
 public:
  explicit RevolutionCutter(const CutterConfig& config = {});

  // A sample with a known heading.
  void add(const HeadedSample& s);
  // A sample whose heading is unknown (`reason` says why): the open revolution is dropped.
  void unknown(std::int64_t t_ns, const std::string& reason);
  // End of input: the open revolution is dropped as "end_of_input".
  void finish();

  std::vector<Revolution> take_completed();
  std::uint32_t crossings() const { return crossings_; }
  const std::map<std::string, std::uint64_t>& dropped_revolutions() const { return dropped_revolutions_; }
  const std::map<std::string, std::uint64_t>& dropped_samples() const { return dropped_samples_; }

 private:
  void drop(const std::string& reason);
  void open(std::int64_t cut_ns, double cut_heading, int direction);

  CutterConfig config_;
  std::optional<HeadedSample> previous_;
  std::optional<Revolution> current_;
  std::vector<Revolution> completed_;
  std::uint32_t crossings_ = 0;
  std::map<std::string, std::uint64_t> dropped_revolutions_;
  std::map<std::string, std::uint64_t> dropped_samples_;
};

}  // namespace flydar::scan
