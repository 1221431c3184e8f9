// Figure layout and drawing: margins from the text sizes, nice ticks that do not overlap, series
// clipped to the plot area, and a legend placed where it hides the fewest data points.
#include <algorithm>
#include <cmath>

#include "flydar/plot/figure.hpp"
#include "flydar/plot/font.hpp"
#include "flydar/plot/ticks.hpp"

namespace flydar::plot {

namespace {

constexpr Color kGridColor = Color::hex(0xe6e6e6);
constexpr Color kAxisColor = Color::hex(0x4d4d4d);
constexpr Color kTextColor = Color::hex(0x1a1a1a);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const Range& r) {
    if (r.valid()) add(r.lo), add(r.hi);
  }
  bool valid() const { return lo <= hi; }
};

// Turns a data range into a drawable one: empty -> [0, 1], constant -> widened around the value,
// otherwise padded by `pad` of its length; then fixed bounds (non-NaN) override.
Range finish(Range r, double pad, double fixed_lo, double fixed_hi) {
  if (!r.valid()) r = {0.0, 1.0};
  if (r.hi - r.lo <= std::abs(r.lo) * 1e-12) {
    const double d = r.lo == 0.0 ? 1.0 : std::abs(r.lo) * 0.1;
    r.lo -= d;
    r.hi += d;
  } else {
    const double d = (r.hi - r.lo) * pad;
    r.lo -= d;
    r.hi += d;
  }
  if (std::isfinite(fixed_lo)) r.lo = fixed_lo;
  if (std::isfinite(fixed_hi)) r.hi = fixed_hi;
  if (!(r.hi > r.lo)) r.hi = r.lo + 1.0;
  return r;
}

bool finite(Point p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Reduces a polyline as it streams in: of every run of consecutive points that fall in one pixel
// column it keeps the first, lowest, highest and last (in their order), which draws the same
// picture; a run of non-finite points becomes one break.
class ColumnDecimator {
 public:
  explicit ColumnDecimator(std::vector<Point>& out) : out_(out) {}
  ~ColumnDecimator() { flush(); }
  ColumnDecimator(const ColumnDecimator&) = delete;
  ColumnDecimator& operator=(const ColumnDecimator&) = delete;

  void add(Point p) {
    if (!finite(p)) {
      flush();
      if (!out_.empty() && finite(out_.back())) out_.push_back({kNaN, kNaN});
      return;
    }
    const double column = std::floor(p.x + 0.5);
    if (count_ > 0 && column != column_) flush();
    if (count_ == 0) {
      column_ = column;
      first_ = lo_ = hi_ = {p, 0};
    }
    last_ = {p, count_};
    if (p.y < lo_.p.y) lo_ = last_;
    if (p.y > hi_.p.y) hi_ = last_;
    ++count_;
  }

 private:
  struct Indexed {
    Point p;
    std::size_t i = 0;
  };
  void flush() {
    if (count_ == 0) return;
    const Indexed& a = lo_.i < hi_.i ? lo_ : hi_;
    const Indexed& b = lo_.i < hi_.i ? hi_ : lo_;
    const Indexed* picks[4] = {&first_, &a, &b, &last_};
    for (int k = 0; k < 4; ++k) {
      if (k == 0 || picks[k]->i != picks[k - 1]->i) out_.push_back(picks[k]->p);
    }
    count_ = 0;
  }
  std::vector<Point>& out_;
  double column_ = 0.0;
  std::size_t count_ = 0;
  Indexed first_, lo_, hi_, last_;
};

struct Mapping {
  PixelRect area;
  Range x, y;
  double px(double v) const { return area.x0 + (v - x.lo) / (x.hi - x.lo) * (area.x1 - 1 - area.x0); }
  double py(double v) const { return (area.y1 - 1) - (v - y.lo) / (y.hi - y.lo) * (area.y1 - 1 - area.y0); }
  Point map(double vx, double vy) const {
    if (!std::isfinite(vx) || !std::isfinite(vy)) return {kNaN, kNaN};
    // Far-away points stay far away but finite, so segments towards them still clip correctly.
    return {std::clamp(px(vx), -1e7, 1e7), std::clamp(py(vy), -1e7, 1e7)};
  }
};

TextStyle text(int scale, HAlign h, VAlign v, bool bold = false) {
  TextStyle s;
  s.color = kTextColor;
  s.scale = scale;
  s.halign = h;
  s.valign = v;
  s.bold = bold;
  return s;
}

int max_label_width(const Ticks& t, int scale) {
  int w = 0;
  for (double v : t.values) w = std::max(w, text_size(format_tick(v, t), scale).width);
  return w;
}

// As many ticks as fit along `length_px` with labels at least `gap_px` apart.
Ticks fitted_ticks(const Range& r, int length_px, int scale, bool horizontal) {
  const int line = text_size("0", scale).height;
  int n = std::max(2, length_px / (horizontal ? 60 * scale : 3 * line));
  for (;; --n) {
    Ticks t = nice_ticks(r.lo, r.hi, n);
    if (n <= 2 || t.values.size() < 2) return t;
    const double spacing = t.step / (r.hi - r.lo) * length_px;
    const double needed = horizontal ? max_label_width(t, scale) + 14.0 * scale : line * 1.8;
    if (spacing >= needed) return t;
  }
}

}  // namespace

