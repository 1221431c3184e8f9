#include "flydar/map/image_io.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_dir.hpp"

namespace flydar {
namespace {

using flydar::testing::TempDir;

TEST(ImageIo, AsciiPgmWithComments) {
  TempDir dir;
  const auto path = dir.write("a.pgm", "P2\n# a comment\n3 2 # trailing comment\n255\n0 10 20\n30 40 255\n");
  const Image im = read_pgm(path);
  ASSERT_EQ(im.width, 3);
  ASSERT_EQ(im.height, 2);
  EXPECT_EQ(im.channels, 1);
  EXPECT_EQ(im.pixels, (std::vector<std::uint8_t>{0, 10, 20, 30, 40, 255}));
}

TEST(ImageIo, BinaryPgmScalesOtherMaxvals) {
  TempDir dir;
  // maxval 15: 15 -> 255, 0 -> 0, 7 -> round(7 * 255 / 15) = 119
  std::string p5 = "P5 2 2 15\n";
  p5 += std::string("\x00\x0F\x07\x0F", 4);
  const Image a = read_pgm(dir.write("a.pgm", p5));
  EXPECT_EQ(a.pixels, (std::vector<std::uint8_t>{0, 255, 119, 255}));
  // 16-bit big-endian samples, maxval 1000: 500 -> 128 (127.5 rounded up), 1000 -> 255
  std::string p16 = "P5\n2 1\n1000\n";
  p16 += std::string("\x01\xF4\x03\xE8", 4);
  const Image b = read_pgm(dir.write("b.pgm", p16));
  EXPECT_EQ(b.pixels, (std::vector<std::uint8_t>{128, 255}));
}

TEST(ImageIo, BadPgmsAreErrorsNamingTheFile) {
  TempDir dir;
  const auto truncated = dir.write("t.pgm", std::string("P5 4 4 255\n") + std::string(10, '\x01'));
  try {
    read_pgm(truncated);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("t.pgm"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }
  EXPECT_THROW(read_pgm(dir.write("m.pgm", "P5 0 4 255\n")), std::runtime_error);
  EXPECT_THROW(read_pgm(dir.write("v.pgm", "P5 1 1 70000\n\x01")), std::runtime_error);
  EXPECT_THROW(read_pgm(dir.write("x.pgm", "P3 1 1 255\n1 2 3")), std::runtime_error);
  EXPECT_THROW(read_image(dir.write("g.bin", "garbage")), std::runtime_error);
  EXPECT_THROW(read_image(dir.file("missing.pgm")), std::runtime_error);
}

TEST(ImageIo, PngRoundTripAllChannelCounts) {
  TempDir dir;
  for (int channels = 1; channels <= 4; ++channels) {
    Image im = Image::make(5, 3, channels);
    for (std::size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = static_cast<std::uint8_t>(i * 37 + 11);
    const auto path = dir.file("c" + std::to_string(channels) + ".png");
    write_png(path, im);
    const Image back = read_image(path);
    EXPECT_EQ(back.width, 5);
    EXPECT_EQ(back.height, 3);
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.pixels, im.pixels) << channels << " channels";
  }
}

TEST(ImageIo, PgmWriteReadRoundTrip) {
  TempDir dir;
  Image im = Image::make(4, 2, 1);
  for (std::size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = static_cast<std::uint8_t>(250 - i * 30);
  write_pgm(dir.file("r.pgm"), im, "hello");
  EXPECT_EQ(read_image(dir.file("r.pgm")).pixels, im.pixels);
  EXPECT_THROW(write_pgm(dir.file("bad.pgm"), Image::make(1, 1, 3)), std::runtime_error);
  EXPECT_THROW(write_png(dir.file("nodir/x.png"), im), std::runtime_error);
}

}  // namespace
}  // namespace flydar
