#include "flydar/plot/canvas.hpp"

#include <algorithm>
#include <cmath>

namespace flydar::plot {

namespace {

bool finite(Point p) { return std::isfinite(p.x) && std::isfinite(p.y); }

double clamp01(double v) { return !(v > 0.0) ? 0.0 : (v > 1.0 ? 1.0 : v); }

// Trims segment [a, b] to the box [x0, x1] x [y0, y1] (parametric clipping); false if it misses.
bool clip_segment(Point& a, Point& b, double x0, double y0, double x1, double y1) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Point start = a;
  a = {start.x + t0 * dx, start.y + t0 * dy};
  b = {start.x + t1 * dx, start.y + t1 * dy};
  return true;
}

// Rounds a coordinate to an int range safely (huge or far-away values are clamped first).
int to_index(double v, int lo, int hi) {
  if (!(v > lo)) return lo;
  if (!(v < hi)) return hi;
  return static_cast<int>(v);
}

}  // namespace

// Accumulates the coverage of one shape (max over its parts) in the canvas's scratch mask, then
// blends it once, so overlapping parts of a stroke do not darken each other.
class Stroke {
 public:
  explicit Stroke(Canvas& canvas) : canvas_(canvas) {
    const auto n = static_cast<std::size_t>(canvas.width_) * static_cast<std::size_t>(canvas.height_);
    if (canvas_.mask_.bytes.size() != n) canvas_.mask_.bytes.assign(n, 0);
  }
  Stroke(const Stroke&) = delete;
  Stroke& operator=(const Stroke&) = delete;

  // Pixel range [lo, hi] of pixel centres within `reach` of [a, b], limited to [clip_lo, clip_hi).
  static bool span(double a, double b, double reach, int clip_lo, int clip_hi, int& lo, int& hi) {
    lo = to_index(std::ceil(std::min(a, b) - reach), clip_lo, clip_hi);
    hi = to_index(std::floor(std::max(a, b) + reach), clip_lo - 1, clip_hi - 1);
    return lo <= hi;
  }

  void cover(int x, int y, double coverage) {
    if (coverage <= 0.0) return;
    auto& m = canvas_.mask_.bytes[static_cast<std::size_t>(y) * static_cast<std::size_t>(canvas_.width_) +
                            static_cast<std::size_t>(x)];
    const auto v = static_cast<std::uint8_t>(clamp01(coverage) * 255.0 + 0.5);
    if (v > m) m = v;
    x0_ = std::min(x0_, x);
    x1_ = std::max(x1_, x + 1);
    y0_ = std::min(y0_, y);
    y1_ = std::max(y1_, y + 1);
  }

