#pragma once
// When was the magnetometer sample measured? PX4 gives it no timestamp: the IMU message only says
// (fields_updated bits 6-8) that a new reading arrived since the previous message, so it was
// measured at some instant in (t_prev, t]. At 10 Hz spin and a 4 ms IMU period that is up to 14
// degrees of heading: this uncertainty must be modelled, not ignored.
//
// The magnetometer samples on its own clock: its instants form a regular grid d + (i - i0) T,
// T close to 1 / mag rate but off by the sensor's clock error. Every fresh flag says one grid
// instant lies in (t_prev - jitter, t + jitter]: two linear constraints on (T, d). The estimator keeps the exact
// feasible set of (T, d) (a convex polygon, clipped by each new pair of half-planes, as in
// set-membership estimation), and reports for the newest sample the range of instants the
// polygon allows: the centre as the estimate, variance range^2 / 12. Over time the constraints
// from different phases of the two clocks pin the grid to a fraction of the IMU period; with
// exactly commensurate rates an ambiguity of gcd(IMU period, mag period) remains, and is reported.
// Falls back to the plain interval (age = half of it, variance = length^2 / 12) until the grid is
// numbered (min_events), when the constraints become inconsistent (jitter beyond the model, a
// clock step: restarted and counted), and when the magnetometer is as fast as the IMU (every
// message fresh: the grid cannot be numbered).
// Cf. set-membership clock-skew estimation in network time synchronisation: Moon, Skelly,
// Towsley, "Estimation and removal of clock skew from network delay measurements", INFOCOM 1999.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace flydar::rate {

struct MagTimingConfig {
  int min_events = 24;          // events numbered by their mean spacing before the polygon starts
  double period_span = 0.02;    // initial period range: guess * (1 +- period_span)
  double dense_fraction = 0.9;  // fresh in more than this fraction of messages: dense (fallback)
  double max_history_s = 600;   // restart the polygon after this long (slow clock drift)
  double jitter_s = 150e-6;     // the sensor's instants may stray this far from the grid (scheduling)
};

class MagTiming {
 public:
  struct Estimate {
    double age_s = 0;     // t - measurement instant, >= 0
    double var_s2 = 0;
    bool from_grid = false;
    double range_s = 0;   // width of the feasible range of the instant (grid), or the interval
    double shift_s = 0;   // how far the grid estimate moved since the previous event
  };
  explicit MagTiming(const MagTimingConfig& config = {});
  // Every accepted IMU sample in time order (t in s from any origin; keep it small for precision).
  Estimate update(double t_s, bool mag_fresh);
  void reset();
  std::uint64_t restarts() const { return restarts_; }
  double period_s() const;
  bool locked() const { return nv_ > 0; }
  // Incremented whenever the grid estimate starts or restarts (its centre may jump).
  std::uint64_t generation() const { return generation_; }
  double jitter_s() const { return config_.jitter_s; }

 private:
  struct Event {
    std::int64_t index;
    double lo, hi;
  };
  struct Vertex {
    double period, offset;
  };
  void start_polygon();
  bool clip(const Event& e);
  void restart();

  MagTimingConfig config_;
  bool have_prev_ = false;
  double prev_t_ = 0;
  double fresh_fraction_ = 0.5;  // start between dense and sparse; converges in ~50 messages
  double interval_mean_ = 0;
  std::vector<Event> seed_;       // events before the polygon starts
  std::int64_t ref_index_ = 0;    // i0
  std::int64_t last_index_ = 0;
  double start_t_ = 0;
  static constexpr std::size_t kMaxVertices = 64;
  std::array<Vertex, kMaxVertices> poly_{}, scratch_{};  // the feasible polygon: nv_ vertices
  std::size_t nv_ = 0;
  double period_ = 0;             // mean period of the polygon's vertices
  double clip_lo_ = 0, clip_hi_ = 0;  // range of the last clipped event's instant
  std::uint64_t restarts_ = 0;
  std::uint64_t generation_ = 0;
  bool have_centre_ = false;
  double last_centre_ = 0;
};

}  // namespace flydar::rate
