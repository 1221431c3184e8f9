#pragma once
// Text with the built-in bitmap font: a 5 x 13 px glyph per character (capitals 9 px tall, 2 px
// descenders), drawn in proportional spacing (digits keep one width so numbers line up), scalable
// by integer factors, optionally bold (strokes one device pixel wider) or vertical (turned 90
// degrees counter-clockwise, reading bottom to top, for y-axis labels). Covers printable ASCII plus
// the symbols axis labels need: degree, micro, plus-minus and the Greek alpha, delta, sigma, phi,
// psi, omega (UTF-8 input). Anything else is drawn as '?'. '\n' starts a new line.
//
// The glyphs are original artwork drawn for this project (src/font.cpp), free to reuse.
#include <string_view>

#include "flydar/plot/canvas.hpp"

namespace flydar::plot {

enum class HAlign { kLeft, kCenter, kRight };
// Vertical placement of the anchor: kTop = top of the capitals, kMiddle = middle of the capitals
// (centre of a digit), kBaseline = bottom of the capitals, kBottom = bottom of the descenders.
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

struct TextStyle {
  Color color = colors::kBlack;
  int scale = 1;      // integer magnification, >= 1
  bool bold = false;
  bool vertical = false;
  HAlign halign = HAlign::kLeft;
  VAlign valign = VAlign::kTop;
};

struct TextSize {
  int width = 0;   // px along the text
  int height = 0;  // px across: from the top of the capitals to the bottom of the descenders
};

namespace font {
constexpr int kCellHeight = 13;  // rows per glyph
constexpr int kCapTop = 2;       // first row of the capitals
constexpr int kBaseline = 10;    // last row of the capitals
constexpr int kLineAdvance = 15; // rows from one line to the next (scale 1)
}  // namespace font

// Size of the text's box as draw_text lays it out (unrotated: width along the text).
TextSize text_size(std::string_view utf8, int scale = 1, bool bold = false);

// Draws `utf8` anchored at `anchor` per the style's alignment; returns the box it covers (for a
// vertical text, the rotated box).
PixelRect draw_text(Canvas& canvas, Point anchor, std::string_view utf8, const TextStyle& style = {});

}  // namespace flydar::plot
