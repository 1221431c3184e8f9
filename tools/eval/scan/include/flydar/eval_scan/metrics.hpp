#pragma once
// Accuracy of assembled scans against simulator truth (pure functions, no simulator types).
//
//  - point angle error: a scan point's direction about the spin axis against the true direction of
//    the same return (true beam origin + the scan's range along the true beam, relative to the true
//    spin-axis position), rad;
//  - point-to-wall distance: the scan placed at the true pose (spin axis at mid-revolution, magnetic
//    frame rotated by the declination into the map frame), each point's distance to the nearest
//    wall, m;
//  - cut timing error: the scan's north crossing against the true beam heading's crossing, s.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "flydar/scan_assembler/types.hpp"

namespace flydar::eval_scan {

// Truth of one laser sample (from the simulator).
struct TruthSample {
  std::int64_t t_ns = 0;
  double beam_angle_rad = 0.0;   // magnetic ENU
  double beam_heading_rad = 0.0; // compass, [0, 2 pi)
  double origin_x_m = 0.0, origin_y_m = 0.0;  // beam origin, map frame
  float range_m = 0.0f;          // measured (what the assembler was given), 0 = no return
  bool floor_or_ceiling = false;
};

// Truth samples sorted by time, searchable.
class TruthIndex {
 public:
  explicit TruthIndex(std::vector<TruthSample> samples);
  // The sample nearest to t_ns within tolerance_ns, or nullptr.
  const TruthSample* nearest(std::int64_t t_ns, std::int64_t tolerance_ns) const;
  // Instants the true beam heading crosses north (either direction), interpolated.
  const std::vector<std::int64_t>& north_crossings() const { return crossings_; }
  const std::vector<TruthSample>& samples() const { return samples_; }

 private:
  std::vector<TruthSample> samples_;
  std::vector<std::int64_t> crossings_;
};

// Error of a scan's cut against the nearest true north crossing, s (nullopt if none within 0.1 s).
std::optional<double> cut_error_s(const scan::Scan& scan, const std::vector<std::int64_t>& true_crossings);

// Spin-axis position (map frame) at an instant.
using AxisAt = std::function<void(std::int64_t t_ns, double& x_m, double& y_m)>;
// Distance from a map point to the nearest wall.
using WallDistance = std::function<double(double x_m, double y_m)>;

struct ScanErrors {
  std::vector<double> angle_error_rad;   // per matched point
  std::vector<double> wall_distance_m;   // per point (scan at its mid-revolution pose)
  std::vector<double> wall_distance_point_time_m;  // per point, each at the axis position of its own instant
  std::size_t points = 0;                // with a return
  std::size_t unmatched = 0;             // no truth sample within 0.5 ms
  std::size_t floor_or_ceiling = 0;      // returns from the floor or ceiling (no wall): left out
};

// Errors of one scan. declination_rad: magnetic north's bearing east of the map's +y.
ScanErrors scan_errors(const scan::Scan& scan, const TruthIndex& truth, const AxisAt& axis, const WallDistance& wall,
                       double declination_rad);

// Map-frame points of a scan placed with its spin axis at (x, y) (for pictures).
std::vector<std::pair<double, double>> scan_points_in_map(const scan::Scan& scan, double x_m, double y_m,
                                                          double declination_rad);

double rms(const std::vector<double>& v);
double mean(const std::vector<double>& v);
double percentile_of(std::vector<double> v, double q);

}  // namespace flydar::eval_scan
