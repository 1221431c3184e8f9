#pragma once
// Online 2-D hard/soft-iron calibration of the horizontal magnetometer axes.
//
// A body spinning about its vertical axis drags the horizontal Earth field around it once per
// revolution; with hard iron (an offset c) and soft iron (a symmetric matrix) the (m_x, m_y) pairs
// trace an ellipse instead of a circle centred on the origin. Fitting that ellipse gives c and a
// symmetric W with |W (m - c)| = 1 on the ellipse, so u = W (m - c) lies on the unit circle and
// its phase is the heading from magnetic north (a soft-iron rotation is indistinguishable from a
// heading offset and is taken as zero, the usual convention).
//
// Fit: algebraic least squares of the conic a X^2 + b XY + c Y^2 + d X + e Y = 1 in coordinates
// centred and scaled so that the origin lies inside the ellipse (the "= 1" normalisation needs
// that) and the normal equations are well conditioned. Until the first fit, recent samples are
// kept in a buffer and fitted as a batch (centred on their mean) until they cover the ellipse;
// from then on the sums are accumulated, centred on that first fit, with exponential forgetting
// so the fit follows slow changes (temperature, payload, motor current); the 5x5 system is
// solved every refit_every samples. See Fitzgibbon, Pilu, Fisher, "Direct least square fitting of ellipses", PAMI 1999
// (here the simpler non-constrained form, with the ellipse condition b^2 < 4ac checked after).
// A fit is accepted only once the samples cover most of the circle (angular bins).
#include <array>
#include <cstdint>

namespace flydar::rate {

struct IronCalibrationConfig {
  double memory_samples = 1500.0;  // forgetting time constant, in magnetometer samples
  int refit_every = 16;            // samples between solves
  int min_samples = 32;            // before the first fit
  int coverage_bins = 16;          // angular bins around the ellipse...
  double min_coverage = 0.8;       // ...of which this fraction must hold recent samples
  double min_radius_g = 0.08;      // a first fit smaller than this is noise, not the Earth's field
  double max_scatter = 0.25;       // nor is one whose samples stray more than this (of the radius)
};

class IronCalibration {
 public:
  explicit IronCalibration(const IronCalibrationConfig& config = {});
  // One magnetometer sample (gauss).
  void add(double mx, double my);
  bool valid() const { return valid_; }
  // Unit-circle coordinates of a sample (valid() only).
  void apply(double mx, double my, double& ux, double& uy) const;
  // Ellipse centre (hard iron), gauss; mean radius (gauss); fits done.
  double centre_x() const { return cx_; }
  double centre_y() const { return cy_; }
  double radius() const { return radius_; }
  double matrix(int i, int j) const { return w_[i][j]; }  // W of apply(): u = W (m - centre)
  std::uint64_t fits() const { return fits_; }
  std::uint64_t samples() const { return samples_; }
  // The coverage bin of a direction: floor(atan2(dy, dx) in [0, 2 pi) / (2 pi) * coverage_bins),
  // computed without trigonometry.
  std::size_t bin_of(double dx, double dy) const;
  void reset();

 private:
  bool solve();
  bool solve_conic();  // from sums_
  void accumulate(double mx, double my);
  void update_coverage(double mx, double my);
  bool first_fit();
  std::size_t covered_bins(double cx, double cy) const;

  IronCalibrationConfig config_;
  double ref_x_ = 0, ref_y_ = 0, scale_ = 1;   // fit coordinates: X = (mx - ref_x) / scale
  // Samples before the first fit.
  static constexpr std::size_t kBuffer = 512;
  std::array<double, kBuffer> buf_x_{}, buf_y_{};
  std::size_t buf_n_ = 0, buf_head_ = 0;
  // The decaying sums of v v^T (its upper triangle row by row, 15) and of v (5), v = (x^2, xy, y^2, x, y).
  static constexpr int kSums = 20;
  double sums_[kSums] = {};
  double lambda_;
  std::uint64_t samples_ = 0;
  int since_fit_ = 0;
  // Result.
  bool valid_ = false;
  double cx_ = 0, cy_ = 0;
  double w_[2][2] = {{1, 0}, {0, 1}};
  double radius_ = 0;
  std::uint64_t fits_ = 0;
  // Coverage: last sample index seen in each angular bin (around the current centre).
  std::array<std::uint64_t, 64> bin_seen_{};
  std::array<double, 64> edge_x_{}, edge_y_{};  // first edge of each bin (unit vector)
};

}  // namespace flydar::rate
