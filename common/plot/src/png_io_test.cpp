#include "flydar/plot/png_io.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace flydar::plot {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::path(FLYDAR_BINARY_DIR) / "test-output" / "plot";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

Canvas pattern(bool with_alpha) {
  Canvas c(7, 5);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      c.set_pixel(x, y, {static_cast<std::uint8_t>(x * 36), static_cast<std::uint8_t>(y * 60),
                         static_cast<std::uint8_t>(255 - x * y), static_cast<std::uint8_t>(with_alpha ? 40 * y + 10 : 255)});
    }
  }
  return c;
}

void expect_same(const Canvas& a, const Canvas& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.pixel(x, y), b.pixel(x, y)) << x << "," << y;
  }
}

TEST(PngIo, RoundTripKeepsEveryPixel) {
  for (bool alpha : {false, true}) {
    const Canvas original = pattern(alpha);
    const std::string path = temp_path(alpha ? "roundtrip_rgba.png" : "roundtrip_rgb.png");
    const PngStatus written = write_png(path, original);
    ASSERT_TRUE(written) << written.error;
    Canvas back;
    const PngStatus read = read_png(path, back);
    ASSERT_TRUE(read) << read.error;
    expect_same(original, back);
  }
}

TEST(PngIo, ReadsGreyImagesAsOpaqueRgba) {
  const std::string path = temp_path("grey.png");
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = 3;
  image.height = 2;
  image.format = PNG_FORMAT_GRAY;
  const std::uint8_t grey[6] = {0, 100, 200, 255, 50, 7};
  ASSERT_NE(png_image_write_to_file(&image, path.c_str(), 0, grey, 0, nullptr), 0);
  Canvas back;
  ASSERT_TRUE(read_png(path, back));
  ASSERT_EQ(back.width(), 3);
  EXPECT_EQ(back.pixel(1, 0), (Color{100, 100, 100, 255}));
  EXPECT_EQ(back.pixel(2, 1), (Color{7, 7, 7, 255}));
}

TEST(PngIo, ErrorsAreReportedNotThrown) {
  Canvas out(2, 2);
  PngStatus st = read_png(temp_path("does_not_exist.png"), out);
  EXPECT_FALSE(st);
  EXPECT_NE(st.error.find("does_not_exist.png"), std::string::npos);
  EXPECT_EQ(out.width(), 2);  // untouched

  const std::string text = temp_path("not_a_png.png");
  std::ofstream(text) << "hello, this is not an image";
  st = read_png(text, out);
  EXPECT_FALSE(st);
  EXPECT_NE(st.error.find("not a PNG"), std::string::npos);

  // A valid header followed by a cut-off image: libpng fails inside, we get an error back.
  const std::string good = temp_path("to_truncate.png");
  ASSERT_TRUE(write_png(good, pattern(true)));
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = temp_path("truncated.png");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  st = read_png(cut, out);
  EXPECT_FALSE(st);
  EXPECT_NE(st.error.find("truncated.png"), std::string::npos);

  st = write_png("/nonexistent-folder/x.png", out);
  EXPECT_FALSE(st);
  EXPECT_NE(st.error.find("/nonexistent-folder/x.png"), std::string::npos);
  EXPECT_FALSE(write_png(temp_path("empty.png"), Canvas()));
}

}  // namespace
}  // namespace flydar::plot
