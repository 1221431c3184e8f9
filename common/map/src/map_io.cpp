#include "flydar/map/map_io.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "flydar/common/config.hpp"

namespace flydar {
namespace {

bool parse_negate(ConfigMap& cfg) {
  std::string text;
  cfg.get("negate", text);
  if (text.empty() || text == "0" || text == "false" || text == "False") return false;
  if (text == "1" || text == "true" || text == "True") return true;
  cfg.fail("negate", "must be 0 or 1 (or false/true), got '" + text + "'");
}

}  // namespace

OccupancyMap decode_map_image(const Image& image, const MapMetadata& md) {
  OccupancyMap map;
  map.width = image.width;
  map.height = image.height;
  map.resolution_m = md.resolution_m;
  map.origin = md.origin;
  map.cells.assign(std::size_t(map.width) * std::size_t(map.height), OccupancyMap::kUnknown);
  const int n = image.channels;
  const bool has_alpha = n == 2 || n == 4;
  // map_server averages every channel in trinary mode (alpha included) and the colour channels
  // only in the other modes.
  const int avg_channels = (md.mode == MapMode::Trinary || !has_alpha) ? n : n - 1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      int sum = 0;
      for (int k = 0; k < avg_channels; ++k) sum += p[k];
      double color = static_cast<double>(sum) / avg_channels;
      const int alpha = has_alpha ? p[n - 1] : 255;
      if (md.negate) color = 255.0 - color;
      std::int8_t value;
      if (md.mode == MapMode::Raw) {
        value = static_cast<std::int8_t>(static_cast<std::uint8_t>(color));
      } else {
        const double occ = (255.0 - color) / 255.0;
        if (occ > md.occupied_thresh) {
          value = OccupancyMap::kOccupied;
        } else if (occ < md.free_thresh) {
          value = OccupancyMap::kFree;
        } else if (md.mode == MapMode::Trinary || alpha == 0) {
          value = OccupancyMap::kUnknown;
        } else {
          const double ratio = (occ - md.free_thresh) / (md.occupied_thresh - md.free_thresh);
          value = static_cast<std::int8_t>(1.0 + 98.0 * ratio);
        }
      }
      map.set(x, image.height - 1 - y, value);  // image top row = last map row
    }
  }
  return map;
}

OccupancyMap load_map(const std::string& yaml_path, MapMetadata* metadata_out) {
  ConfigMap cfg = ConfigMap::load_file(yaml_path);
  MapMetadata md;
  cfg.require("image", md.image);
  cfg.require("resolution", md.resolution_m);
  if (!(md.resolution_m > 0.0) || !std::isfinite(md.resolution_m)) cfg.fail("resolution", "must be a positive number of metres");
  std::vector<double> origin;
  cfg.require("origin", origin);
  if (origin.size() != 3) cfg.fail("origin", "must be a list of three numbers [x, y, yaw]");
  for (double v : origin) {
    if (!std::isfinite(v)) cfg.fail("origin", "must contain finite numbers");
  }
  md.origin = MapOrigin{origin[0], origin[1], origin[2]};
  md.negate = parse_negate(cfg);
  cfg.get("occupied_thresh", md.occupied_thresh, 0.0, 1.0);
  cfg.get("free_thresh", md.free_thresh, 0.0, 1.0);
  if (!(md.free_thresh < md.occupied_thresh)) cfg.fail("free_thresh", "must be smaller than occupied_thresh");
  cfg.get_enum("mode", md.mode, {{"trinary", MapMode::Trinary}, {"scale", MapMode::Scale}, {"raw", MapMode::Raw}});
  cfg.finish();

  std::filesystem::path image_path(md.image);
  if (image_path.is_relative()) image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  Image image;
  try {
    image = read_image(image_path.string());
  } catch (const std::exception& e) {
    cfg.fail("image", std::string("cannot be loaded: ") + e.what());
  }
  if (metadata_out) *metadata_out = md;
  return decode_map_image(image, md);
}

Image map_to_image(const OccupancyMap& map, const MapSaveOptions& options) {
  Image im = Image::make(map.width, map.height, 1);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const int v = map.at(x, map.height - 1 - y);
      std::uint8_t pix = 205;
      if (v >= 0 && v <= options.free_max) {
        pix = 254;
      } else if (v >= options.occupied_min) {
        pix = 0;
      }
      *im.pixel(x, y) = pix;
    }
  }
  return im;
}

void save_map(const OccupancyMap& map, const std::string& prefix, const MapSaveOptions& options) {
  if (!map.valid()) throw std::runtime_error(prefix + ": cannot save an empty or inconsistent map");
  const std::string pgm_path = prefix + ".pgm";
  const std::string yaml_path = prefix + ".yaml";
  char comment[96];
  std::snprintf(comment, sizeof comment, "CREATOR: flydar save_map %.3f m/pix", map.resolution_m);
  write_pgm(pgm_path, map_to_image(map, options), comment);

  std::FILE* f = std::fopen(yaml_path.c_str(), "w");
  if (!f) throw std::runtime_error(yaml_path + ": cannot be created");
  const std::string image_name = std::filesystem::path(pgm_path).filename().string();
  const int n = std::fprintf(f,
                             "image: %s\nresolution: %f\norigin: [%f, %f, %f]\nnegate: 0\noccupied_thresh: 0.65\n"
                             "free_thresh: 0.196\n\n",
                             image_name.c_str(), map.resolution_m, map.origin.x_m, map.origin.y_m, map.origin.yaw_rad);
  if (std::fclose(f) != 0 || n < 0) throw std::runtime_error(yaml_path + ": write failed");
}

}  // namespace flydar
