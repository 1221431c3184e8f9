#include "flydar/plot/figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <vector>

#include "../demo/demo_pictures.hpp"

namespace flydar::plot {
namespace {

constexpr Color kRed = Color::hex(0xff0000);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Pixel of data point (x, y) in a panel with ranges [0, 10] x [0, 10].
Point to_px(const PixelRect& a, double x, double y) {
  return {a.x0 + x / 10.0 * (a.x1 - 1 - a.x0), (a.y1 - 1) - y / 10.0 * (a.y1 - 1 - a.y0)};
}

bool reddish(Color c) { return c.r > 200 && c.g < 120 && c.b < 120; }

int red_in_column(const Canvas& c, int x, const PixelRect& a) {
  int n = 0;
  for (int y = a.y0; y < a.y1; ++y) n += reddish(c.pixel(x, y));
  return n;
}

TEST(Figure, LineLandsWhereTheAxesSay) {
  Figure fig(640, 480);
  const std::vector<double> xs{0.0, 10.0}, ys{2.5, 7.5};
  fig.add_panel("t", "x", "y").xlim(0, 10).ylim(0, 10).line(xs, ys, "", kRed, 1.0);
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  ASSERT_GT(a.width(), 400);
  ASSERT_GT(a.height(), 300);
  for (double x : {1.0, 5.0, 9.0}) {
    const Point p = to_px(a, x, 2.5 + x / 2.0);
    EXPECT_TRUE(reddish(c.pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))))) << x;
    EXPECT_FALSE(reddish(c.pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)) - 4))) << x;
  }
}

TEST(Figure, NaNBreaksTheLine) {
  Figure fig(640, 480);
  std::vector<double> xs, ys;
  for (int i = 0; i <= 10; ++i) xs.push_back(i), ys.push_back(5.0);
  ys[5] = kNaN;
  fig.add_panel().xlim(0, 10).ylim(0, 10).line(xs, ys, "", kRed, 2.0);
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  const int row = static_cast<int>(std::lround(to_px(a, 0, 5).y));
  EXPECT_TRUE(reddish(c.pixel(static_cast<int>(to_px(a, 2.0, 5).x), row)));
  EXPECT_TRUE(reddish(c.pixel(static_cast<int>(to_px(a, 8.0, 5).x), row)));
  EXPECT_FALSE(reddish(c.pixel(static_cast<int>(to_px(a, 5.0, 5).x), row)));
  EXPECT_FALSE(reddish(c.pixel(static_cast<int>(to_px(a, 4.5, 5).x), row)));
}

TEST(Figure, EmptyConstantAndAllNaNSeriesRender) {
  Figure fig(500, 600);
  const std::vector<double> none, xs{0, 1, 2, 3}, flat{4.2, 4.2, 4.2, 4.2}, nan(4, kNaN);
  fig.add_panel("empty").line(none, none, "nothing");
  fig.add_panel("constant").line(xs, flat, "flat", kRed);
  fig.add_panel("nan").line(xs, nan, "nan").points(nan, xs, "nan points");
  const Canvas c = fig.render();
  EXPECT_EQ(c.width(), 500);
  EXPECT_EQ(c.height(), 600);
  // The constant series is drawn through the middle of its panel.
  const PixelRect a = fig.plot_area(1);
  EXPECT_GT(red_in_column(c, (a.x0 + a.x1) / 2, a), 0);
  int row = -1;
  for (int y = a.y0; y < a.y1; ++y) {
    if (reddish(c.pixel((a.x0 + a.x1) / 2, y))) row = y;
  }
  EXPECT_NEAR(row, (a.y0 + a.y1) / 2.0, 3.0);
}

TEST(Figure, DecimatedLineKeepsEveryExtreme) {
  // 300k samples: zero except one spike; the spike's column must still reach the top.
  std::vector<double> xs(300000), ys(300000, 0.0);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = 10.0 * static_cast<double>(i) / static_cast<double>(xs.size() - 1);
  ys[123457] = 10.0;
  Figure fig(800, 400);
  fig.add_panel().xlim(0, 10).ylim(0, 10).line(xs, ys, "", kRed, 1.0);
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  const Point top = to_px(a, xs[123457], 10.0);
  bool found = false;
  for (int dx = -1; dx <= 1; ++dx) found = found || reddish(c.pixel(static_cast<int>(std::lround(top.x)) + dx, a.y0 + 1));
  EXPECT_TRUE(found);
  EXPECT_EQ(red_in_column(c, static_cast<int>(to_px(a, 2.0, 0).x), a), 1);  // baseline only
}

TEST(Figure, SharedXUsesOneRangeForAllPanels) {
  Figure fig(600, 600);
  const std::vector<double> x1{0, 10}, x2{0, 20}, y{1, 1};
  fig.share_x();
  fig.add_panel("a").line(x1, y, "", kRed, 2.0);
  fig.add_panel("b").line(x2, y, "", kRed, 2.0);
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  const PixelRect b = fig.plot_area(1);
  EXPECT_EQ(a.x0, b.x0);
  EXPECT_EQ(a.x1, b.x1);
  EXPECT_GT(red_in_column(c, a.x0 + a.width() / 4, a), 0);
  EXPECT_EQ(red_in_column(c, a.x0 + 3 * a.width() / 4, a), 0);  // panel a's data ends half way
  EXPECT_GT(red_in_column(c, b.x0 + 3 * b.width() / 4, b), 0);
}

