#pragma once
// The simulated world: an occupancy map in ROS map_server form with exact ray casting, plus the
// survey path that belongs to it.
//
// Ray casting walks the grid cell by cell along the ray (Amanatides & Woo, "A Fast Voxel
// Traversal Algorithm for Ray Tracing", Eurographics 1987) and returns the exact distance at which
// the ray enters the first occupied cell (cells are squares; the hit lies on a cell edge), with
// the edge's normal for the incidence angle.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "flydar/map/occupancy_map.hpp"
#include "flydar/sim/profiles.hpp"

namespace flydar::sim {

struct RayHit {
  bool hit = false;             // an occupied cell within max_range (false: free space or left the map)
  double distance_m = 0.0;      // from the ray origin to the hit (0 if the origin cell is occupied)
  double incidence_rad = 0.0;   // angle between the ray and the hit edge's normal, [0, pi/2]
  CellIndex cell;               // the occupied cell that was hit
};

class World {
 public:
  // Cells with value >= occupied_min are walls; unknown (-1) and free cells let the beam pass.
  explicit World(OccupancyMap map, int occupied_min = 50, std::string name = "");

  // A built-in world ("lab", "office") or a map_server YAML path. The world's survey path is
  // the file <yaml stem>_path.csv beside the YAML, if present. ConfigError naming the file on failure.
  static std::shared_ptr<World> load(const std::string& name_or_yaml);
  // Folder of the built-in worlds: $FLYDAR_SIM_WORLDS if set, else the source tree's tools/sim/worlds.
  static std::string builtin_dir();

  const OccupancyMap& map() const { return map_; }
  const std::string& name() const { return name_; }
  const std::string& yaml_path() const { return yaml_path_; }
  const std::optional<PathProfile>& survey_path() const { return survey_path_; }

  bool occupied(int col, int row) const { return map_.at(col, row) >= occupied_min_; }
  bool occupied_at(double x_m, double y_m) const;
  // Casts a ray from (x, y) along the unit direction (dx, dy) in the map frame.
  RayHit cast(double x_m, double y_m, double dx, double dy, double max_range_m) const;
  // Distance from (x, y) to the nearest occupied cell (edge), searched up to search_m; search_m
  // if none is nearer. 0 inside an occupied cell.
  double clearance_m(double x_m, double y_m, double search_m) const;
  // The centre of the map's bounding box.
  void centre(double& x_m, double& y_m) const;

 private:
  OccupancyMap map_;
  int occupied_min_;
  std::string name_;
  std::string yaml_path_;
  std::optional<PathProfile> survey_path_;
};

}  // namespace flydar::sim
