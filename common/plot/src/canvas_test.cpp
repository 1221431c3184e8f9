#include "flydar/plot/canvas.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace flydar::plot {
namespace {

constexpr Color kRed = Color::hex(0xff0000);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_white(const Canvas& c, int x, int y) { return c.pixel(x, y) == colors::kWhite; }

TEST(Canvas, StartsFilledAndReportsOutsidePixelsTransparent) {
  Canvas c(4, 3, Color::hex(0x123456));
  EXPECT_EQ(c.width(), 4);
  EXPECT_EQ(c.height(), 3);
  EXPECT_EQ(c.pixel(3, 2), Color::hex(0x123456));
  EXPECT_EQ(c.pixel(4, 0), colors::kTransparent);
  EXPECT_EQ(c.pixel(-1, 0), colors::kTransparent);
  EXPECT_TRUE(Canvas(-5, 3).empty());
}

TEST(Canvas, HorizontalOnePixelLineCoversExactlyItsRow) {
  Canvas c(64, 40);
  c.line({10, 20}, {50, 20}, colors::kBlack, 1.0);
  for (int x = 10; x <= 50; ++x) {
    EXPECT_EQ(c.pixel(x, 20), colors::kBlack) << x;
    EXPECT_TRUE(is_white(c, x, 19)) << x;
    EXPECT_TRUE(is_white(c, x, 21)) << x;
  }
  EXPECT_TRUE(is_white(c, 9, 20));
  EXPECT_TRUE(is_white(c, 51, 20));
}

TEST(Canvas, ThickVerticalLineCoversItsWidth) {
  Canvas c(20, 40);
  c.line({5, 5}, {5, 30}, kRed, 3.0);
  for (int y = 5; y <= 30; ++y) {
    for (int x = 4; x <= 6; ++x) EXPECT_EQ(c.pixel(x, y), kRed) << x << "," << y;
    EXPECT_TRUE(is_white(c, 3, y));
    EXPECT_TRUE(is_white(c, 7, y));
  }
}

TEST(Canvas, DiagonalLineIsAntiAliased) {
  Canvas c(40, 40);
  c.line({5, 5}, {35, 35}, colors::kBlack, 1.0);
  EXPECT_EQ(c.pixel(20, 20), colors::kBlack);          // on the line
  const Color edge = c.pixel(21, 20);                  // 0.71 px from the centre line
  EXPECT_GT(edge.r, 0);
  EXPECT_LT(edge.r, 255);
  EXPECT_TRUE(is_white(c, 22, 20));                    // 1.41 px away
  EXPECT_TRUE(is_white(c, 20, 23));
}

TEST(Canvas, AlphaBlendsOverTheBackground) {
  Canvas c(4, 4);
  c.fill_rect({0, 0, 2, 2}, kRed.with_alpha(0.5));
  const Color p = c.pixel(1, 1);
  EXPECT_EQ(p.r, 255);
  EXPECT_NEAR(p.g, 127, 1);
  EXPECT_NEAR(p.b, 127, 1);
  EXPECT_EQ(p.a, 255);
  EXPECT_TRUE(is_white(c, 2, 2));
  Canvas clear(2, 2, colors::kTransparent);  // over transparent: the colour itself, half opaque
  clear.blend_pixel(0, 0, kRed.with_alpha(0.5));
  EXPECT_EQ(clear.pixel(0, 0).r, 255);
  EXPECT_NEAR(clear.pixel(0, 0).a, 128, 1);
}

TEST(Canvas, PolylineJointsAreBlendedOnce) {
  Canvas c(40, 40);
  const Point pts[] = {{5, 10}, {30, 10}, {30, 35}};
  c.polyline(pts, colors::kBlack.with_alpha(0.5), 3.0);
  EXPECT_EQ(c.pixel(30, 10), c.pixel(15, 10));
  EXPECT_EQ(c.pixel(30, 10), c.pixel(30, 25));
  EXPECT_NEAR(c.pixel(15, 10).r, 128, 1);
}

TEST(Canvas, PolylineBreaksAtNonFinitePoints) {
  Canvas c(50, 20);
  const Point pts[] = {{10, 10}, {20, 10}, {kNaN, 10}, {30, 10}, {40, 10},
                       {std::numeric_limits<double>::infinity(), 3}, {45, 5}};
  c.polyline(pts, colors::kBlack, 1.0);
  EXPECT_EQ(c.pixel(15, 10), colors::kBlack);
  EXPECT_EQ(c.pixel(35, 10), colors::kBlack);
  EXPECT_TRUE(is_white(c, 25, 10));
  EXPECT_EQ(c.pixel(45, 5), colors::kBlack);  // an isolated point stays visible as a dot
  EXPECT_TRUE(is_white(c, 43, 7));
}

TEST(Canvas, FarAwayAndNonFiniteCoordinatesAreSafe) {
  Canvas c(30, 10);
  c.line({-1e300, 5}, {1e300, 5}, colors::kBlack, 1.0);
  for (int x = 0; x < 30; ++x) EXPECT_EQ(c.pixel(x, 5), colors::kBlack) << x;
  Canvas d(30, 10);
  d.line({kNaN, 5}, {10, 5}, colors::kBlack);
  d.fill_circle({kNaN, 1}, 4, colors::kBlack);
  d.fill_circle({5, 5}, kNaN, colors::kBlack);
  d.marker({std::numeric_limits<double>::infinity(), 0}, Marker::kSquare, 4, colors::kBlack);
  const Point tri[] = {{0, 0}, {kNaN, 3}, {5, 5}};
  d.fill_convex_polygon(tri, colors::kBlack);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 30; ++x) ASSERT_TRUE(is_white(d, x, y));
  }
}