  // A capsule of the given width around [a, b] (a disc when a == b).
  void segment(Point a, Point b, double width) {
    if (!finite(a) || !finite(b) || !(width > 0.0)) return;
    for (Point* p : {&a, &b}) {  // so that b - a cannot overflow
      p->x = std::clamp(p->x, -1e15, 1e15);
      p->y = std::clamp(p->y, -1e15, 1e15);
    }
    const double half = std::max(width, 1.0) / 2.0;
    const double scale = std::min(width, 1.0);  // thinner than a pixel: fainter, not narrower
    const double reach = half + 0.5;
    const PixelRect& clip = canvas_.clip_;
    // Only the part near the clip rectangle matters; trimming also keeps far-away coordinates from
    // overflowing the arithmetic below. The trimmed ends lie outside, so their caps do not show.
    const double margin = reach + 2.0;
    if (!clip_segment(a, b, clip.x0 - margin, clip.y0 - margin, clip.x1 + margin, clip.y1 + margin)) return;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    auto eval = [&](int x, int y) {
      double t = len2 > 0.0 ? ((x - a.x) * dx + (y - a.y) * dy) / len2 : 0.0;
      t = clamp01(t);
      const double ex = x - (a.x + t * dx), ey = y - (a.y + t * dy);
      cover(x, y, scale * clamp01(reach - std::sqrt(ex * ex + ey * ey)));
    };
    const bool x_major = std::abs(dx) >= std::abs(dy);
    const double slope = x_major ? (dx != 0.0 ? dy / dx : 0.0) : dx / dy;
    const double extent = reach * (1.0 + std::abs(slope)) + 1.0;
    int lo = 0, hi = 0;
    if (x_major) {
      if (!span(a.x, b.x, reach, clip.x0, clip.x1, lo, hi)) return;
      for (int x = lo; x <= hi; ++x) {
        const double t = dx != 0.0 ? clamp01((x - a.x) / dx) : 0.0;
        int ylo = 0, yhi = 0;
        const double yc = a.y + t * dy;
        if (!span(yc, yc, extent, clip.y0, clip.y1, ylo, yhi)) continue;
        for (int y = ylo; y <= yhi; ++y) eval(x, y);
      }
    } else {
      if (!span(a.y, b.y, reach, clip.y0, clip.y1, lo, hi)) return;
      for (int y = lo; y <= hi; ++y) {
        const double t = clamp01((y - a.y) / dy);
        int xlo = 0, xhi = 0;
        const double xc = a.x + t * dx;
        if (!span(xc, xc, extent, clip.x0, clip.x1, xlo, xhi)) continue;
        for (int x = xlo; x <= xhi; ++x) eval(x, y);
      }
    }
  }

  // A disc (ring_width <= 0) or a ring of ring_width px centred on the circle of radius r.
  void circle(Point c, double r, double ring_width) {
    if (!finite(c) || !std::isfinite(r) || r < 0.0) return;
    const double half = ring_width / 2.0;
    const double reach = r + std::max(half, 0.0) + 0.5;
    const PixelRect& clip = canvas_.clip_;
    int xlo = 0, xhi = 0, ylo = 0, yhi = 0;
    if (!span(c.x, c.x, reach, clip.x0, clip.x1, xlo, xhi)) return;
    if (!span(c.y, c.y, reach, clip.y0, clip.y1, ylo, yhi)) return;
    for (int y = ylo; y <= yhi; ++y) {
      for (int x = xlo; x <= xhi; ++x) {
        const double d = std::hypot(x - c.x, y - c.y);
        cover(x, y, ring_width > 0.0 ? clamp01(half + 0.5 - std::abs(d - r)) : clamp01(r + 0.5 - d));
      }
    }
  }

  // A convex polygon: coverage from the largest signed distance to its edge lines.
  void convex(std::span<const Point> v) {
    if (v.size() < 3) return;
    double area2 = 0.0, xmin = v[0].x, xmax = v[0].x, ymin = v[0].y, ymax = v[0].y;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!finite(v[i])) return;
      const Point& p = v[i];
      const Point& q = v[(i + 1) % v.size()];
      area2 += p.x * q.y - q.x * p.y;
      xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
      ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    }
    if (area2 == 0.0) return;
    const double sign = area2 > 0.0 ? 1.0 : -1.0;
    const PixelRect& clip = canvas_.clip_;
    int xlo = 0, xhi = 0, ylo = 0, yhi = 0;
    if (!span(xmin, xmax, 0.5, clip.x0, clip.x1, xlo, xhi)) return;
    if (!span(ymin, ymax, 0.5, clip.y0, clip.y1, ylo, yhi)) return;
    for (int y = ylo; y <= yhi; ++y) {
      for (int x = xlo; x <= xhi; ++x) {
        double sd = -1e300;
        for (std::size_t i = 0; i < v.size(); ++i) {
          const Point& p = v[i];
          const Point& q = v[(i + 1) % v.size()];
          const double ex = q.x - p.x, ey = q.y - p.y;
          const double len = std::hypot(ex, ey);
          if (len == 0.0) continue;
          // Outward normal for a positive (y-down clockwise-looking) winding is (ey, -ex).
          sd = std::max(sd, sign * ((x - p.x) * ey - (y - p.y) * ex) / len);
        }
        cover(x, y, clamp01(0.5 - sd));
      }
    }
  }

  void composite(Color c) {
    for (int y = y0_; y < y1_; ++y) {
      for (int x = x0_; x < x1_; ++x) {
        auto& m = canvas_.mask_.bytes[static_cast<std::size_t>(y) * static_cast<std::size_t>(canvas_.width_) +
                                static_cast<std::size_t>(x)];
        if (m == 0) continue;
        canvas_.blend_pixel(x, y, c, m / 255.0);
        m = 0;
      }
    }
    x0_ = y0_ = 1 << 30;
    x1_ = y1_ = -(1 << 30);
  }

 private:
  Canvas& canvas_;
  int x0_ = 1 << 30, y0_ = 1 << 30, x1_ = -(1 << 30), y1_ = -(1 << 30);
};

