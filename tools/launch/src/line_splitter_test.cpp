#include "flydar/launch/line_splitter.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace flydar::launch {
namespace {

struct Collect {
  std::vector<std::string> lines;
  LineSplitter splitter{[this](std::string_view l) { lines.emplace_back(l); }, 8};
};

TEST(LineSplitter, JoinsChunksIntoLines) {
  Collect c;
  c.splitter.feed("ab");
  c.splitter.feed("c\nde");
  c.splitter.feed("\n\nf");
  EXPECT_EQ(c.lines, (std::vector<std::string>{"abc", "de", ""}));
  c.splitter.flush();
  EXPECT_EQ(c.lines.back(), "f");
  c.splitter.flush();
  EXPECT_EQ(c.lines.size(), 4u);
}

TEST(LineSplitter, DropsCarriageReturnsAndCutsLongLines) {
  Collect c;
  c.splitter.feed("dos\r\n");
  c.splitter.feed("0123456789abcdefXY\n");
  EXPECT_EQ(c.lines, (std::vector<std::string>{"dos", "01234567", "89abcdef", "XY"}));
}

}  // namespace
}  // namespace flydar::launch
