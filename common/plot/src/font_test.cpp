#include "flydar/plot/font.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace flydar::plot {
namespace {

// Ink bounding box and the set of inked pixels of a drawn text.
struct Ink {
  PixelRect box{1 << 20, 1 << 20, -1, -1};
  std::vector<std::uint8_t> bits;
  int count = 0;
};

Ink ink_of(std::string_view s, TextStyle style = {}, Point at = {10, 10}) {
  Canvas c(120, 120);
  draw_text(c, at, s, style);
  Ink ink;
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      const bool on = c.pixel(x, y) != colors::kWhite;
      ink.bits.push_back(on);
      if (!on) continue;
      ++ink.count;
      ink.box.x0 = std::min(ink.box.x0, x), ink.box.y0 = std::min(ink.box.y0, y);
      ink.box.x1 = std::max(ink.box.x1, x + 1), ink.box.y1 = std::max(ink.box.y1, y + 1);
    }
  }
  return ink;
}

TEST(Font, SizesFollowTheGlyphsAndScale) {
  EXPECT_EQ(text_size("").width, 0);
  EXPECT_EQ(text_size("0").width, 5);
  EXPECT_EQ(text_size("00").width, 11);
  EXPECT_EQ(text_size("0", 3).width, 15);
  EXPECT_EQ(text_size("0").height, font::kCellHeight - font::kCapTop);
  EXPECT_EQ(text_size("0\n0").height, text_size("0").height + font::kLineAdvance);
  EXPECT_EQ(text_size("1.5").width, text_size("1").width + text_size(".").width + text_size("5").width + 2);
}

TEST(Font, DigitSitsBetweenCapTopAndBaseline) {
  const Ink ink = ink_of("8");
  EXPECT_EQ(ink.box.y0, 10);                                          // anchor = top of capitals
  EXPECT_EQ(ink.box.y1, 10 + font::kBaseline - font::kCapTop + 1);    // 9 rows tall
  EXPECT_EQ(ink.box.x0, 10);
  EXPECT_EQ(ink.box.x1, 15);
}

TEST(Font, AlignmentMovesTheBox) {
  TextStyle centred;
  centred.halign = HAlign::kCenter;
  centred.valign = VAlign::kMiddle;
  const Ink ink = ink_of("88", centred, {60, 60});
  EXPECT_NEAR((ink.box.x0 + ink.box.x1) / 2.0, 60.0, 1.0);
  EXPECT_NEAR((ink.box.y0 + ink.box.y1) / 2.0, 60.0, 1.0);
  TextStyle right;
  right.halign = HAlign::kRight;
  right.valign = VAlign::kBaseline;
  const Ink r = ink_of("8", right, {60, 60});
  EXPECT_EQ(r.box.x1, 60);
  EXPECT_EQ(r.box.y1, 60);
}

TEST(Font, EveryPrintableGlyphHasDistinctInk) {
  std::set<std::vector<std::uint8_t>> seen;
  for (char ch = 33; ch < 127; ++ch) {
    if (ch == 'O') continue;  // drawn like the digit 0
    const Ink ink = ink_of(std::string(1, ch));
    EXPECT_GT(ink.count, 0) << ch;
    EXPECT_TRUE(seen.insert(ink.bits).second) << "glyph '" << ch << "' looks like another one";
  }
}

TEST(Font, Utf8SymbolsAndUnknownCharacters) {
  const auto question = ink_of("?").bits;
  for (const char* s : {"\u00b0", "\u00b5", "\u00b1", "\u0394", "\u03b1", "\u03c3", "\u03c6", "\u03c8", "\u03c9"}) {
    const Ink ink = ink_of(s);
    EXPECT_GT(ink.count, 0) << s;
    EXPECT_NE(ink.bits, question) << s;
  }
  EXPECT_EQ(ink_of("\u20ac").bits, question);  // euro sign: not in the font
  EXPECT_EQ(ink_of("\xff").bits, question);    // malformed UTF-8
}

TEST(Font, ScaleAndBoldAndVertical) {
  TextStyle big;
  big.scale = 2;
  const Ink two = ink_of("8", big);
  EXPECT_EQ(two.box.width(), 10);
  EXPECT_EQ(two.box.height(), 18);
  TextStyle bold;
  bold.bold = true;
  EXPECT_GT(ink_of("8", bold).count, ink_of("8").count);
  TextStyle up;
  up.vertical = true;
  const Ink v = ink_of("rate (Hz)", up, {20, 100});
  EXPECT_GT(v.box.height(), 3 * v.box.width());
  EXPECT_LE(v.box.y1, 100);  // text runs upwards from the anchor
}

}  // namespace
}  // namespace flydar::plot
