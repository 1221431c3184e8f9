#include "flydar/map/map_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "flydar/common/config.hpp"
#include "test_dir.hpp"

namespace flydar {
namespace {

using flydar::testing::TempDir;

// 3 x 2 image, top row first: [0 254 205] over [100 128 255].
std::string small_pgm() { return "P2\n3 2\n255\n0 254 205\n100 128 255\n"; }

std::string yaml(const std::string& extra, const std::string& image = "m.pgm") {
  return "image: " + image + "\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\n" + extra;
}

TEST(LoadMap, TrinaryFollowsThresholdsAndFlipsRows) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  MapMetadata md;
  const OccupancyMap m = load_map(dir.write("m.yaml", yaml("negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")), &md);
  ASSERT_EQ(m.width, 3);
  ASSERT_EQ(m.height, 2);
  EXPECT_DOUBLE_EQ(m.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(m.origin.x_m, -1.0);
  EXPECT_DOUBLE_EQ(m.origin.y_m, 2.0);
  // p = (255 - c) / 255: 100 -> 0.608 and 128 -> 0.498 and 205 -> 0.19608 are between the thresholds.
  // Row 0 is the image's bottom row.
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{-1, -1, 0, 100, 0, -1}));
  EXPECT_EQ(md.image, "m.pgm");
  EXPECT_EQ(md.mode, MapMode::Trinary);
}

TEST(LoadMap, ScaleModeInterpolatesBetweenThresholds) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  const OccupancyMap m = load_map(dir.write("m.yaml", yaml("mode: scale\n")));
  // 100: 1 + trunc(98 * (0.607843 - 0.196) / 0.454) = 89; 128: 1 + trunc(65.2) = 66; 205: 1 + trunc(0.017) = 1
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{89, 66, 0, 100, 0, 1}));
}

TEST(LoadMap, NegateInvertsColours) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  const OccupancyMap m = load_map(dir.write("m.yaml", yaml("negate: 1\n")));
  EXPECT_EQ(m.cells, (std::vector<std::int8_t>{-1, -1, 100, 0, 100, 100}));
  const OccupancyMap b = load_map(dir.write("b.yaml", yaml("negate: true\n")));
  EXPECT_EQ(b.cells, m.cells);
}

TEST(LoadMap, PngAlphaRules) {
  TempDir dir;
  // A = grey 128 transparent, B = black opaque, C = grey 128 opaque.
  Image im = Image::make(3, 1, 4);
  const std::uint8_t px[12] = {128, 128, 128, 0, 0, 0, 0, 255, 128, 128, 128, 255};
  std::copy(px, px + 12, im.pixels.begin());
  write_png(dir.file("m.png"), im);
  // Scale: colour channels only; a transparent pixel between the thresholds is unknown.
  EXPECT_EQ(load_map(dir.write("s.yaml", yaml("mode: scale\n", "m.png"))).cells, (std::vector<std::int8_t>{-1, 100, 66}));
  // Trinary: alpha is averaged in: A -> 96 (p 0.62), B -> 63.75 (p 0.75), C -> 159.75 (p 0.37).
  EXPECT_EQ(load_map(dir.write("t.yaml", yaml("", "m.png"))).cells, (std::vector<std::int8_t>{-1, 100, -1}));
}

TEST(LoadMap, ErrorsNameFileAndKey) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  auto expect_error = [&](const std::string& text, const std::string& key) {
    const auto path = dir.write("e.yaml", text);
    try {
      load_map(path);
      ADD_FAILURE() << "no error for key " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find("e.yaml"), std::string::npos) << e.what();
    }
  };
  expect_error("resolution: 0.1\norigin: [0, 0, 0]\n", "image");
  expect_error("image: m.pgm\norigin: [0, 0, 0]\n", "resolution");
  expect_error(yaml("colour: red\n"), "colour");
  expect_error("image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n", "origin");
  expect_error("image: m.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n", "resolution");
  expect_error(yaml("free_thresh: 0.7\n"), "free_thresh");
  expect_error(yaml("occupied_thresh: 1.5\n"), "occupied_thresh");
  expect_error(yaml("negate: 2\n"), "negate");
  expect_error(yaml("mode: fancy\n"), "mode");
  expect_error(yaml("", "missing.pgm"), "image");
  dir.write("bad.pgm", "P5 9 9 255\n\x01\x02");
  expect_error(yaml("", "bad.pgm"), "image");
  EXPECT_THROW(load_map(dir.file("nothing.yaml")), ConfigError);
}

TEST(SaveMap, WritesMapSaverFilesThatLoadBack) {
  TempDir dir;
  OccupancyMap m = OccupancyMap::filled(7, 4, 0.05, OccupancyMap::kUnknown, MapOrigin{-1.5, 2.0, 0.0});
  const std::int8_t values[] = {0, 10, 25, 26, 64, 65, 100, -1};
  for (std::size_t i = 0; i < m.cells.size(); ++i) m.cells[i] = values[i % 8];
  save_map(m, dir.file("m"));

  std::ifstream yin(dir.file("m.yaml"));
  std::stringstream ys;
  ys << yin.rdbuf();
  EXPECT_EQ(ys.str(),
            "image: m.pgm\nresolution: 0.050000\norigin: [-1.500000, 2.000000, 0.000000]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n\n");
  const Image pgm = read_pgm(dir.file("m.pgm"));
  EXPECT_EQ(pgm.width, 7);
  EXPECT_EQ(pgm.height, 4);
  // Cell (0, 0) (value 0, free) is the bottom-left pixel.
  EXPECT_EQ(*pgm.pixel(0, 3), 254);

  const OccupancyMap back = load_map(dir.file("m.yaml"));
  ASSERT_EQ(back.cells.size(), m.cells.size());
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    const int v = m.cells[i];
    const int expected = (v >= 0 && v <= 25) ? 0 : (v >= 65 ? 100 : -1);
    EXPECT_EQ(back.cells[i], expected) << "cell " << i << " value " << v;
  }
  EXPECT_DOUBLE_EQ(back.origin.x_m, -1.5);
  EXPECT_THROW(save_map(OccupancyMap{}, dir.file("empty")), std::runtime_error);
}

}  // namespace
}  // namespace flydar
