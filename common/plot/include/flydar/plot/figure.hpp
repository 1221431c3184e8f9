#pragma once
// Figures: vertically stacked panels of x/y series with titles, axis labels, nice ticks, grid lines
// and a legend, rendered onto a Canvas or saved as PNG.
//
//   plot::Figure fig(1200, 800);
//   auto& p = fig.add_panel("Rotation rate", "time (s)", "rate (Hz)");
//   p.line(t, truth, "truth").line(t, estimate, "estimate").hline(5.56, "gyro limit");
//   if (auto st = fig.save_png("rate.png"); !st) spdlog::error("{}", st.error);
//
// Series colours come from colors::kCycle in the order series are added to a panel (so the same
// roles get the same colours in every panel). Non-finite samples break a line and are skipped by
// points; an empty series draws nothing; a constant series gets a small range around its value.
// Lines with many points per pixel column are reduced to the first, lowest, highest and last
// point of each column before drawing, which looks identical and keeps 1M-point series fast.
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flydar/plot/canvas.hpp"
#include "flydar/plot/png_io.hpp"

namespace flydar::plot {

struct SeriesStyle {
  std::optional<Color> color{};  // empty: next colour of the cycle
  double width_px = 1.5;       // line width (lines, steps, reference lines, bar outlines)
  bool dashed = false;
  Marker marker = Marker::kCircle;  // points
  double marker_px = 4.0;           // points: marker size
};

enum class LegendPosition { kAuto, kUpperRight, kUpperLeft, kLowerRight, kLowerLeft, kNone };

class Panel {
 public:
  // A polyline through (xs[i], ys[i]). xs and ys must have the same length (else invalid_argument).
  Panel& line(std::span<const double> xs, std::span<const double> ys, std::string label = {},
              SeriesStyle style = {});
  Panel& line(std::span<const double> xs, std::span<const double> ys, std::string label, Color color,
              double width_px = 1.5);
  // A staircase: ys[i] holds from xs[i] until xs[i+1].
  Panel& step(std::span<const double> xs, std::span<const double> ys, std::string label = {},
              SeriesStyle style = {});
  // One marker per sample.
  Panel& points(std::span<const double> xs, std::span<const double> ys, std::string label = {},
                SeriesStyle style = {});
  Panel& points(std::span<const double> xs, std::span<const double> ys, std::string label, Color color,
                double marker_px = 4.0);
  // Bars of `width` (x units) centred on xs, from 0 to ys.
  Panel& bars(std::span<const double> xs, std::span<const double> ys, double width,
              std::string label = {}, SeriesStyle style = {});
  // Histogram of the finite values in `bins` equal bins over their range (or over [lo, hi] if
  // given). Counts on the y axis.
  Panel& histogram(std::span<const double> values, int bins, std::string label = {}, SeriesStyle style = {},
                   double lo = std::numeric_limits<double>::quiet_NaN(),
                   double hi = std::numeric_limits<double>::quiet_NaN());
  // Reference lines across the whole panel (dashed grey by default); they count towards the range.
  Panel& hline(double y, std::string label = {}, SeriesStyle style = {.color = colors::kGrey, .dashed = true});
  Panel& vline(double x, std::string label = {}, SeriesStyle style = {.color = colors::kGrey, .dashed = true});

  // Fixed axis ranges (NaN bound = automatic).
  Panel& xlim(double lo, double hi);
  Panel& ylim(double lo, double hi);
  Panel& legend(LegendPosition position);
  // One x unit as long as one y unit on screen (trajectories in metres): the tighter axis widens.
  // Overrides a shared x range for this panel.
  Panel& equal_aspect(bool equal = true);
  // Keep this panel's own x range when the figure shares x (e.g. a histogram under time series).
  Panel& independent_x(bool independent = true);
  // Relative height of this panel among the figure's panels (default 1).
  Panel& height_weight(double weight);

  // What was added, for callers and tests.
  std::size_t series_count() const { return series_.size(); }

 private:
  friend class Figure;
  friend struct PanelLayout;
  enum class Kind { kLine, kStep, kPoints, kBars, kHLine, kVLine };
  struct Series {
    Kind kind = Kind::kLine;
    std::vector<double> x, y;
    std::string label;
    SeriesStyle style;
    Color color;
    double bar_width = 0.0;
  };
  Panel(std::string title, std::string xlabel, std::string ylabel);
  Panel& add(Kind kind, std::span<const double> xs, std::span<const double> ys, std::string label,
             SeriesStyle style);

  std::string title_, xlabel_, ylabel_;
  std::vector<Series> series_;
  double xlo_ = std::numeric_limits<double>::quiet_NaN(), xhi_ = std::numeric_limits<double>::quiet_NaN();
  double ylo_ = std::numeric_limits<double>::quiet_NaN(), yhi_ = std::numeric_limits<double>::quiet_NaN();
  LegendPosition legend_ = LegendPosition::kAuto;
  double weight_ = 1.0;
  bool own_x_ = false;
  bool equal_aspect_ = false;
  int next_color_ = 0;
};

class Figure {
 public:
  Figure(int width_px, int height_px);
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;
  Figure(Figure&&) = default;
  Figure& operator=(Figure&&) = default;

  // Panels stack top to bottom in the order they are added. The reference stays valid.
  Panel& add_panel(std::string title = {}, std::string xlabel = {}, std::string ylabel = {});
  Panel& panel(std::size_t i) { return *panels_.at(i); }
  std::size_t panel_count() const { return panels_.size(); }

  // A title above all panels.
  Figure& title(std::string text);
  // All panels (but independent_x ones) use one x range: the union of their data, or the first
  // fixed xlim among them.
  Figure& share_x(bool shared = true);
  // Integer text magnification (default: 1 below 1800 px width, else 2).
  Figure& text_scale(int scale);

  Canvas render() const;
  PngStatus save_png(const std::string& path) const;

  // Where panel i's plot area landed in the last render() (for tests and overlays).
  PixelRect plot_area(std::size_t i) const;

 private:
  int width_, height_;
  int text_scale_;
  std::string title_;
  bool share_x_ = false;
  std::vector<std::unique_ptr<Panel>> panels_;
  mutable std::vector<PixelRect> areas_;
};

}  // namespace flydar::plot
