#include "flydar/slam/range_inserter.hpp"

#include <cmath>
#include <limits>

namespace flydar::slam {
namespace {

// Calls f(ix, iy) for every cell the segment a -> b crosses, except the cell containing b.
template <typename F>
void trace_ray(const ProbabilityGrid& grid, const Eigen::Vector2f& a, const Eigen::Vector2f& b, F&& f) {
  const double inv_res = 1.0 / grid.resolution();
  const double ax = (static_cast<double>(a.x()) - grid.origin().x()) * inv_res;
  const double ay = (static_cast<double>(a.y()) - grid.origin().y()) * inv_res;
  const double bx = (static_cast<double>(b.x()) - grid.origin().x()) * inv_res;
  const double by = (static_cast<double>(b.y()) - grid.origin().y()) * inv_res;
  int ix = static_cast<int>(std::floor(ax)), iy = static_cast<int>(std::floor(ay));
  const int ex = static_cast<int>(std::floor(bx)), ey = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double t_delta_x = dx != 0.0 ? std::abs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0.0 ? std::abs(1.0 / dy) : kInf;
  double t_max_x = dx != 0.0 ? ((step_x > 0 ? (ix + 1 - ax) : (ax - ix)) * t_delta_x) : kInf;
  double t_max_y = dy != 0.0 ? ((step_y > 0 ? (iy + 1 - ay) : (ay - iy)) * t_delta_y) : kInf;
  const int max_steps = std::abs(ex - ix) + std::abs(ey - iy);
  for (int n = 0; n < max_steps && (ix != ex || iy != ey); ++n) {
    f(ix, iy);
    if (t_max_x < t_max_y) {
      t_max_x += t_delta_x;
      ix += step_x;
    } else {
      t_max_y += t_delta_y;
      iy += step_y;
    }
  }
}

}  // namespace

RangeInserter::RangeInserter(float hit_probability, float miss_probability)
    : hit_table_(odds_update_table(hit_probability)), miss_table_(odds_update_table(miss_probability)) {}

void RangeInserter::insert(const Eigen::Vector2f& origin, const PointCloud& returns, const PointCloud& misses,
                           ProbabilityGrid& grid, const PointCloud& surface) const {
  grid.grow_to_include(origin);
  for (const auto& p : returns) grid.grow_to_include(p);
  for (const auto& p : surface) grid.grow_to_include(p);
  for (const auto& p : misses) grid.grow_to_include(p);

  std::vector<std::size_t> touched;
  touched.reserve(returns.size() * 8);
  auto apply = [&](int ix, int iy, const std::vector<std::uint16_t>& table) {
    std::uint16_t& v = grid.mutable_value(ix, iy);
    if (v >= kUpdateMarker) return;  // already updated by this scan
    v = table[v];
    touched.push_back(grid.index(ix, iy));
    grid.note_known(ix, iy);
  };
  for (const auto& p : returns) {
    const Eigen::Array2i c = grid.cell_of(p);
    apply(c.x(), c.y(), hit_table_);
  }
  for (const auto& p : surface) {
    const Eigen::Array2i c = grid.cell_of(p);
    apply(c.x(), c.y(), hit_table_);
  }
  for (const auto& p : returns) {
    trace_ray(grid, origin, p, [&](int ix, int iy) { apply(ix, iy, miss_table_); });
  }
  for (const auto& p : misses) {
    trace_ray(grid, origin, p, [&](int ix, int iy) { apply(ix, iy, miss_table_); });
  }
  auto& cells = grid.mutable_values();
  for (std::size_t i : touched) cells[i] = static_cast<std::uint16_t>(cells[i] - kUpdateMarker);
}

}  // namespace flydar::slam
