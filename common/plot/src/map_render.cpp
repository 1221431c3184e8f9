#include "flydar/plot/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "flydar/plot/font.hpp"

namespace flydar::plot {

namespace {

constexpr Color kTextColor = Color::hex(0x1a1a1a);

Color lerp(Color a, Color b, double t) {
  auto mix = [t](std::uint8_t x, std::uint8_t y) {
    return static_cast<std::uint8_t>(std::lround(x + (y - x) * t));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b), mix(a.a, b.a)};
}

TextStyle label_style(int scale, HAlign h, VAlign v, bool bold = false) {
  TextStyle s;
  s.color = kTextColor;
  s.scale = scale;
  s.halign = h;
  s.valign = v;
  s.bold = bold;
  return s;
}

// Text magnification for a picture of this width (as figures do).
int text_scale(int width_px) { return width_px >= 1800 ? 2 : 1; }

// A nice length (1, 2 or 5 x 10^k metres) no longer than `max_m`.
double nice_length(double max_m) {
  const double decade = std::pow(10.0, std::floor(std::log10(max_m)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= max_m) return m * decade;
  }
  return decade;
}

}  // namespace

MapImage::MapImage(const GridView& grid, MapStyle style) : style_(std::move(style)) {
  valid_ = grid.cells != nullptr && grid.width > 0 && grid.height > 0 && std::isfinite(grid.resolution_m) &&
           grid.resolution_m > 0.0 && std::isfinite(grid.origin_x_m) && std::isfinite(grid.origin_y_m);
  auto band_for = [&](int width_px) {
    return style_.title.empty() ? 0 : text_size(style_.title, text_scale(width_px)).height + 14 * text_scale(width_px);
  };
  int band = 0;
  if (!valid_) {
    band = band_for(320);
    canvas_ = Canvas(320, 240 + band, style_.unknown);
    area_ = {0, band, 320, 240 + band};
    transform_ = MapTransform(0.0, 0.0, 160.0, band + 120.0, 20.0);
    draw_text(canvas_, {160.0, band + 120.0}, "no map", label_style(1, HAlign::kCenter, VAlign::kMiddle));
  } else {
    const auto cell = [&](int col, int row) {
      return grid.cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(grid.width) +
                        static_cast<std::size_t>(col)];
    };
    // Which cells to show.
    int c0 = 0, r0 = 0, c1 = grid.width, r1 = grid.height;
    if (style_.crop_to_known) {
      int kc0 = grid.width, kr0 = grid.height, kc1 = -1, kr1 = -1;
      for (int r = 0; r < grid.height; ++r) {
        for (int c = 0; c < grid.width; ++c) {
          if (cell(c, r) == -1) continue;
          kc0 = std::min(kc0, c), kc1 = std::max(kc1, c), kr0 = std::min(kr0, r), kr1 = std::max(kr1, r);
        }
      }
      if (kc1 >= 0) {
        const int m = std::max(style_.crop_margin_cells, 0);
        c0 = std::max(0, kc0 - m), r0 = std::max(0, kr0 - m);
        c1 = std::min(grid.width, kc1 + 1 + m), r1 = std::min(grid.height, kr1 + 1 + m);
      }
    }
    const int cw = c1 - c0, ch = r1 - r0;
    const int max_px = std::max(style_.max_size_px, 16);
    int ppc = std::max(style_.px_per_cell, 1);
    while (ppc > 1 && std::max(cw, ch) * ppc > max_px) --ppc;
    int per = 1;  // cells per pixel when even 1 px per cell is too large
    while (ppc == 1 && (std::max(cw, ch) + per - 1) / per > max_px) ++per;
    const int out_w = per > 1 ? (cw + per - 1) / per : cw * ppc;
    const int out_h = per > 1 ? (ch + per - 1) / per : ch * ppc;
    band = band_for(out_w);
    canvas_ = Canvas(out_w, out_h + band, colors::kWhite);
    area_ = {0, band, out_w, band + out_h};
    transform_ = MapTransform(grid.origin_x_m + c0 * grid.resolution_m, grid.origin_y_m + r1 * grid.resolution_m,
                              -0.5, band - 0.5, ppc / (grid.resolution_m * per));
    for (int r = 0; r < grid.height; ++r) {
      for (int c = 0; c < grid.width; ++c) {
        const int v = cell(c, r);
        if (v < -1 || v > 100) ++invalid_cells_;
      }
    }
    // One colour per cell value (-128..127), then whole pixel rows at a time.
    Color lut[256];
    for (int v = -128; v < 128; ++v) {
      lut[v + 128] = v < 0 || v > 100 ? style_.unknown : lerp(style_.free, style_.occupied, v / 100.0);
    }
    std::vector<Color> row_px(static_cast<std::size_t>(out_w));
    for (int oy = 0; oy < out_h; ++oy) {
      if (per == 1 && oy % ppc != 0) {  // same cells as the row above
        std::copy_n(canvas_.data() + static_cast<std::size_t>(band + oy - 1) * out_w * 4, static_cast<std::size_t>(out_w) * 4,
                    canvas_.data() + static_cast<std::size_t>(band + oy) * out_w * 4);
        continue;
      }
      for (int ox = 0; ox < out_w; ++ox) {
        int v = -1;
        if (per == 1) {
          v = cell(c0 + ox / ppc, r1 - 1 - oy / ppc);
        } else {  // the most occupied known cell of the block
          for (int r = r1 - 1 - oy * per; r > std::max(r1 - 1 - (oy + 1) * per, r0 - 1); --r) {
            for (int c = c0 + ox * per; c < std::min(c0 + (ox + 1) * per, c1); ++c) {
              const int cv = cell(c, r);
              if (cv >= 0 && cv <= 100) v = std::max(v, cv);
            }
          }
        }
        row_px[static_cast<std::size_t>(ox)] = lut[v + 128];
      }
      std::uint8_t* dst = canvas_.data() + static_cast<std::size_t>(band + oy) * out_w * 4;
      for (const Color& px : row_px) *dst++ = px.r, *dst++ = px.g, *dst++ = px.b, *dst++ = px.a;
    }
  }
  if (band > 0) {
    const int s = text_scale(canvas_.width());
    draw_text(canvas_, {canvas_.width() / 2.0, 7.0 * s}, style_.title,
              label_style(s, HAlign::kCenter, VAlign::kTop, true));
  }
}

