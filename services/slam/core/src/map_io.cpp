#include "flydar/slam/map_io.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace flydar::slam {

void RgbImage::set(int x, int y, std::array<std::uint8_t, 3> c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  pixels[i] = c[0];
  pixels[i + 1] = c[1];
  pixels[i + 2] = c[2];
}

void write_map_pgm_yaml(const std::string& prefix, const OccupancyMap& map) {
  const std::string pgm = prefix + ".pgm", yaml = prefix + ".yaml";
  std::FILE* f = std::fopen(pgm.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write map '" + pgm + "'");
  std::fprintf(f, "P5\n# flydar-slam map, %.3f m/pixel\n%d %d\n255\n", map.resolution_m, map.width, map.height);
  std::vector<std::uint8_t> row(static_cast<std::size_t>(map.width));
  for (int y = map.height - 1; y >= 0; --y) {
    for (int x = 0; x < map.width; ++x) {
      const int v = map.data[static_cast<std::size_t>(y) * map.width + x];
      // map_server (trinary): p = (255 - pixel) / 255; occupied > 0.65, free < 0.196.
      row[static_cast<std::size_t>(x)] =
          v < 0 ? 205 : static_cast<std::uint8_t>(std::lround(255.0 - 2.55 * v));
    }
    std::fwrite(row.data(), 1, row.size(), f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write map '" + pgm + "'");
  std::FILE* y = std::fopen(yaml.c_str(), "w");
  if (!y) throw std::runtime_error("cannot write map '" + yaml + "'");
  std::fprintf(y,
               "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
               "free_thresh: 0.196\nmode: trinary\n",
               std::filesystem::path(pgm).filename().c_str(), map.resolution_m, map.origin_x_m, map.origin_y_m);
  if (std::fclose(y) != 0) throw std::runtime_error("cannot write map '" + yaml + "'");
}

namespace {

std::array<std::uint8_t, 3> cell_color(int v) {
  if (v < 0) return {200, 205, 215};
  const auto g = static_cast<std::uint8_t>(std::lround(255.0 - 2.55 * v));
  return {g, g, g};
}

}  // namespace

int cells_per_pixel(const OccupancyMap& map, int max_side_px) {
  const int side = std::max(map.width, map.height);
  if (max_side_px <= 0 || side <= max_side_px) return 1;
  return (side + max_side_px - 1) / max_side_px;
}

RgbImage render_map_within(const OccupancyMap& map, int max_side_px) {
  const int step = cells_per_pixel(map, max_side_px);
  if (step == 1) return render_map(map, 1);
  RgbImage img;
  img.width = (map.width + step - 1) / step;
  img.height = (map.height + step - 1) / step;
  img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
  for (int py = 0; py < img.height; ++py) {
    for (int px = 0; px < img.width; ++px) {
      int v = -1;  // the most occupied known cell of the block
      for (int y = py * step; y < std::min((py + 1) * step, map.height); ++y) {
        for (int x = px * step; x < std::min((px + 1) * step, map.width); ++x) {
          v = std::max(v, static_cast<int>(map.data[static_cast<std::size_t>(y) * map.width + x]));
        }
      }
      img.set(px, img.height - 1 - py, cell_color(v));
    }
  }
  return img;
}

RgbImage render_map(const OccupancyMap& map, int scale) {
  RgbImage img;
  img.width = map.width * scale;
  img.height = map.height * scale;
  img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 3, 0);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const std::array<std::uint8_t, 3> c = cell_color(map.data[static_cast<std::size_t>(y) * map.width + x]);
      for (int dy = 0; dy < scale; ++dy) {
        for (int dx = 0; dx < scale; ++dx) img.set(x * scale + dx, (map.height - 1 - y) * scale + dy, c);
      }
    }
  }
  return img;
}

void draw_path(RgbImage& image, const OccupancyMap& map, double pixels_per_cell, const std::vector<Rigid2>& poses,
               std::array<std::uint8_t, 3> color) {
  auto to_px = [&](const Rigid2& p) {
    return Eigen::Vector2d((p.x - map.origin_x_m) / map.resolution_m * pixels_per_cell,
                           image.height - (p.y - map.origin_y_m) / map.resolution_m * pixels_per_cell);
  };
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Vector2d a = to_px(poses[i - 1]), b = to_px(poses[i]);
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    if (steps > 10000) continue;
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / steps);
      image.set(static_cast<int>(q.x()), static_cast<int>(q.y()), color);
    }
  }
}

void write_png(const std::string& path, const RgbImage& image) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write picture '" + path + "'");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error("cannot encode picture '" + path + "'");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.pixels.data() + static_cast<std::size_t>(y) * image.width * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write picture '" + path + "'");
}

}  // namespace flydar::slam
