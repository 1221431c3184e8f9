#include "flydar/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "flydar/common/config.hpp"
#include "flydar/map/map_io.hpp"

#ifndef FLYDAR_SIM_WORLDS_DIR
#define FLYDAR_SIM_WORLDS_DIR "tools/sim/worlds"
#endif

namespace flydar::sim {

World::World(OccupancyMap map, int occupied_min, std::string name)
    : map_(std::move(map)), occupied_min_(occupied_min), name_(std::move(name)) {}

std::string World::builtin_dir() {
  if (const char* env = std::getenv("FLYDAR_SIM_WORLDS"); env && *env) return env;
  return FLYDAR_SIM_WORLDS_DIR;
}

std::shared_ptr<World> World::load(const std::string& name_or_yaml) {
  namespace fs = std::filesystem;
  fs::path yaml(name_or_yaml);
  const bool bare_name = name_or_yaml.find('/') == std::string::npos && yaml.extension() != ".yaml" &&
                         yaml.extension() != ".yml";
  if (bare_name) yaml = (fs::path(builtin_dir()) / (name_or_yaml + ".yaml")).lexically_normal();
  std::error_code ec;
  if (!fs::exists(yaml, ec)) {
    throw ConfigError(yaml.string(), "", 0,
                      bare_name ? "no built-in world named '" + name_or_yaml + "' (built-ins: lab, office)"
                                : std::string("world map YAML does not exist"));
  }
  auto world = std::make_shared<World>(load_map(yaml.string()), 50, yaml.stem().string());
  world->yaml_path_ = yaml.string();
  const fs::path path_csv = yaml.parent_path() / (yaml.stem().string() + "_path.csv");
  if (fs::exists(path_csv, ec)) world->survey_path_ = PathProfile::load_csv(path_csv.string());
  return world;
}

bool World::occupied_at(double x, double y) const {
  const auto c = map_.cell_of(x, y);
  return c && occupied(c->col, c->row);
}

void World::centre(double& x, double& y) const { map_.grid_to_world(map_.width / 2.0, map_.height / 2.0, x, y); }

RayHit World::cast(double x, double y, double dx, double dy, double max_range_m) const {
  RayHit out;
  const double res = map_.resolution_m;
  // Ray in grid units (the grid may be rotated by the origin's yaw).
  double gx = 0.0, gy = 0.0;
  map_.world_to_grid(x, y, gx, gy);
  const double c = std::cos(map_.origin.yaw_rad), s = std::sin(map_.origin.yaw_rad);
  double ux = c * dx + s * dy;
  double uy = -s * dx + c * dy;
  const double norm = std::hypot(ux, uy);
  if (!(norm > 0.0) || !std::isfinite(gx) || !std::isfinite(gy)) return out;
  ux /= norm;
  uy /= norm;
  const double t_max = max_range_m / res;  // grid units
  constexpr double kInf = std::numeric_limits<double>::infinity();

  // Enter the grid if the origin lies outside (slab intersection).
  double t0 = 0.0;
  if (!(gx >= 0 && gy >= 0 && gx < map_.width && gy < map_.height)) {
    double lo = 0.0, hi = kInf;
    const double o[2] = {gx, gy}, u[2] = {ux, uy}, size[2] = {double(map_.width), double(map_.height)};
    for (int k = 0; k < 2; ++k) {
      if (u[k] == 0.0) {
        if (o[k] < 0 || o[k] >= size[k]) return out;
        continue;
      }
      double a = (0.0 - o[k]) / u[k], b = (size[k] - o[k]) / u[k];
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a);
      hi = std::min(hi, b);
    }
    if (lo >= hi || lo > t_max) return out;
    t0 = lo + 1e-9;
  }
  const double px = gx + t0 * ux, py = gy + t0 * uy;
  int i = static_cast<int>(std::floor(px));
  int j = static_cast<int>(std::floor(py));
  i = std::clamp(i, 0, map_.width - 1);
  j = std::clamp(j, 0, map_.height - 1);
  if (occupied(i, j)) {
    out.hit = true;
    out.distance_m = t0 * res;
    out.cell = {i, j};
    out.incidence_rad = 0.0;
    return out;
  }
  const int step_x = ux > 0 ? 1 : -1;
  const int step_y = uy > 0 ? 1 : -1;
  const double adx = std::abs(ux), ady = std::abs(uy);
  double t_next_x = adx > 0 ? t0 + ((ux > 0 ? (i + 1 - px) : (px - i)) / adx) : kInf;
  double t_next_y = ady > 0 ? t0 + ((uy > 0 ? (j + 1 - py) : (py - j)) / ady) : kInf;
  const double dt_x = adx > 0 ? 1.0 / adx : kInf;
  const double dt_y = ady > 0 ? 1.0 / ady : kInf;
  for (;;) {
    double t;
    bool x_face;
    if (t_next_x <= t_next_y) {
      t = t_next_x;
      i += step_x;
      t_next_x += dt_x;
      x_face = true;
    } else {
      t = t_next_y;
      j += step_y;
      t_next_y += dt_y;
      x_face = false;
    }
    if (t > t_max || !map_.contains(i, j)) return out;
    if (occupied(i, j)) {
      out.hit = true;
      out.distance_m = t * res;
      out.cell = {i, j};
      out.incidence_rad = std::acos(std::min(1.0, x_face ? adx : ady));
      return out;
    }
  }
}

double World::clearance_m(double x, double y, double search_m) const {
  const double res = map_.resolution_m;
  double gx = 0.0, gy = 0.0;
  map_.world_to_grid(x, y, gx, gy);
  const int r = static_cast<int>(std::ceil(search_m / res)) + 1;
  const int ci = static_cast<int>(std::floor(gx)), cj = static_cast<int>(std::floor(gy));
  double best2 = search_m * search_m;
  for (int j = cj - r; j <= cj + r; ++j) {
    for (int i = ci - r; i <= ci + r; ++i) {
      // Cells outside the map count as free (the map's border walls bound the world).
      if (!map_.contains(i, j) || !occupied(i, j)) continue;
      const double ddx = std::max({double(i) - gx, 0.0, gx - double(i + 1)});
      const double ddy = std::max({double(j) - gy, 0.0, gy - double(j + 1)});
      best2 = std::min(best2, (ddx * ddx + ddy * ddy) * res * res);
    }
  }
  return std::sqrt(best2);
}

}  // namespace flydar::sim