TEST(Canvas, ClipRectangleLimitsDrawing) {
  Canvas c(30, 30);
  c.set_clip({10, 10, 20, 20});
  c.line({0, 15}, {29, 15}, colors::kBlack, 1.0);
  EXPECT_TRUE(is_white(c, 9, 15));
  EXPECT_EQ(c.pixel(10, 15), colors::kBlack);
  EXPECT_EQ(c.pixel(19, 15), colors::kBlack);
  EXPECT_TRUE(is_white(c, 20, 15));
  c.reset_clip();
  c.line({0, 25}, {29, 25}, colors::kBlack, 1.0);
  EXPECT_EQ(c.pixel(0, 25), colors::kBlack);
}

TEST(Canvas, CirclesAndRectangles) {
  Canvas c(100, 100);
  c.fill_circle({50, 50}, 10, kRed);
  EXPECT_EQ(c.pixel(50, 50), kRed);
  EXPECT_EQ(c.pixel(50, 41), kRed);
  EXPECT_TRUE(is_white(c, 50, 62));
  c.stroke_circle({20, 20}, 8, colors::kBlack, 1.0);
  EXPECT_EQ(c.pixel(28, 20), colors::kBlack);
  EXPECT_TRUE(is_white(c, 20, 20));
  c.stroke_rect({70, 70, 80, 80}, colors::kBlack, 2);
  EXPECT_EQ(c.pixel(70, 75), colors::kBlack);
  EXPECT_EQ(c.pixel(71, 75), colors::kBlack);
  EXPECT_TRUE(is_white(c, 72, 75));
  EXPECT_EQ(c.pixel(79, 79), colors::kBlack);
  EXPECT_TRUE(is_white(c, 80, 79));
}

TEST(Canvas, ConvexPolygonWorksInEitherWinding) {
  for (bool reverse : {false, true}) {
    Canvas c(40, 40);
    Point v[] = {{5, 5}, {35, 5}, {35, 25}, {5, 25}};
    if (reverse) std::swap(v[1], v[3]);
    c.fill_convex_polygon(v, colors::kBlack);
    EXPECT_EQ(c.pixel(20, 15), colors::kBlack);
    EXPECT_EQ(c.pixel(6, 6), colors::kBlack);
    EXPECT_TRUE(is_white(c, 20, 27));
    EXPECT_TRUE(is_white(c, 37, 15));
  }
}

TEST(Canvas, EveryMarkerInksItsCentreOnly) {
  for (Marker m : {Marker::kCircle, Marker::kSquare, Marker::kDiamond, Marker::kTriangle, Marker::kPlus,
                   Marker::kCross}) {
    Canvas c(30, 30);
    c.marker({15, 15}, m, 8.0, colors::kBlack);
    EXPECT_EQ(c.pixel(15, 15), colors::kBlack) << static_cast<int>(m);
    EXPECT_TRUE(is_white(c, 15, 25)) << static_cast<int>(m);
    EXPECT_TRUE(is_white(c, 5, 15)) << static_cast<int>(m);
  }
}

TEST(Canvas, DashedLineAlternates) {
  Canvas c(60, 10);
  const Point seg[] = {{0, 5}, {59, 5}};
  c.dashed_polyline(seg, colors::kBlack, 1.0, 6.0, 4.0);
  EXPECT_EQ(c.pixel(2, 5), colors::kBlack);    // first dash [0, 6]
  EXPECT_TRUE(is_white(c, 8, 5));              // gap (6, 10)
  EXPECT_EQ(c.pixel(13, 5), colors::kBlack);   // second dash [10, 16]
}

TEST(Color, CycleWrapsAndHexParses) {
  EXPECT_EQ(colors::cycle(0), colors::cycle(colors::kCycleSize));
  EXPECT_EQ(colors::cycle(-1), colors::cycle(colors::kCycleSize - 1));
  EXPECT_EQ(Color::hex(0x0a0b0c), (Color{10, 11, 12, 255}));
  EXPECT_EQ(Color::hex(0xffffff).with_alpha(2.0).a, 255);
}

}  // namespace
}  // namespace flydar::plot
