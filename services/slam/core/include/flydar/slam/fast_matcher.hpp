#pragma once
// Branch-and-bound correlative scan matching, for loop closure and local matching (Hess et al., "Real-Time Loop Closure
// in 2D LIDAR SLAM", ICRA 2016, section V.C, algorithms 2 and 3). A stack of precomputed grids
// holds, at height h, the maximum probability over each 2^h x 2^h block of cells; a candidate that
// covers 2^h x 2^h translations is bounded from above by its score on the height-h grid. Candidates
// are expanded depth first, best first, and pruned against the best leaf found so far, so the
// result equals the exhaustive search over the window at a fraction of its cost.
#include <cstdint>
#include <vector>

#include "flydar/slam/correlative_matcher.hpp"
#include "flydar/slam/grid.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

struct FastMatchOptions {
  double linear_window_m = 7.0;      // +- around the initial guess (per axis)
  double angular_window_rad = 0.52;  // +- around the initial guess
  double min_score = 0.55;           // best leaf must score above this
  double min_angular_step_rad = 0.0;
  // Prior on the offset from `initial`: score *= exp(-(translation_cost * |dt| + rotation_cost * |dtheta|)^2)
  // (0: none). The bound of a block uses its offset nearest to `initial`, so pruning stays exact.
  double translation_cost = 0.0;  // per m
  double rotation_cost = 0.0;     // per rad
};

class FastMatcher {
 public:
  // A point scores max(p - floor, 0) / (kMaxProbability - floor) for the probability p of its cell
  // (never-observed cells: kMinProbability). floor = kMinProbability (loop closure) is the mean
  // probability. floor = 0.5 (local matching) counts occupied evidence only: free and unknown cells
  // score alike, so a match is not dragged back into the space the submap has already observed,
  // which happens when hits (0.55) and misses (0.49) of a young submap are still barely apart.
  // Never-observed cells count as probability `unknown`.
  FastMatcher(const ProbabilityGrid& grid, int depth, float floor = kMinProbability, float unknown = kMinProbability);

  // Best pose T_grid_sensor within the window around `initial`, if any scores above min_score.
  MatchResult match(const Rigid2& initial, const PointCloud& points, const FastMatchOptions& options) const;
  // As match(), over the whole grid and every angle.
  MatchResult match_full(const PointCloud& points, double min_score) const;

  std::size_t memory_bytes() const;
  int depth() const { return static_cast<int>(levels_.size()); }

 private:
  // Levels cover only the cells that can score above 0: when never-observed cells score 0, the
  // box of observed cells (the rest of the grid scores 0 through at()), else the whole grid.
  struct Level {
    int offset_x = 0, offset_y = 0;  // cells: level cell (0,0) is grid cell (-offset_x, -offset_y)
    int width = 0, height = 0;
    std::vector<std::uint8_t> cells;
    int at(int x, int y) const {
      const auto ux = static_cast<unsigned>(x + offset_x), uy = static_cast<unsigned>(y + offset_y);
      if (ux >= static_cast<unsigned>(width) || uy >= static_cast<unsigned>(height)) return 0;
      return cells[static_cast<std::size_t>(uy) * static_cast<unsigned>(width) + ux];
    }
  };
  struct Candidate {
    int angle = 0;  // index into the rotated scans
    int dx = 0, dy = 0;
    float score = 0;  // upper bound of the weighted score (exact at height 0)
  };
  MatchResult search(const Rigid2& initial, const PointCloud& points, const FastMatchOptions& options) const;
  float score(const Level& level, const std::vector<Eigen::Array2i>& scan, int dx, int dy) const;

  double resolution_;
  float floor_;
  Eigen::Vector2d origin_;
  int width_, height_;
  std::vector<Level> levels_;  // levels_[h]: blocks of 2^h cells
};

}  // namespace flydar::slam
