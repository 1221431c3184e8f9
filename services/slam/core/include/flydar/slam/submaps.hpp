#pragma once
// Local submaps (Hess et al., ICRA 2016, section IV): probability grids in the local frame, axis
// aligned, each built from 2 N consecutive scans. Two are active at a time, offset by N scans:
// every scan is inserted into both, the older one (more complete) is the matching target, and
// when it has 2 N scans it is finished (never changes again) and the next one is started. A
// finished submap keeps its grid compressed (CompactGrid, lossless); the decompressed grid and the
// branch-and-bound grids for loop closure live in the pose graph's bounded cache.
#include <memory>
#include <vector>

#include "flydar/slam/compact_grid.hpp"
#include "flydar/slam/fast_matcher.hpp"
#include "flydar/slam/grid.hpp"
#include "flydar/slam/range_inserter.hpp"

namespace flydar::slam {

struct Submap {
  Submap(double resolution_m, const Eigen::Vector2d& first_origin) : origin(first_origin), grid(resolution_m, first_origin) {}
  // T_local_submap: a translation to the first scan's origin; the grid is in local coordinates.
  Rigid2 local_pose() const { return {origin.x(), origin.y(), 0.0}; }

  // Crops the grid to its known cells, keeps it compressed in `compact` and frees `grid`.
  void finish();
  // The cells: a copy of `grid` while active, the decompressed `compact` once finished.
  ProbabilityGrid cells() const { return finished ? compact.decompress() : grid; }
  std::size_t memory_bytes() const { return grid.memory_bytes() + compact.memory_bytes(); }

  Eigen::Vector2d origin;
  ProbabilityGrid grid;  // while active (being built); 0 x 0 once finished
  CompactGrid compact;   // once finished
  int num_scans = 0;
  bool finished = false;
};

class ActiveSubmaps {
 public:
  ActiveSubmaps(double resolution_m, int scans_per_submap, float hit_probability, float miss_probability);
  // Inserts a scan (points in the local frame; `surface`: hits between returns, RangeInserter).
  // Returns a submap finished by this insertion, if any.
  std::shared_ptr<Submap> insert(const Eigen::Vector2f& origin, const PointCloud& returns, const PointCloud& misses,
                                 const PointCloud& surface = {});
  // The matching target (nullptr before the first insertion).
  const Submap* target() const { return active_.empty() ? nullptr : active_.front().get(); }
  const std::vector<std::shared_ptr<Submap>>& active() const { return active_; }
  // Submaps the latest insert() went into (in creation order).
  const std::vector<std::shared_ptr<Submap>>& last_inserted() const { return last_inserted_; }

 private:
  double resolution_;
  int scans_per_submap_;
  RangeInserter inserter_;
  std::vector<std::shared_ptr<Submap>> active_;
  std::vector<std::shared_ptr<Submap>> last_inserted_;
};

}  // namespace flydar::slam
