#include "flydar/slam/submaps.hpp"

namespace flydar::slam {

void Submap::finish() {
  grid.crop_to_known();
  compact = CompactGrid(grid);
  grid.release();
  finished = true;
}

ActiveSubmaps::ActiveSubmaps(double resolution_m, int scans_per_submap, float hit_probability,
                             float miss_probability)
    : resolution_(resolution_m),
      scans_per_submap_(scans_per_submap),
      inserter_(hit_probability, miss_probability) {}

std::shared_ptr<Submap> ActiveSubmaps::insert(const Eigen::Vector2f& origin, const PointCloud& returns,
                                              const PointCloud& misses, const PointCloud& surface) {
  if (active_.empty() || active_.back()->num_scans >= scans_per_submap_) {
    active_.push_back(std::make_shared<Submap>(resolution_, origin.cast<double>()));
  }
  last_inserted_ = active_;
  for (auto& submap : active_) {
    inserter_.insert(origin, returns, misses, submap->grid, surface);
    ++submap->num_scans;
  }
  std::shared_ptr<Submap> finished;
  if (active_.front()->num_scans >= 2 * scans_per_submap_) {
    finished = active_.front();
    finished->finish();
    active_.erase(active_.begin());
  }
  return finished;
}

}  // namespace flydar::slam
