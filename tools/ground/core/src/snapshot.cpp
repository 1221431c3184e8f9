#include "flydar/ground/snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <stdexcept>

#include "flydar/map/map_io.hpp"

namespace flydar::ground {
namespace fs = std::filesystem;

plot::MapImage map_picture(const OccupancyMap& map, const std::vector<PoseSample>& trajectory, int target_px) {
  const int longer = std::max({map.width, map.height, 1});
  plot::MapStyle style;
  style.px_per_cell = std::clamp(target_px / longer, 1, 8);
  std::size_t loops = 0;
  for (const auto& p : trajectory) loops += p.loop_closed ? 1 : 0;
  style.title = fmt::format("flydar-ground: {} x {} cells of {:.3f} m, {} poses, {} loop closures", map.width, map.height,
                            map.resolution_m, trajectory.size(), loops);
  plot::MapImage img({.width = map.width, .height = map.height, .resolution_m = map.resolution_m,
                      .origin_x_m = map.origin.x_m, .origin_y_m = map.origin.y_m, .cells = map.cells.data()},
                     style);
  std::vector<plot::Point> path, closures;
  path.reserve(trajectory.size());
  for (const auto& p : trajectory) {
    path.push_back({p.x_m, p.y_m});
    if (p.loop_closed) closures.push_back({p.x_m, p.y_m});
  }
  if (!path.empty()) {
    img.trajectory(path, "trajectory", plot::colors::cycle(1));
    img.points(std::span(path).first(1), "start", plot::colors::cycle(2), 8.0);
    if (!closures.empty()) img.points(closures, "loop closure", plot::colors::cycle(4), 6.0);
    const auto& last = trajectory.back();
    img.pose(last.x_m, last.y_m, last.yaw_rad, plot::colors::cycle(0), 16.0, "last pose");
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
    if (const auto st = map_picture(*map, trajectory).save_png(files.map_png); !st) throw std::runtime_error(st.error);
  }
  if (!trajectory.empty()) {
    files.trajectory_tum = base.string() + "_trajectory.tum";
    write_tum(files.trajectory_tum, trajectory);
  }
  return files;
}

}  // namespace flydar::ground