Canvas::Canvas(int width, int height, Color background)
    : width_(std::max(width, 0)), height_(std::max(height, 0)),
      pixels_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4) {
  reset_clip();
  clear(background);
}

Color Canvas::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return colors::kTransparent;
  const std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                                    static_cast<std::size_t>(x)) * 4];
  return {p[0], p[1], p[2], p[3]};
}

void Canvas::set_pixel(int x, int y, Color c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                              static_cast<std::size_t>(x)) * 4];
  p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
}

void Canvas::blend_pixel(int x, int y, Color c, double coverage) {
  if (!clip_.contains(x, y)) return;
  const double sa = c.a / 255.0 * clamp01(coverage);
  if (sa <= 0.0) return;
  std::uint8_t* p = &pixels_[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                              static_cast<std::size_t>(x)) * 4];
  const double da = p[3] / 255.0;
  const double oa = sa + da * (1.0 - sa);
  auto mix = [&](std::uint8_t s, std::uint8_t d) {
    return static_cast<std::uint8_t>((s * sa + d * da * (1.0 - sa)) / oa + 0.5);
  };
  p[0] = mix(c.r, p[0]);
  p[1] = mix(c.g, p[1]);
  p[2] = mix(c.b, p[2]);
  p[3] = static_cast<std::uint8_t>(oa * 255.0 + 0.5);
}

void Canvas::clear(Color c) {
  for (std::size_t i = 0; i < pixels_.size(); i += 4) {
    pixels_[i] = c.r, pixels_[i + 1] = c.g, pixels_[i + 2] = c.b, pixels_[i + 3] = c.a;
  }
}

void Canvas::set_clip(PixelRect rect) {
  clip_ = {std::clamp(rect.x0, 0, width_), std::clamp(rect.y0, 0, height_),
           std::clamp(rect.x1, 0, width_), std::clamp(rect.y1, 0, height_)};
  clip_.x1 = std::max(clip_.x1, clip_.x0);
  clip_.y1 = std::max(clip_.y1, clip_.y0);
}

void Canvas::reset_clip() { clip_ = {0, 0, width_, height_}; }

void Canvas::fill_rect(PixelRect rect, Color c) {
  const int x0 = std::max(rect.x0, clip_.x0), x1 = std::min(rect.x1, clip_.x1);
  const int y0 = std::max(rect.y0, clip_.y0), y1 = std::min(rect.y1, clip_.y1);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) blend_pixel(x, y, c);
  }
}

void Canvas::stroke_rect(PixelRect rect, Color c, int width) {
  if (rect.width() <= 0 || rect.height() <= 0 || width <= 0) return;
  const int w = std::min({width, (rect.width() + 1) / 2, (rect.height() + 1) / 2});
  fill_rect({rect.x0, rect.y0, rect.x1, rect.y0 + w}, c);
  fill_rect({rect.x0, rect.y1 - w, rect.x1, rect.y1}, c);
  fill_rect({rect.x0, rect.y0 + w, rect.x0 + w, rect.y1 - w}, c);
  fill_rect({rect.x1 - w, rect.y0 + w, rect.x1, rect.y1 - w}, c);
}