void MapImage::add_legend(std::string label, Color color, Kind kind, double width) {
  if (label.empty()) return;
  for (const auto& e : legend_) {
    if (e.label == label && e.color == color && e.kind == kind) return;
  }
  legend_.push_back({std::move(label), color, kind, width});
}

MapImage& MapImage::trajectory(std::span<const Point> world_m, std::string label, Color color, double width_px) {
  std::vector<Point> px;
  px.reserve(world_m.size());
  for (const Point& p : world_m) px.push_back(transform_.to_pixel(p));
  canvas_.set_clip(area_);
  canvas_.polyline(px, color, width_px);
  canvas_.reset_clip();
  add_legend(std::move(label), color, Kind::kLine, width_px);
  return *this;
}

MapImage& MapImage::points(std::span<const Point> world_m, std::string label, Color color, double size_px) {
  canvas_.set_clip(area_);
  for (const Point& p : world_m) canvas_.marker(transform_.to_pixel(p), Marker::kCircle, size_px, color);
  canvas_.reset_clip();
  add_legend(std::move(label), color, Kind::kDots, size_px);
  return *this;
}

void MapImage::arrow(Canvas& c, Point tail, double yaw, double length, Color color) const {
  if (!std::isfinite(yaw) || !std::isfinite(tail.x) || !std::isfinite(tail.y)) return;
  const double dx = std::cos(yaw), dy = -std::sin(yaw);  // pixel y points down
  const double head = std::max(6.0, length * 0.45);
  const Point tip{tail.x + dx * length, tail.y + dy * length};
  const Point base{tip.x - dx * head, tip.y - dy * head};
  c.line(tail, base, color, std::max(1.5, length / 8.0));
  const Point tri[3] = {tip, {base.x - dy * head * 0.6, base.y + dx * head * 0.6},
                        {base.x + dy * head * 0.6, base.y - dx * head * 0.6}};
  c.fill_convex_polygon(tri, color);
}

MapImage& MapImage::pose(double x_m, double y_m, double yaw_rad, Color color, double length_px, std::string label) {
  canvas_.set_clip(area_);
  arrow(canvas_, transform_.to_pixel(x_m, y_m), yaw_rad, length_px, color);
  canvas_.reset_clip();
  add_legend(std::move(label), color, Kind::kArrow, length_px);
  return *this;
}

