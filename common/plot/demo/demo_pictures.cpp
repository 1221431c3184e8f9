#include "demo_pictures.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace flydar::plot::demo {

Figure rate_figure(int samples) {
  const double pi = std::numbers::pi;
  const double gyro_limit_hz = 2000.0 / 360.0;
  std::vector<double> t, truth, gyro, est_a, est_b, err_a, err_b;
  for (int i = 0; i < samples; ++i) {
    const double s = 60.0 * i / samples;
    const double f = 8.0 + 3.0 * std::sin(2.0 * pi * s / 40.0) - 2.5 * std::exp(-std::pow((s - 30.0) / 6.0, 2));
    const double n = std::sin(i * 12.9898) * 43758.5453;  // deterministic pseudo-noise
    const double noise = (n - std::floor(n)) - 0.5;
    t.push_back(s);
    truth.push_back(f);
    gyro.push_back(std::min(f, gyro_limit_hz) + 0.02 * noise);
    const double ea = 0.01 * noise + 0.004 * std::sin(3.0 * s);
    const double eb = 0.03 * noise * (1.0 + 0.5 * std::sin(s));
    est_a.push_back(f + ea);
    est_b.push_back(s > 20.0 && s < 22.0 ? std::numeric_limits<double>::quiet_NaN() : f + eb);
    err_a.push_back(ea);
    err_b.push_back(est_b.back() - f);
  }
  Figure fig(1400, 1000);
  fig.title("Rotation rate during gyro saturation (synthetic demo)").share_x(true);
  fig.add_panel("Rate", "time (s)", "rate (Hz)")
      .hline(gyro_limit_hz, "gyro limit 5.56 Hz")
      .line(t, truth, "truth", colors::kBlack, 2.0)
      .line(t, gyro, "saturated gyro", colors::cycle(0))
      .line(t, est_a, "estimate A", colors::cycle(1))
      .line(t, est_b, "estimate B (lost 20-22 s)", colors::cycle(2))
      .height_weight(1.6);
  fig.add_panel("Error against truth", "time (s)", "error (Hz)")
      .line(t, err_b, "estimate B", {.color = colors::cycle(2), .width_px = 1.0})
      .line(t, err_a, "estimate A", {.color = colors::cycle(1), .width_px = 1.0});
  fig.add_panel("Error distribution", "error (Hz)", "samples")
      .histogram(err_b, 60, "estimate B", {.color = colors::cycle(2)})
      .histogram(err_a, 60, "estimate A", {.color = colors::cycle(1)})
      .independent_x();
  return fig;
}

MapImage room_map() {
  const double res = 0.05;
  const int w = 400, h = 280;  // 20 m x 14 m
  std::vector<std::int8_t> cells(static_cast<std::size_t>(w * h), -1);
  auto set = [&](int c, int r, std::int8_t v) {
    if (c >= 0 && c < w && r >= 0 && r < h) cells[static_cast<std::size_t>(r * w + c)] = v;
  };
  // Observed region: an L-shaped room with a pillar; walls 2 cells thick with a soft edge.
  for (int r = 20; r < 260; ++r) {
    for (int c = 20; c < 380; ++c) {
      if (c > 240 && r > 170) continue;
      const bool wall = r < 22 || r > 257 || c < 22 || c > 377 || (c > 238 && r > 168 && (c < 241 || r < 171));
      const bool pillar = std::hypot(c - 140, r - 120) < 10;
      set(c, r, wall || pillar ? 100 : 0);
    }
  }
  for (int c = 22; c < 378; ++c) set(c, 23, 60);  // partly observed wall face
  MapImage img({.width = w, .height = h, .resolution_m = res, .origin_x_m = -2.0, .origin_y_m = -1.0,
                .cells = cells.data()},
               {.px_per_cell = 2, .title = "Occupancy map with trajectories (synthetic demo)"});
  std::vector<Point> truth, estimate, scan;
  for (int i = 0; i <= 400; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 400.0;
    const Point p{5.0 + 4.0 * std::cos(a), 5.0 + 3.0 * std::sin(a)};
    truth.push_back(p);
    estimate.push_back({p.x + 0.15 * std::sin(3.0 * a), p.y + 0.1 * std::cos(2.0 * a)});
  }
  for (int i = 0; i < 720; ++i) {  // one scan from (5, 2): march each ray to the first wall
    const double a = 2.0 * std::numbers::pi * i / 720.0;
    for (double r = 0.0; r < 12.0; r += res / 2.0) {
      const Point p{5.0 + r * std::cos(a), 2.0 + r * std::sin(a)};
      const int c = static_cast<int>(std::floor((p.x + 2.0) / res)), row = static_cast<int>(std::floor((p.y + 1.0) / res));
      if (c < 0 || c >= w || row < 0 || row >= h) break;
      if (cells[static_cast<std::size_t>(row * w + c)] == 100) {
        scan.push_back(p);
        break;
      }
    }
  }
  img.trajectory(truth, "true trajectory", colors::kBlack, 2.0)
      .trajectory(estimate, "estimated trajectory", colors::cycle(0), 2.0)
      .points(scan, "scan points", colors::cycle(1), 3.0)
      .segment(estimate[40], estimate[360], colors::cycle(2), 1.5, true, "loop closure");
  for (int i = 0; i < 400; i += 50) {
    const Point p = estimate[static_cast<std::size_t>(i)];
    const Point q = estimate[static_cast<std::size_t>(i + 1)];
    img.pose(p.x, p.y, std::atan2(q.y - p.y, q.x - p.x), colors::cycle(4), 22.0, "pose");
  }
  return img;
}

}  // namespace flydar::plot::demo
