#pragma once
// The scan assembler: laser samples + rate ticks -> one planar scan per revolution.
//
//   for each laser sample (in time order):
//     1. wait until the rate stream covers its instant (at most rate_wait_s of laser time; then
//        extrapolate up to max_extrapolation_s past the newest tick, else give it up);
//     2. body heading at its instant from the heading track (heading_track.hpp), plus the laser's
//        mounting yaw = the beam's compass heading;
//     3. cut at magnetic north (revolution_cutter.hpp);
//   for each completed revolution: angles (per-sample or the paper's even spread), range limits
//   and mounting offset (scan_geometry.hpp).
// Deterministic, no clock, no I/O: times come with the data. Every sample that ends in no scan is
// counted by reason; so is every dropped revolution and every rejected input.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "flydar/scan_assembler/config.hpp"
#include "flydar/scan_assembler/heading_track.hpp"
#include "flydar/scan_assembler/revolution_cutter.hpp"
#include "flydar/scan_assembler/scan_geometry.hpp"
#include "flydar/scan_assembler/types.hpp"

namespace flydar::scan {

struct AssemblerStats {
  std::uint64_t rate_in = 0;
  std::uint64_t laser_in = 0;                  // samples
  std::uint64_t scans_out = 0;
  std::uint64_t points_out = 0;                // samples in published scans
  std::uint64_t pending = 0;                   // samples waiting for the rate stream
  GeometryCounts geometry;                     // returns, no returns, out of range in published scans
  std::map<std::string, std::uint64_t> rejected;             // inputs refused (rate and laser), by reason
  std::map<std::string, std::uint64_t> dropped_samples;      // laser samples in no scan, by reason
  std::map<std::string, std::uint64_t> dropped_revolutions;  // revolutions not published, by reason
};

class ScanAssembler {
 public:
  explicit ScanAssembler(const AssemblerConfig& config = {});

  void add_rate(const RateSample& sample);
  void add_laser(const LaserBlock& block);
  // End of input: resolves what it can, drops the unfinished revolution.
  void finish();

  // Completed scans since the last call.
  std::vector<Scan> take_scans();
  // Counters (the cutter's are merged in).
  AssemblerStats stats() const;
  const AssemblerConfig& config() const { return config_; }

 private:
  struct Pending {
    std::int64_t t_ns;
    float range_m;
    std::uint8_t quality;
  };
  void process(bool final);
  void resolve(const Pending& p, const HeadingTrack::Query& q);
  void emit_completed();

  AssemblerConfig config_;
  HeadingTrack track_;
  RevolutionCutter cutter_;
  std::deque<Pending> pending_;
  bool have_laser_ = false;
  std::int64_t last_laser_ns_ = 0;
  std::vector<Scan> scans_;
  AssemblerStats stats_;
};

}  // namespace flydar::scan
