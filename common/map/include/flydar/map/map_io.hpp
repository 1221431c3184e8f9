#pragma once
// Occupancy maps in ROS map_server form: a YAML file naming an image (PGM or PNG) plus its
// resolution, origin and thresholds.
//
//   image: lab.pgm            # relative to the YAML file's folder (or absolute)
//   resolution: 0.05          # m per cell
//   origin: [-1.0, -1.0, 0.0] # pose of the bottom-left pixel's outer corner: x, y (m), yaw (rad)
//   negate: 0                 # 0/1 (or false/true): 1 = white is occupied
//   occupied_thresh: 0.65     # p > this -> 100
//   free_thresh: 0.196        # p < this -> 0
//   mode: trinary             # trinary (default) | scale | raw
//
// Pixel rule (map_server's image loader): c = mean of the pixel's channels (the alpha channel
// counts in trinary mode, not in scale mode); if negate, c = 255 - c; p = (255 - c) / 255;
// p > occupied_thresh -> 100, p < free_thresh -> 0, otherwise -1 (trinary, or alpha 0 in scale)
// or 1 + trunc(98 (p - free) / (occupied - free)) (scale); raw: the value c itself.
// The image's top row becomes the map's last row (row 0 = bottom, ROS convention).
#include <string>

#include "flydar/map/image_io.hpp"
#include "flydar/map/occupancy_map.hpp"

namespace flydar {

enum class MapMode { Trinary, Scale, Raw };

struct MapMetadata {
  std::string image;              // as written in the YAML
  double resolution_m = 0.05;
  MapOrigin origin;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::Trinary;
};

// Loads a map_server YAML and its image. Missing file or key, wrong type, unknown key, bad
// threshold, unreadable image -> ConfigError naming the file and key.
OccupancyMap load_map(const std::string& yaml_path, MapMetadata* metadata_out = nullptr);
// Converts an image with the map_server pixel rule (pure; used by load_map).
OccupancyMap decode_map_image(const Image& image, const MapMetadata& metadata);

struct MapSaveOptions {
  int free_max = 25;       // cells 0..free_max -> white (254)
  int occupied_min = 65;   // cells >= occupied_min -> black (0); others and unknown -> grey (205)
};
// Writes PREFIX.pgm and PREFIX.yaml as ROS map_saver does (P5 PGM with 254 free / 0 occupied /
// 205 unknown, YAML with negate 0, occupied_thresh 0.65, free_thresh 0.196), so load_map (and
// map_server) reads back the same trinary map. The YAML names the image by its file name only.
// Throws std::runtime_error naming the file on failure.
void save_map(const OccupancyMap& map, const std::string& prefix, const MapSaveOptions& options = {});
// The map as an 8-bit gray picture in map_saver's colours, top row first (for PNG pictures).
Image map_to_image(const OccupancyMap& map, const MapSaveOptions& options = {});

}  // namespace flydar