// Everything about one panel's render that depends on its data (the friend of Panel).
struct PanelLayout {
  const Panel* panel = nullptr;
  Range base_x, base_y;  // ranges before equal-aspect widening
  Mapping map;
  Ticks xticks, yticks;
  std::vector<std::vector<Point>> pixels;  // per series, after decimation (for the legend)

  static Range x_range(const Panel& p) {
    Range r;
    for (const auto& s : p.series_) {
      if (s.kind == Panel::Kind::kHLine) continue;
      const double half = s.kind == Panel::Kind::kBars ? s.bar_width / 2.0 : 0.0;
      for (double v : s.x) r.add(v - half), r.add(v + half);
    }
    return r;
  }

  static bool padded_x(const Panel& p) {
    return std::any_of(p.series_.begin(), p.series_.end(), [](const auto& s) {
      return s.kind == Panel::Kind::kPoints || s.kind == Panel::Kind::kBars;
    });
  }

  // y range over the samples inside the x range (so a zoomed x axis zooms y too).
  static Range y_range(const Panel& p, const Range& x) {
    Range r;
    for (const auto& s : p.series_) {
      if (s.kind == Panel::Kind::kVLine) continue;
      if (s.kind == Panel::Kind::kBars) r.add(0.0);
      for (std::size_t i = 0; i < s.y.size(); ++i) {
        if (s.kind == Panel::Kind::kHLine || (s.x[i] >= x.lo && s.x[i] <= x.hi)) r.add(s.y[i]);
      }
    }
    return r;
  }

  // Widens the base x or y range so one unit spans as many pixels on both axes.
  void equalise() {
    const double w = std::max(map.area.width() - 1, 1), h = std::max(map.area.height() - 1, 1);
    const double unit = std::max((base_x.hi - base_x.lo) / w, (base_y.hi - base_y.lo) / h);
    const double cx = (base_x.lo + base_x.hi) / 2.0, cy = (base_y.lo + base_y.hi) / 2.0;
    map.x = {cx - unit * w / 2.0, cx + unit * w / 2.0};
    map.y = {cy - unit * h / 2.0, cy + unit * h / 2.0};
  }