TEST(Figure, StepPointsBarsAndReferenceLines) {
  Figure fig(600, 400);
  const std::vector<double> xs{1, 5}, ys{2, 8};
  auto& p = fig.add_panel().xlim(0, 10).ylim(0, 10);
  p.step(xs, ys, "step", {.color = kRed});
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  const Point mid = to_px(a, 3, 2);  // the step holds y = 2 between x = 1 and x = 5
  EXPECT_TRUE(reddish(c.pixel(static_cast<int>(std::lround(mid.x)), static_cast<int>(std::lround(mid.y)))));

  Figure bars(600, 400);
  const std::vector<double> centres{5}, heights{6};
  bars.add_panel().xlim(0, 10).ylim(0, 10).bars(centres, heights, 2.0, "", {.color = kRed}).hline(8.0, "", {.color = kRed});
  const Canvas b = bars.render();
  const PixelRect ba = bars.plot_area(0);
  const Point inside = to_px(ba, 5, 3), outside = to_px(ba, 7, 3), ref = to_px(ba, 9, 8);
  EXPECT_GT(b.pixel(static_cast<int>(inside.x), static_cast<int>(inside.y)).r, 200);
  EXPECT_LT(b.pixel(static_cast<int>(inside.x), static_cast<int>(inside.y)).g, 200);  // filled
  EXPECT_EQ(b.pixel(static_cast<int>(outside.x), static_cast<int>(outside.y)), colors::kWhite);
  EXPECT_TRUE(reddish(b.pixel(static_cast<int>(std::lround(ref.x)), static_cast<int>(std::lround(ref.y)))) ||
              reddish(b.pixel(static_cast<int>(std::lround(ref.x)) + 4, static_cast<int>(std::lround(ref.y)))));
}

TEST(Figure, HistogramCountsFiniteValues) {
  Figure fig(600, 400);
  const std::vector<double> values{0.1, 0.2, 0.3, 2.5, kNaN, std::numeric_limits<double>::infinity()};
  auto& p = fig.add_panel().histogram(values, 3, "h", {.color = kRed}, 0.0, 3.0).ylim(0, 10).xlim(0, 3);
  EXPECT_EQ(p.series_count(), 1u);
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  auto px = [&](double x, double y) {
    return c.pixel(static_cast<int>(a.x0 + x / 3.0 * (a.x1 - 1 - a.x0)), static_cast<int>((a.y1 - 1) - y / 10.0 * (a.y1 - 1 - a.y0)));
  };
  EXPECT_NE(px(0.5, 2.5), colors::kWhite);  // first bin: 3 values
  EXPECT_EQ(px(0.5, 3.5), colors::kWhite);
  EXPECT_EQ(px(1.5, 0.5), colors::kWhite);  // second bin empty
  EXPECT_NE(px(2.5, 0.5), colors::kWhite);  // third bin: 1 value
  EXPECT_EQ(px(2.5, 1.5), colors::kWhite);
}

TEST(Figure, LegendCanBeTurnedOff) {
  auto render = [](LegendPosition where) {
    Figure fig(600, 400);
    const std::vector<double> xs{0, 10}, ys{0, 0};
    fig.add_panel().ylim(0, 10).line(xs, ys, "a long legend label").legend(where);
    return fig.render();
  };
  const Canvas on = render(LegendPosition::kUpperRight), off = render(LegendPosition::kNone);
  int differ = 0;
  for (int y = 0; y < on.height(); ++y) {
    for (int x = 0; x < on.width(); ++x) differ += on.pixel(x, y) != off.pixel(x, y);
  }
  EXPECT_GT(differ, 100);
}

TEST(Figure, EqualAspectDrawsCirclesRound) {
  std::vector<double> xs, ys;
  for (int i = 0; i <= 360; ++i) {
    xs.push_back(3.0 + 2.0 * std::cos(i * std::numbers::pi / 180.0));
    ys.push_back(-1.0 + 2.0 * std::sin(i * std::numbers::pi / 180.0));
  }
  Figure fig(900, 400);
  fig.add_panel("trajectory", "x (m)", "y (m)").equal_aspect().line(xs, ys, "", kRed, 1.0);
  const Canvas c = fig.render();
  const PixelRect a = fig.plot_area(0);
  int x0 = a.x1, x1 = a.x0, y0 = a.y1, y1 = a.y0;
  for (int y = a.y0; y < a.y1; ++y) {
    for (int x = a.x0; x < a.x1; ++x) {
      if (!reddish(c.pixel(x, y))) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  EXPECT_NEAR(x1 - x0, y1 - y0, 2);
  EXPECT_GT(y1 - y0, 200);
}

TEST(Figure, MismatchedSeriesThrow) {
  Figure fig(100, 100);
  const std::vector<double> a{1, 2}, b{1};
  EXPECT_THROW(fig.add_panel().line(a, b, "oops"), std::invalid_argument);
}

TEST(Demo, RendersFigureAndMapToTheBuildFolder) {
  const auto dir = std::filesystem::path(FLYDAR_BINARY_DIR) / "test-output" / "plot";
  std::filesystem::create_directories(dir);
  const std::string fig_path = (dir / "demo_figure.png").string(), map_path = (dir / "demo_map.png").string();
  ASSERT_TRUE(demo::rate_figure(20000).save_png(fig_path));
  ASSERT_TRUE(demo::room_map().save_png(map_path));
  for (const auto& path : {fig_path, map_path}) {
    Canvas back;
    ASSERT_TRUE(read_png(path, back)) << path;
    EXPECT_GT(back.width(), 600);
    int dark = 0;
    for (int y = 0; y < back.height(); y += 2) {
      for (int x = 0; x < back.width(); x += 2) dark += back.pixel(x, y).r < 100;
    }
    EXPECT_GT(dark, 500) << path;
  }
}

}  // namespace
}  // namespace flydar::plot
