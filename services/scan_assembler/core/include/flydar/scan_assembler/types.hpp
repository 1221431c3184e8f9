#pragma once
// Inputs and outputs of the scan assembler core (no DDS; the node converts messages).
//
// Angles (idl/Rate.idl, idl/Scan.idl, common/frames.hpp): compass heading psi = body +x from
// magnetic north, clockwise seen from above (FRD z); rate = d psi / dt. Scan angles alpha are ENU
// (x magnetic east, y magnetic north), CCW from east: a beam at compass heading psi points at
// alpha = pi/2 - psi.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace flydar::scan {

enum class RateState : std::uint8_t { Initialising, Tracking, Lost };

// One rate-estimator tick (flydar/rate).
struct RateSample {
  std::int64_t t_ns = 0;       // tick instant, host clock
  std::uint32_t seq = 0;       // +1 per tick; a step back means the estimator restarted
  RateState state = RateState::Tracking;
  double rate_rad_s = 0.0;     // d psi / dt
  double heading_rad = 0.0;    // compass heading of body +x, [0, 2 pi)
  bool heading_valid = true;
};

// A block of laser samples (flydar/laser): sample i at first_ns + i * sample_period_s
// (+ time_offsets_s[i] when given). Spans point into the caller's storage for the call only.
struct LaserBlock {
  std::int64_t first_ns = 0;
  std::uint64_t first_index = 0;
  double sample_period_s = 0.0;
  std::span<const float> ranges_m;        // 0 = no return
  std::span<const std::uint8_t> quality;  // 0 = no return
  std::span<const float> time_offsets_s;  // empty or one per sample
};

enum class AngleMode : std::uint8_t {
  PerSample,  // each point: the heading interpolated at its own instant (default)
  Paper,      // points spread evenly with the revolution's mean rate (Tan et al. 2020, eqs. 20-21)
};
const char* angle_mode_name(AngleMode mode);

// One revolution, cut at magnetic north (the beam's heading crossing zero).
struct Scan {
  std::int64_t start_ns = 0;          // first sample of the revolution
  std::int64_t end_ns = 0;            // last sample
  std::int64_t cut_ns = 0;            // north crossing that opened the revolution
  std::int64_t end_cut_ns = 0;        // north crossing that closed it
  std::uint32_t revolution = 0;       // north crossings seen since the assembler started (at cut_ns)
  int direction = 1;                  // +1 heading increasing (clockwise from above), -1 reversed spin
  AngleMode angle_mode = AngleMode::PerSample;
  std::vector<float> angles_rad;      // ENU, CCW from magnetic east, (-pi, pi], about the spin axis
  std::vector<float> ranges_m;        // from the spin axis; 0 = no return (or outside the range limits)
  std::vector<float> time_offsets_s;  // since start_ns
  std::vector<std::uint8_t> quality;  // 0 = no return
  double mean_rate_rad_s = 0.0;       // mean of the rate over the revolution (signed)
  double angular_resolution_rad = 0.0;  // 2 pi / number of points (paper eq. 21)
  float range_min_m = 0.0f;
  float range_max_m = 0.0f;
  std::size_t size() const { return ranges_m.size(); }
};

}  // namespace flydar::scan
