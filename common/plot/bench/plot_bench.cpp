// bench-plot: how long the plotting library takes on the sizes Flydar draws. Prints a table of
// medians over repeated runs of process CPU time (the code is single-threaded; CPU time stays
// meaningful on a loaded machine, where wall time does not); the decimation row compares the figure path (per-column reduction)
// with drawing the same 1M-point polyline directly, side by side in one run.
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "flydar/plot/figure.hpp"
#include "flydar/plot/map_render.hpp"

using namespace flydar::plot;

namespace {

double median_ms(int runs, const std::function<void()>& body) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const std::clock_t t0 = std::clock();
    body();
    ms.push_back(1000.0 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC);
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

int main() {
  constexpr int kRuns = 5;
  const std::size_t n = 1'000'000;
  std::vector<double> t(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 60.0 * static_cast<double>(i) / static_cast<double>(n);
    y[i] = 8.0 + 3.0 * std::sin(t[i]) + 0.05 * std::sin(static_cast<double>(i) * 0.7);
  }
  std::printf("%-52s %14s\n", "case", "median CPU ms");

  const double figure_ms = median_ms(kRuns, [&] {
    Figure fig(1400, 500);
    fig.add_panel("1M points", "time (s)", "rate (Hz)").line(t, y, "rate");
    (void)fig.render();
  });
  std::printf("%-52s %14.1f\n", "figure 1400x500, one 1M-point line (decimated)", figure_ms);

  // The same line without decimation: map to the same pixels and stroke every segment.
  const double direct_ms = median_ms(kRuns, [&] {
    Canvas c(1400, 500);
    std::vector<Point> px(n);
    for (std::size_t i = 0; i < n; ++i) px[i] = {60.0 + t[i] / 60.0 * 1300.0, 450.0 - (y[i] - 4.5) / 7.0 * 400.0};
    c.polyline(px, colors::cycle(0), 1.5);
  });
  std::printf("%-52s %14.1f\n", "canvas polyline, same 1M points (not decimated)", direct_ms);
  std::printf("%-52s %14.1f\n", "ratio not decimated / decimated", direct_ms / figure_ms);

  const std::size_t m = 100'000;
  const double points_ms = median_ms(kRuns, [&] {
    Figure fig(1400, 500);
    fig.add_panel("100k markers").points(std::span<const double>(t.data(), m), std::span<const double>(y.data(), m), "pts");
    (void)fig.render();
  });
  std::printf("%-52s %14.1f\n", "figure 1400x500, 100k point markers", points_ms);

  std::vector<std::int8_t> cells(1000 * 1000);
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = static_cast<std::int8_t>(i % 7 == 0 ? 100 : (i % 5 == 0 ? -1 : 0));
  std::vector<Point> traj(10'000);
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const double a = 6.283 * static_cast<double>(i) / static_cast<double>(traj.size());
    traj[i] = {25.0 + 20.0 * std::cos(a), 25.0 + 15.0 * std::sin(a)};
  }
  const double map_ms = median_ms(kRuns, [&] {
    MapImage img({.width = 1000, .height = 1000, .resolution_m = 0.05, .cells = cells.data()}, {.px_per_cell = 2});
    img.trajectory(traj, "trajectory", colors::cycle(0));
    (void)img.render();
  });
  std::printf("%-52s %14.1f\n", "map 1000x1000 cells at 2 px/cell + 10k-point path", map_ms);

  Figure fig(1400, 1000);
  fig.add_panel("rate").line(t, y, "rate");
  const Canvas picture = fig.render();
  const std::string path = (std::filesystem::temp_directory_path() / "bench_plot.png").string();
  const double png_ms = median_ms(kRuns, [&] { (void)write_png(path, picture); });
  std::printf("%-52s %14.1f\n", "write_png 1400x1000 figure", png_ms);
  std::filesystem::remove(path);
  return 0;
}