void Canvas::line(Point a, Point b, Color c, double width) {
  Stroke s(*this);
  s.segment(a, b, width);
  s.composite(c);
}

void Canvas::polyline(std::span<const Point> points, Color c, double width) {
  Stroke s(*this);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite(points[i])) continue;
    const bool prev = i > 0 && finite(points[i - 1]);
    const bool next = i + 1 < points.size() && finite(points[i + 1]);
    if (next) {
      s.segment(points[i], points[i + 1], width);
    } else if (!prev) {
      s.segment(points[i], points[i], width);  // an isolated sample stays visible as a dot
    }
  }
  s.composite(c);
}

void Canvas::dashed_polyline(std::span<const Point> points, Color c, double width, double dash_px,
                             double gap_px) {
  if (!(dash_px > 0.0) || !(gap_px >= 0.0)) return polyline(points, c, width);
  Stroke s(*this);
  const double period = dash_px + gap_px;
  double phase = 0.0;  // distance along the pattern
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Point a = points[i], b = points[i + 1];
    if (!finite(a) || !finite(b)) {
      phase = 0.0;
      continue;
    }
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    double pos = 0.0;
    while (pos < len) {
      const double in_period = std::fmod(phase, period);
      const bool on = in_period < dash_px;
      const double step = std::min(len - pos, (on ? dash_px : period) - in_period);
      if (on) {
        const double t0 = pos / len, t1 = (pos + step) / len;
        s.segment({a.x + t0 * (b.x - a.x), a.y + t0 * (b.y - a.y)},
                  {a.x + t1 * (b.x - a.x), a.y + t1 * (b.y - a.y)}, width);
      }
      pos += step;
      phase += step;
      if (step <= 0.0) break;
    }
  }
  s.composite(c);
}

void Canvas::fill_circle(Point centre, double radius, Color c) {
  Stroke s(*this);
  s.circle(centre, radius, 0.0);
  s.composite(c);
}

void Canvas::stroke_circle(Point centre, double radius, Color c, double width) {
  Stroke s(*this);
  s.circle(centre, radius, std::max(width, 1e-6));
  s.composite(c);
}

void Canvas::fill_convex_polygon(std::span<const Point> vertices, Color c) {
  Stroke s(*this);
  s.convex(vertices);
  s.composite(c);
}

void Canvas::marker(Point p, Marker shape, double size, Color c) {
  if (!finite(p) || !(size > 0.0)) return;
  const double h = size / 2.0;
  Stroke s(*this);
  switch (shape) {
    case Marker::kCircle:
      s.circle(p, h, 0.0);
      break;
    case Marker::kSquare: {
      const Point v[] = {{p.x - h, p.y - h}, {p.x + h, p.y - h}, {p.x + h, p.y + h}, {p.x - h, p.y + h}};
      s.convex(v);
      break;
    }
    case Marker::kDiamond: {
      const double d = h * 1.25;
      const Point v[] = {{p.x, p.y - d}, {p.x + d, p.y}, {p.x, p.y + d}, {p.x - d, p.y}};
      s.convex(v);
      break;
    }
    case Marker::kTriangle: {
      const double d = h * 1.2;
      const Point v[] = {{p.x, p.y - d}, {p.x + d * 0.866, p.y + d * 0.5}, {p.x - d * 0.866, p.y + d * 0.5}};
      s.convex(v);
      break;
    }
    case Marker::kPlus:
      s.segment({p.x - h, p.y}, {p.x + h, p.y}, std::max(1.0, size / 5.0));
      s.segment({p.x, p.y - h}, {p.x, p.y + h}, std::max(1.0, size / 5.0));
      break;
    case Marker::kCross:
      s.segment({p.x - h, p.y - h}, {p.x + h, p.y + h}, std::max(1.0, size / 5.0));
      s.segment({p.x - h, p.y + h}, {p.x + h, p.y - h}, std::max(1.0, size / 5.0));
      break;
  }
  s.composite(c);
}

}  // namespace flydar::plot