MapImage& MapImage::segment(Point a_m, Point b_m, Color color, double width_px, bool dashed, std::string label) {
  const Point seg[2] = {transform_.to_pixel(a_m), transform_.to_pixel(b_m)};
  canvas_.set_clip(area_);
  if (dashed) {
    canvas_.dashed_polyline(seg, color, width_px, 5.0, 3.0);
  } else {
    canvas_.polyline(seg, color, width_px);
  }
  canvas_.reset_clip();
  add_legend(std::move(label), color, dashed ? Kind::kDashed : Kind::kLine, width_px);
  return *this;
}

Canvas MapImage::render() const {
  Canvas c = canvas_;
  const int s = text_scale(c.width());
  const int line = text_size("Ag", s).height, pad = 5 * s, inset = 8 * s;
  const Color box_fill = colors::kWhite.with_alpha(0.85), box_edge = Color::hex(0x9a9a9a);
  if (style_.scale_bar && valid_ && area_.width() > 60 * s && area_.height() > 40 * s) {
    const double px_per_m = transform_.px_per_m();
    const double metres = nice_length(std::clamp(area_.width() / 5.0, 40.0 * s, 200.0 * s) / px_per_m);
    const int len = static_cast<int>(std::lround(metres * px_per_m));
    char label[32];
    if (metres >= 1.0) {
      std::snprintf(label, sizeof(label), "%g m", metres);
    } else {
      std::snprintf(label, sizeof(label), "%g cm", metres * 100.0);
    }
    const int w = std::max(len, text_size(label, s).width) + 2 * pad;
    const int h = line + 3 * pad + 4 * s;
    const PixelRect box{area_.x0 + inset, area_.y1 - inset - h, area_.x0 + inset + w, area_.y1 - inset};
    c.fill_rect(box, box_fill);
    c.stroke_rect(box, box_edge);
    const int bx = box.x0 + (w - len) / 2, by = box.y1 - pad - 4 * s;
    c.fill_rect({bx, by, bx + len, by + 3 * s}, kTextColor);
    c.fill_rect({bx, by - 3 * s, bx + s, by + 3 * s}, kTextColor);
    c.fill_rect({bx + len - s, by - 3 * s, bx + len, by + 3 * s}, kTextColor);
    draw_text(c, {(box.x0 + box.x1) / 2.0, double(box.y0 + pad)}, label,
              label_style(s, HAlign::kCenter, VAlign::kTop));
  }
  if (style_.legend && !legend_.empty()) {
    const int sample = 22 * s, row = line + 5 * s;
    int label_w = 0;
    for (const auto& e : legend_) label_w = std::max(label_w, text_size(e.label, s).width);
    const int w = 3 * pad + sample + label_w, h = 2 * pad + row * static_cast<int>(legend_.size()) - 5 * s;
    const PixelRect box{area_.x1 - inset - w, area_.y0 + inset, area_.x1 - inset, area_.y0 + inset + h};
    c.fill_rect(box, box_fill);
    c.stroke_rect(box, box_edge);
    for (std::size_t k = 0; k < legend_.size(); ++k) {
      const auto& e = legend_[k];
      const double cy = box.y0 + pad + static_cast<double>(k) * row + line / 2.0;
      const double x0 = box.x0 + pad, x1 = x0 + sample;
      const Point seg[2] = {{x0, cy}, {x1, cy}};
      switch (e.kind) {
        case Kind::kLine: c.polyline(seg, e.color, std::max(e.width, 1.5)); break;
        case Kind::kDashed: c.dashed_polyline(seg, e.color, std::max(e.width, 1.5), 5.0, 3.0); break;
        case Kind::kDots:
          for (int d = 0; d < 3; ++d) c.marker({x0 + 4 + d * (sample - 8) / 2.0, cy}, Marker::kCircle, 4.0, e.color);
          break;
        case Kind::kArrow: arrow(c, {x0 + 2, cy}, 0.0, sample - 4, e.color); break;
      }
      draw_text(c, {x1 + pad, cy}, e.label, label_style(s, HAlign::kLeft, VAlign::kMiddle));
    }
  }
  return c;
}

PngStatus MapImage::save_png(const std::string& path) const { return write_png(path, render()); }

}  // namespace flydar::plot
