#pragma once
// Snapshots of the map and the trajectory, as files people and tools open:
//   <dir>/<name>_map.pgm + <name>_map.yaml   ROS map_server form (common/map save_map)
//   <dir>/<name>_map.png                     the map with the trajectory drawn on it
//   <dir>/<name>_trajectory.tum              TUM text: "t x y z qx qy qz qw", one pose per line
// The trajectory is the poses as SLAM published them (frame "map", ENU); corrections that a later
// loop closure applies to older poses are not in the contract, so they are not in the file either.
#include <string>
#include <vector>

#include "flydar/ground/samples.hpp"
#include "flydar/map/occupancy_map.hpp"
#include "flydar/plot/map_render.hpp"

namespace flydar::ground {

struct SnapshotFiles {
  std::string map_yaml, map_pgm, map_png, trajectory_tum;  // empty where nothing was written
  bool empty() const { return map_yaml.empty() && trajectory_tum.empty(); }
};

// Writes what there is (a map, a non-empty trajectory), creating `dir`. std::runtime_error naming
// the file on failure.
SnapshotFiles write_snapshot(const std::string& dir, const std::string& name, const OccupancyMap* map,
                             const std::vector<PoseSample>& trajectory);
// `base`, or base-2, base-3 ... whichever has no file <dir>/<name>_* yet.
std::string unique_snapshot_name(const std::string& dir, const std::string& base);

struct TumPose {
  double t_s = 0.0;
  double x = 0.0, y = 0.0, z = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
};
// One line per pose, t in s with ns precision, z = 0, rotation about z by yaw.
void write_tum(const std::string& path, const std::vector<PoseSample>& trajectory);
// Reads TUM text ('#' comments and blank lines skipped); std::runtime_error naming file and line.
std::vector<TumPose> read_tum(const std::string& path);

// The snapshot picture (common/plot): the map north up, magnified to about `target_px` on its
// longer side (1 to 8 px per cell), with the trajectory, its start, the last pose as an arrow, the
// loop closures, a scale bar and a legend. A map whose origin is rotated is drawn unrotated (the
// YAML keeps the yaw; Flydar's SLAM publishes yaw 0).
plot::MapImage map_picture(const OccupancyMap& map, const std::vector<PoseSample>& trajectory, int target_px = 800);

}  // namespace flydar::ground
