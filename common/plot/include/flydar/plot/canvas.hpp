#pragma once
// Canvas: an RGBA8 raster with anti-aliased drawing primitives, the base of every Flydar picture.
//
// Coordinates are pixels, x to the right, y down, with pixel (i, j) centred on the point (i, j): a
// 1 px line from (10, 20) to (50, 20) covers exactly row 20, columns 10..50. Shapes are rendered as
// coverage masks from signed distances (a segment is a capsule, a circle a disc, a convex polygon the
// intersection of half planes), so edges are anti-aliased and overlapping parts of one stroke (the
// joints of a polyline) are blended once. Colours are straight (non-premultiplied) RGBA; drawing is
// source-over alpha blending. Everything is clipped to the clip rectangle (default: the canvas).
// Non-finite coordinates never draw anything and never crash; a polyline breaks at them.
#include <cstdint>
#include <span>
#include <vector>

namespace flydar::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;

  // 0xRRGGBB, opaque.
  static constexpr Color hex(std::uint32_t rgb) {
    return {static_cast<std::uint8_t>(rgb >> 16), static_cast<std::uint8_t>(rgb >> 8),
            static_cast<std::uint8_t>(rgb), 255};
  }
  // The same colour with opacity `alpha` in [0, 1].
  constexpr Color with_alpha(double alpha) const {
    const double clamped = alpha < 0 ? 0 : (alpha > 1 ? 1 : alpha);
    return {r, g, b, static_cast<std::uint8_t>(clamped * 255.0 + 0.5)};
  }
  friend constexpr bool operator==(const Color&, const Color&) = default;
};

namespace colors {
constexpr Color kBlack = Color::hex(0x000000);
constexpr Color kWhite = Color::hex(0xffffff);
constexpr Color kGrey = Color::hex(0x808080);
constexpr Color kLightGrey = Color::hex(0xd9d9d9);
constexpr Color kDarkGrey = Color::hex(0x404040);
constexpr Color kTransparent = {0, 0, 0, 0};
// Colour-blind-safe qualitative palette (Okabe and Ito, "Color Universal Design", 2008), ordered
// for contrast on white: blue, vermillion, bluish green, orange, reddish purple, sky blue, black,
// yellow. Figures take series colours from it in this order.
constexpr Color kCycle[] = {Color::hex(0x0072b2), Color::hex(0xd55e00), Color::hex(0x009e73),
                            Color::hex(0xe69f00), Color::hex(0xcc79a7), Color::hex(0x56b4e9),
                            Color::hex(0x000000), Color::hex(0xf0e442)};
constexpr int kCycleSize = static_cast<int>(sizeof(kCycle) / sizeof(kCycle[0]));
// The i-th colour of the cycle (wraps around).
constexpr Color cycle(int i) { return kCycle[((i % kCycleSize) + kCycleSize) % kCycleSize]; }
}  // namespace colors

struct Point {
  double x = 0, y = 0;
};

// Integer pixel rectangle [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

enum class Marker { kCircle, kSquare, kDiamond, kTriangle, kPlus, kCross };

class Canvas {
 public:
  Canvas() = default;
  // A width x height canvas filled with `background` (sizes below 0 are taken as 0).
  Canvas(int width, int height, Color background = colors::kWhite);

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ == 0 || height_ == 0; }
  // Row-major RGBA bytes, row 0 at the top, 4 * width bytes per row.
  const std::uint8_t* data() const { return pixels_.data(); }
  std::uint8_t* data() { return pixels_.data(); }

  // The pixel at (x, y); outside the canvas: transparent.
  Color pixel(int x, int y) const;
  // Overwrites one pixel (no blending, no clipping other than the canvas bounds).
  void set_pixel(int x, int y, Color c);
  // Blends `c` over one pixel with extra opacity `coverage` in [0, 1], inside the clip rectangle.
  void blend_pixel(int x, int y, Color c, double coverage = 1.0);
  void clear(Color c);

  // Drawing is limited to `rect` (intersected with the canvas) until reset_clip().
  void set_clip(PixelRect rect);
  void reset_clip();
  PixelRect clip() const { return clip_; }

  // Fills the pixels x0..x1-1, y0..y1-1 (integer rectangle, not anti-aliased).
  void fill_rect(PixelRect rect, Color c);
  // Outlines a rectangle whose border pixels are rows y0, y1-1 and columns x0, x1-1, `width` px thick
  // inwards.
  void stroke_rect(PixelRect rect, Color c, int width = 1);

  // A straight segment of `width` px with round caps.
  void line(Point a, Point b, Color c, double width = 1.0);
  // A connected polyline of `width` px with round joins; non-finite points break it into pieces.
  void polyline(std::span<const Point> points, Color c, double width = 1.0);
  // A dashed polyline: `dash_px` drawn, `gap_px` skipped, the pattern running along the length.
  void dashed_polyline(std::span<const Point> points, Color c, double width, double dash_px,
                       double gap_px);
  void fill_circle(Point centre, double radius, Color c);
  void stroke_circle(Point centre, double radius, Color c, double width = 1.0);
  // Fills a convex polygon given in either winding order (concave input: its convex parts only).
  void fill_convex_polygon(std::span<const Point> vertices, Color c);
  // A marker of `size` px (diameter / side) centred on `centre`.
  void marker(Point centre, Marker shape, double size, Color c);

 private:
  friend class Stroke;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> pixels_;
  PixelRect clip_;
  // Scratch coverage mask used while drawing a shape (one byte per pixel, all zero between shapes);
  // copies of a canvas start without one.
  struct Scratch {
    std::vector<std::uint8_t> bytes;
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) {
      bytes.clear();
      return *this;
    }
    Scratch(Scratch&&) = default;
    Scratch& operator=(Scratch&&) = default;
  };
  Scratch mask_;
};

}  // namespace flydar::plot
