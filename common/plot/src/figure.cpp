#include "flydar/plot/figure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace flydar::plot {

// ---------------------------------------------------------------- Panel

Panel::Panel(std::string title, std::string xlabel, std::string ylabel)
    : title_(std::move(title)), xlabel_(std::move(xlabel)), ylabel_(std::move(ylabel)) {}

Panel& Panel::add(Kind kind, std::span<const double> xs, std::span<const double> ys, std::string label,
                  SeriesStyle style) {
  if (xs.size() != ys.size()) {
    throw std::invalid_argument("plot series '" + label + "': " + std::to_string(xs.size()) +
                                " x values but " + std::to_string(ys.size()) + " y values");
  }
  Series s;
  s.kind = kind;
  s.x.assign(xs.begin(), xs.end());
  s.y.assign(ys.begin(), ys.end());
  s.label = std::move(label);
  s.color = style.color ? *style.color : colors::cycle(next_color_++);
  s.style = style;
  series_.push_back(std::move(s));
  return *this;
}

Panel& Panel::line(std::span<const double> xs, std::span<const double> ys, std::string label, SeriesStyle style) {
  return add(Kind::kLine, xs, ys, std::move(label), style);
}

Panel& Panel::line(std::span<const double> xs, std::span<const double> ys, std::string label, Color color,
                   double width_px) {
  return add(Kind::kLine, xs, ys, std::move(label), {.color = color, .width_px = width_px});
}

Panel& Panel::step(std::span<const double> xs, std::span<const double> ys, std::string label, SeriesStyle style) {
  return add(Kind::kStep, xs, ys, std::move(label), style);
}

Panel& Panel::points(std::span<const double> xs, std::span<const double> ys, std::string label,
                     SeriesStyle style) {
  return add(Kind::kPoints, xs, ys, std::move(label), style);
}

Panel& Panel::points(std::span<const double> xs, std::span<const double> ys, std::string label, Color color,
                     double marker_px) {
  return add(Kind::kPoints, xs, ys, std::move(label), {.color = color, .marker_px = marker_px});
}

Panel& Panel::bars(std::span<const double> xs, std::span<const double> ys, double width, std::string label,
                   SeriesStyle style) {
  add(Kind::kBars, xs, ys, std::move(label), style);
  series_.back().bar_width = std::isfinite(width) && width > 0.0 ? width : 1.0;
  return *this;
}

Panel& Panel::histogram(std::span<const double> values, int bins, std::string label, SeriesStyle style,
                        double lo, double hi) {
  bins = std::max(bins, 1);
  double vmin = std::numeric_limits<double>::infinity(), vmax = -vmin;
  for (double v : values) {
    if (std::isfinite(v)) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  }
  if (std::isfinite(lo)) vmin = lo;
  if (std::isfinite(hi)) vmax = hi;
  if (!(vmin <= vmax)) vmin = 0.0, vmax = 1.0;
  if (vmax <= vmin) vmin -= 0.5, vmax = vmin + 1.0;
  const double width = (vmax - vmin) / bins;
  std::vector<double> centres(static_cast<std::size_t>(bins)), counts(static_cast<std::size_t>(bins), 0.0);
  for (int b = 0; b < bins; ++b) centres[static_cast<std::size_t>(b)] = vmin + (b + 0.5) * width;
  for (double v : values) {
    if (!std::isfinite(v) || v < vmin || v > vmax) continue;
    const int b = std::min(static_cast<int>((v - vmin) / width), bins - 1);
    counts[static_cast<std::size_t>(b)] += 1.0;
  }
  return bars(centres, counts, width, std::move(label), style);
}

Panel& Panel::hline(double y, std::string label, SeriesStyle style) {
  const double v[1] = {y};
  return add(Kind::kHLine, std::span<const double>(v, 1), std::span<const double>(v, 1), std::move(label), style);
}

Panel& Panel::vline(double x, std::string label, SeriesStyle style) {
  const double v[1] = {x};
  return add(Kind::kVLine, std::span<const double>(v, 1), std::span<const double>(v, 1), std::move(label), style);
}

Panel& Panel::xlim(double lo, double hi) {
  xlo_ = lo;
  xhi_ = hi;
  return *this;
}

Panel& Panel::ylim(double lo, double hi) {
  ylo_ = lo;
  yhi_ = hi;
  return *this;
}

Panel& Panel::legend(LegendPosition position) {
  legend_ = position;
  return *this;
}

Panel& Panel::equal_aspect(bool equal) {
  equal_aspect_ = equal;
  return *this;
}

Panel& Panel::independent_x(bool independent) {
  own_x_ = independent;
  return *this;
}

Panel& Panel::height_weight(double weight) {
  weight_ = std::isfinite(weight) && weight > 0.0 ? weight : 1.0;
  return *this;
}

// ---------------------------------------------------------------- Figure

Figure::Figure(int width_px, int height_px)
    : width_(std::max(width_px, 1)), height_(std::max(height_px, 1)), text_scale_(width_px >= 1800 ? 2 : 1) {}

Panel& Figure::add_panel(std::string title, std::string xlabel, std::string ylabel) {
  panels_.push_back(std::unique_ptr<Panel>(new Panel(std::move(title), std::move(xlabel), std::move(ylabel))));
  return *panels_.back();
}

Figure& Figure::title(std::string text) {
  title_ = std::move(text);
  return *this;
}

Figure& Figure::share_x(bool shared) {
  share_x_ = shared;
  return *this;
}

Figure& Figure::text_scale(int scale) {
  text_scale_ = std::clamp(scale, 1, 8);
  return *this;
}

PngStatus Figure::save_png(const std::string& path) const { return write_png(path, render()); }

PixelRect Figure::plot_area(std::size_t i) const { return i < areas_.size() ? areas_[i] : PixelRect{}; }

}  // namespace flydar::plot