  void draw_series(Canvas& c) {
    c.set_clip(map.area);
    for (const auto& s : panel->series_) {
      std::vector<Point> pts;
      const double w = s.style.width_px;
      switch (s.kind) {
        case Panel::Kind::kLine:
        case Panel::Kind::kStep: {
          {
            ColumnDecimator reduce(pts);
            Point prev{kNaN, kNaN};
            for (std::size_t i = 0; i < s.x.size(); ++i) {
              const Point p = map.map(s.x[i], s.y[i]);
              if (s.kind == Panel::Kind::kStep && finite(p) && finite(prev)) reduce.add({p.x, prev.y});
              reduce.add(p);
              prev = p;
            }
          }
          if (s.style.dashed) {
            c.dashed_polyline(pts, s.color, w, 6.0 * w, 4.0 * w);
          } else {
            c.polyline(pts, s.color, w);
          }
          break;
        }
        case Panel::Kind::kPoints:
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            const Point p = map.map(s.x[i], s.y[i]);
            if (!finite(p)) continue;
            c.marker(p, s.style.marker, s.style.marker_px, s.color);
            pts.push_back(p);
          }
          break;
        case Panel::Kind::kBars:
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
            const Point a = map.map(s.x[i] - s.bar_width / 2.0, 0.0);
            const Point b = map.map(s.x[i] + s.bar_width / 2.0, s.y[i]);
            PixelRect r{static_cast<int>(std::lround(a.x)), static_cast<int>(std::lround(std::min(a.y, b.y))),
                        static_cast<int>(std::lround(b.x)), static_cast<int>(std::lround(std::max(a.y, b.y))) + 1};
            r.x1 = std::max(r.x1, r.x0 + 1);
            c.fill_rect(r, s.color.with_alpha(0.55 * s.color.a / 255.0));
            if (r.width() >= 4 && s.y[i] != 0.0) c.stroke_rect(r, s.color, 1);
            pts.push_back({(a.x + b.x) / 2.0, b.y});
          }
          break;
        case Panel::Kind::kHLine:
        case Panel::Kind::kVLine: {
          const bool h = s.kind == Panel::Kind::kHLine;
          const double v = h ? map.py(s.y[0]) : map.px(s.x[0]);
          if (!std::isfinite(v)) break;
          const Point a = h ? Point{double(map.area.x0), v} : Point{v, double(map.area.y0)};
          const Point b = h ? Point{double(map.area.x1 - 1), v} : Point{v, double(map.area.y1 - 1)};
          const Point seg[2] = {a, b};
          if (s.style.dashed) {
            c.dashed_polyline(seg, s.color, w, 6.0 * w, 4.0 * w);
          } else {
            c.polyline(seg, s.color, w);
          }
          break;
        }
      }
      pixels.push_back(std::move(pts));
    }
    c.reset_clip();
  }

  void draw_legend(Canvas& c, int scale) const {
    std::vector<std::size_t> entries;
    for (std::size_t i = 0; i < panel->series_.size(); ++i) {
      if (!panel->series_[i].label.empty()) entries.push_back(i);
    }
    if (entries.empty() || panel->legend_ == LegendPosition::kNone) return;
    const int pad = 6 * scale, sample = 24 * scale, row = text_size("Ag", scale).height + 5 * scale;
    int label_w = 0;
    for (std::size_t i : entries) label_w = std::max(label_w, text_size(panel->series_[i].label, scale).width);
    const int w = pad * 2 + sample + pad + label_w;
    const int h = pad * 2 + row * static_cast<int>(entries.size()) - 5 * scale;
    const PixelRect& a = map.area;
    const int inset = 8 * scale;
    const PixelRect corners[4] = {{a.x1 - inset - w, a.y0 + inset, a.x1 - inset, a.y0 + inset + h},
                                  {a.x0 + inset, a.y0 + inset, a.x0 + inset + w, a.y0 + inset + h},
                                  {a.x1 - inset - w, a.y1 - inset - h, a.x1 - inset, a.y1 - inset},
                                  {a.x0 + inset, a.y1 - inset - h, a.x0 + inset + w, a.y1 - inset}};
    int choice = 0;
    switch (panel->legend_) {
      case LegendPosition::kUpperRight: choice = 0; break;
      case LegendPosition::kUpperLeft: choice = 1; break;
      case LegendPosition::kLowerRight: choice = 2; break;
      case LegendPosition::kLowerLeft: choice = 3; break;
      default: {
        std::size_t best = SIZE_MAX;
        for (int k = 0; k < 4; ++k) {
          const PixelRect& r = corners[k];
          std::size_t hidden = 0;
          for (const auto& pts : pixels) {
            for (const Point& p : pts) hidden += finite(p) && p.x >= r.x0 && p.x < r.x1 && p.y >= r.y0 && p.y < r.y1;
          }
          if (hidden < best) best = hidden, choice = k;
        }
      }
    }
    const PixelRect box = corners[choice];
    c.fill_rect(box, colors::kWhite.with_alpha(0.88));
    c.stroke_rect(box, Color::hex(0xbfbfbf));
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const auto& s = panel->series_[entries[k]];
      const double cy = box.y0 + pad + static_cast<double>(k) * row + (row - 5 * scale) / 2.0;
      const double x0 = box.x0 + pad, x1 = x0 + sample;
      const Point seg[2] = {{x0, cy}, {x1, cy}};
      switch (s.kind) {
        case Panel::Kind::kPoints: c.marker({(x0 + x1) / 2.0, cy}, s.style.marker, std::max(s.style.marker_px, 5.0), s.color); break;
        case Panel::Kind::kBars: {
          const int half = 5 * scale;
          const PixelRect r{static_cast<int>(x0) + 4, static_cast<int>(cy) - half, static_cast<int>(x1) - 4, static_cast<int>(cy) + half + 1};
          c.fill_rect(r, s.color.with_alpha(0.55));
          c.stroke_rect(r, s.color);
          break;
        }
        default:
          if (s.style.dashed) {
            c.dashed_polyline(seg, s.color, std::max(s.style.width_px, 1.5), 5.0, 3.0);
          } else {
            c.polyline(seg, s.color, std::max(s.style.width_px, 1.5));
          }
      }
      draw_text(c, {x1 + pad, cy}, s.label, text(scale, HAlign::kLeft, VAlign::kMiddle));
    }
  }
};

