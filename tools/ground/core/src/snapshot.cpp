#include "flydar/ground/snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "flydar/map/map_io.hpp"

namespace flydar::ground {
namespace fs = std::filesystem;

namespace {
struct Rgb {
  std::uint8_t r, g, b;
};
constexpr Rgb kPath{220, 30, 30};
constexpr Rgb kStart{20, 170, 40};
constexpr Rgb kNow{30, 70, 230};

void put(Image& img, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = img.pixel(x, y);
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void dot(Image& img, int x, int y, int radius, Rgb c) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) put(img, x + dx, y + dy, c);
  }
}

// Bresenham's line with a square pen of half-width `radius`.
void line(Image& img, int x0, int y0, int x1, int y1, int radius, Rgb c) {
  const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
  const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (int guard = 0; guard < 100000; ++guard) {
    dot(img, x0, y0, radius, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}
}  // namespace

Image render_map_picture(const OccupancyMap& map, const std::vector<PoseSample>& trajectory, int min_size_px) {
  const Image gray = map_to_image(map);
  const int longer = std::max(gray.width, gray.height);
  const int scale = std::clamp(longer > 0 ? (min_size_px + longer - 1) / longer : 1, 1, 8);
  Image img = Image::make(gray.width * scale, gray.height * scale, 3);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t v = gray.pixel(x / scale, y / scale)[0];
      std::uint8_t* p = img.pixel(x, y);
      p[0] = p[1] = p[2] = v;
    }
  }
  // Map-frame point -> picture pixel (row 0 of the map is the picture's bottom).
  auto to_px = [&](double x_m, double y_m, int& px, int& py) {
    double gx = 0, gy = 0;
    map.world_to_grid(x_m, y_m, gx, gy);
    px = static_cast<int>(std::floor(gx * scale));
    py = static_cast<int>(std::floor((map.height - gy) * scale));
  };
  const int pen = scale >= 4 ? 1 : 0;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    int x0, y0, x1, y1;
    to_px(trajectory[i - 1].x_m, trajectory[i - 1].y_m, x0, y0);
    to_px(trajectory[i].x_m, trajectory[i].y_m, x1, y1);
    // Segments far outside the picture (a bad pose) are skipped rather than drawn for ages.
    const int limit = 4 * (img.width + img.height);
    if (std::abs(x0) > limit || std::abs(y0) > limit || std::abs(x1) > limit || std::abs(y1) > limit) continue;
    line(img, x0, y0, x1, y1, pen, kPath);
  }
  if (!trajectory.empty()) {
    int x, y;
    to_px(trajectory.front().x_m, trajectory.front().y_m, x, y);
    dot(img, x, y, 2 + pen, kStart);
    const auto& last = trajectory.back();
    to_px(last.x_m, last.y_m, x, y);
    dot(img, x, y, 2 + pen, kNow);
    // Heading tick: yaw is CCW from map x; picture y grows downwards. Map yaw adds the origin's.
    const double a = last.yaw_rad - map.origin.yaw_rad;
    const int len = 6 + 3 * scale;
    line(img, x, y, x + static_cast<int>(std::lround(len * std::cos(a))), y - static_cast<int>(std::lround(len * std::sin(a))),
         pen, kNow);
  }
  return img;
}

void write_tum(const std::string& path, const std::vector<PoseSample>& trajectory) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "# flydar-ground trajectory, frame map (ENU): t[s] x[m] y[m] z[m] qx qy qz qw\n";
  for (const auto& p : trajectory) {
    const std::int64_t sec = p.stamp_ns / 1'000'000'000;
    const std::int64_t nsec = p.stamp_ns % 1'000'000'000;
    f << fmt::format("{}.{:09d} {:.6f} {:.6f} 0 0 0 {:.9f} {:.9f}\n", sec, std::abs(nsec), p.x_m, p.y_m,
                     std::sin(p.yaw_rad / 2), std::cos(p.yaw_rad / 2));
  }
  f.flush();
  if (!f) throw std::runtime_error("write failed: " + path);
}

std::vector<TumPose> read_tum(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::vector<TumPose> out;
  std::string text;
  for (int line_no = 1; std::getline(f, text); ++line_no) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream in(text);
    TumPose p;
    if (!(in >> p.t_s >> p.x >> p.y >> p.z >> p.qx >> p.qy >> p.qz >> p.qw)) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": expected 8 numbers (t x y z qx qy qz qw)");
    }
    std::string extra;
    if (in >> extra) throw std::runtime_error(path + ":" + std::to_string(line_no) + ": more than 8 values");
    out.push_back(p);
  }
  return out;
}

std::string unique_snapshot_name(const std::string& dir, const std::string& base) {
  auto taken = [&](const std::string& name) {
    std::error_code ec;
    for (const char* suffix : {"_map.yaml", "_map.pgm", "_map.png", "_trajectory.tum"}) {
      if (fs::exists(fs::path(dir) / (name + suffix), ec)) return true;
    }
    return false;
  };
  if (!taken(base)) return base;
  for (int k = 2;; ++k) {
    const std::string name = base + "-" + std::to_string(k);
    if (!taken(name)) return name;
  }
}

SnapshotFiles write_snapshot(const std::string& dir, const std::string& name, const OccupancyMap* map,
                             const std::vector<PoseSample>& trajectory) {
  SnapshotFiles files;
  if (!map && trajectory.empty()) return files;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create snapshot folder " + dir + ": " + ec.message());
  const fs::path base = fs::path(dir) / name;
  if (map) {
    save_map(*map, base.string() + "_map");
    files.map_yaml = base.string() + "_map.yaml";
    files.map_pgm = base.string() + "_map.pgm";
    files.map_png = base.string() + "_map.png";
    write_png(files.map_png, render_map_picture(*map, trajectory));
  }
  if (!trajectory.empty()) {
    files.trajectory_tum = base.string() + "_trajectory.tum";
    write_tum(files.trajectory_tum, trajectory);
  }
  return files;
}

}  // namespace flydar::ground