Canvas Figure::render() const {
  Canvas c(width_, height_, colors::kWhite);
  const int s = text_scale_;
  const int line = text_size("Ag", s).height;
  int top = 10 * s;
  if (!title_.empty()) {
    draw_text(c, {width_ / 2.0, static_cast<double>(top)}, title_, text(s + 1, HAlign::kCenter, VAlign::kTop, true));
    top += text_size(title_, s + 1).height + 10 * s;
  }
  areas_.assign(panels_.size(), PixelRect{});
  if (panels_.empty()) return c;

  // Vertical layout: each panel's slot by weight; inside it title, plot area, tick labels, x label.
  const int tick = 4 * s, gap = 12 * s, bottom = 8 * s;
  double total_weight = 0.0;
  for (const auto& p : panels_) total_weight += p->weight_;
  const int avail = height_ - top - bottom - gap * static_cast<int>(panels_.size() - 1);
  std::vector<PanelLayout> layouts(panels_.size());
  Range shared_x;
  bool shared_fixed = false, shared_pad = false;
  for (const auto& p : panels_) {
    if (p->own_x_) continue;
    shared_pad = shared_pad || PanelLayout::padded_x(*p);
    if (!shared_fixed && (std::isfinite(p->xlo_) || std::isfinite(p->xhi_))) {
      shared_x = finish(PanelLayout::x_range(*p), 0.0, p->xlo_, p->xhi_);
      shared_fixed = true;
    }
    if (!shared_fixed) shared_x.add(PanelLayout::x_range(*p));
  }
  double y = top;
  bool any_ylabel = false;
  for (std::size_t i = 0; i < panels_.size(); ++i) {
    const Panel& p = *panels_[i];
    PanelLayout& L = layouts[i];
    L.panel = &p;
    const double slot = avail * p.weight_ / total_weight;
    const int y0 = static_cast<int>(y), y1 = static_cast<int>(y + slot);
    y += slot + gap;
    const int title_h = p.title_.empty() ? 4 * s : line + 8 * s;
    const int below = tick + 4 * s + line + (p.xlabel_.empty() ? 0 : 6 * s + line);
    L.map.area = {0, y0 + title_h, 0, std::max(y0 + title_h + 2, y1 - below)};
    const bool shared = share_x_ && !p.own_x_;
    const double xpad = (shared ? shared_pad : PanelLayout::padded_x(p)) ? 0.03 : 0.0;
    L.map.x = shared && !shared_fixed ? finish(shared_x, xpad, kNaN, kNaN)
              : shared                 ? shared_x
                                       : finish(PanelLayout::x_range(p), xpad, p.xlo_, p.xhi_);
    L.map.y = finish(PanelLayout::y_range(p, L.map.x), 0.05, p.ylo_, p.yhi_);
    L.base_x = L.map.x;
    L.base_y = L.map.y;
    L.yticks = fitted_ticks(L.map.y, L.map.area.height(), s, false);
    any_ylabel = any_ylabel || !p.ylabel_.empty();
  }
  // Horizontal layout: one left margin for all panels so their plot areas line up. A second pass
  // settles what the first changed: equal-aspect ranges (and so the y labels) depend on the width,
  // and the right margin must hold half of the widest x label.
  int right = 20 * s;
  for (int pass = 0; pass < 2; ++pass) {
    int label_w = 0;
    for (const auto& L : layouts) label_w = std::max(label_w, max_label_width(L.yticks, s));
    const int left = 10 * s + (any_ylabel ? line + 8 * s : 0) + label_w + 5 * s + tick;
    int needed_right = 20 * s;
    for (auto& L : layouts) {
      L.map.area.x0 = left;
      L.map.area.x1 = std::max(left + 2, width_ - right);
      if (L.panel->equal_aspect_) {
        L.equalise();
        L.yticks = fitted_ticks(L.map.y, L.map.area.height(), s, false);
      }
      L.xticks = fitted_ticks(L.map.x, L.map.area.width(), s, true);
      needed_right = std::max(needed_right, max_label_width(L.xticks, s) / 2 + 4 * s);
    }
    right = needed_right;
  }

  for (std::size_t i = 0; i < layouts.size(); ++i) {
    PanelLayout& L = layouts[i];
    const Panel& p = *L.panel;
    const PixelRect& a = L.map.area;
    areas_[i] = a;
    // Grid, then data, then the frame and ticks on top.
    for (double v : L.xticks.values) {
      const double px = std::round(L.map.px(v));
      c.line({px, double(a.y0)}, {px, double(a.y1 - 1)}, kGridColor);
    }
    for (double v : L.yticks.values) {
      const double py = std::round(L.map.py(v));
      c.line({double(a.x0), py}, {double(a.x1 - 1), py}, kGridColor);
    }
    L.draw_series(c);
    c.stroke_rect({a.x0 - 1, a.y0 - 1, a.x1 + 1, a.y1 + 1}, kAxisColor);
    for (double v : L.xticks.values) {
      const double px = std::round(L.map.px(v));
      c.line({px, double(a.y1)}, {px, double(a.y1 + tick - 1)}, kAxisColor);
      draw_text(c, {px, double(a.y1 + tick + 4 * s)}, format_tick(v, L.xticks), text(s, HAlign::kCenter, VAlign::kTop));
    }
    for (double v : L.yticks.values) {
      const double py = std::round(L.map.py(v));
      c.line({double(a.x0 - tick), py}, {double(a.x0 - 1), py}, kAxisColor);
      draw_text(c, {double(a.x0 - tick - 5 * s), py}, format_tick(v, L.yticks), text(s, HAlign::kRight, VAlign::kMiddle));
    }
    if (!p.title_.empty()) {
      draw_text(c, {(a.x0 + a.x1) / 2.0, double(a.y0 - line - 6 * s)}, p.title_, text(s, HAlign::kCenter, VAlign::kTop, true));
    }
    if (!p.xlabel_.empty()) {
      draw_text(c, {(a.x0 + a.x1) / 2.0, double(a.y1 + tick + 4 * s + line + 6 * s)}, p.xlabel_,
                text(s, HAlign::kCenter, VAlign::kTop));
    }
    if (!p.ylabel_.empty()) {
      TextStyle st = text(s, HAlign::kCenter, VAlign::kTop);
      st.vertical = true;
      draw_text(c, {10.0 * s, (a.y0 + a.y1) / 2.0}, p.ylabel_, st);
    }
    L.draw_legend(c, s);
  }
  return c;
}

}  // namespace flydar::plot
