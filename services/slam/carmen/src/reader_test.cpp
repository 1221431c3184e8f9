#include "flydar/carmen/reader.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace flydar::carmen {
namespace {

const char* kRobotLaser =
    "ROBOTLASER1 0 -1.570796 3.159144 0.017551 80.000 0.01 0 3 1.070 80.000 2.5 0 0.1 0.2 0.3 0.1 0.2 0.3 0 0 0 "
    "0 0 976052857.337530 nohost 976052857.337530";
const char* kFlaser = "FLASER 3 1.40 81.91 1.39 5.0 6.0 0.5 5.1 6.1 0.6 1134864629.895182 nohost 1134864629.9";

TEST(CarmenReader, ParsesRobotLaser1) {
  auto r = parse_laser_line(kRobotLaser);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, "ROBOTLASER1");
  ASSERT_EQ(r->ranges_m.size(), 3u);
  EXPECT_FLOAT_EQ(r->ranges_m[1], 80.0f);
  EXPECT_NEAR(r->angles_rad[0], -1.570796, 1e-6);
  EXPECT_NEAR(r->angles_rad[2], -1.570796 + 2 * 0.017551, 1e-6);
  EXPECT_FLOAT_EQ(r->range_max_m, 80.0f);
  EXPECT_EQ(r->stamp_ns, 976052857337530000LL);
  ASSERT_TRUE(r->odometry);
  EXPECT_DOUBLE_EQ(r->odometry->x, 0.1);
  EXPECT_DOUBLE_EQ(r->odometry->theta, 0.3);
}

TEST(CarmenReader, ParsesFlaserWithCarmenConventions) {
  auto r = parse_laser_line(kFlaser);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->ranges_m.size(), 3u);
  EXPECT_NEAR(r->angles_rad[0], -M_PI / 2, 1e-6);
  EXPECT_NEAR(r->angles_rad[2], M_PI / 2, 1e-6);  // odd count: first and last beam at +-90 deg
  EXPECT_FLOAT_EQ(r->range_max_m, 81.9f);
  EXPECT_DOUBLE_EQ(r->odometry->x, 5.0);
  EXPECT_EQ(r->stamp_ns, 1134864629895182000LL);
}

TEST(CarmenReader, RejectsMalformedLines) {
  EXPECT_FALSE(parse_laser_line("ROBOTLASER1 0 -1.5 3.1 0.01 80 0.01 0 5 1 2 3"));  // truncated
  EXPECT_FALSE(parse_laser_line("FLASER x 1 2"));
  EXPECT_FALSE(parse_laser_line("FLASER 2 1.0 abc 0 0 0 0 0 0 1.0 h 1.0"));
  EXPECT_FALSE(parse_laser_line("ODOM 0 0 0 0 0 0 1.0 h 1.0"));
  EXPECT_FALSE(parse_laser_line(""));
  EXPECT_FALSE(parse_stamp_ns("-3.2"));
  EXPECT_EQ(*parse_stamp_ns("12.5"), 12'500'000'000LL);
  // Found by fuzz-carmen-reader: seconds * 1e9 overflowed int64 (undefined behaviour).
  EXPECT_FALSE(parse_stamp_ns("5555555555555555555."));
  EXPECT_FALSE(parse_stamp_ns("9223372037.0"));
  EXPECT_EQ(*parse_stamp_ns("9223372035.5"), 9'223'372'035'500'000'000LL);
}

TEST(CarmenReader, ReadsGzipAndCountsEveryKindOfLine) {
  const auto path = (std::filesystem::temp_directory_path() / "flydar_carmen_test.clf.gz").string();
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_TRUE(f);
  const std::string text = std::string("# comment\nODOM 0 0 0 0 0 0 1.0 nohost 1.0\n") + kRobotLaser +
                           "\nROBOTLASER1 garbage\nPARAM x y\n" + kFlaser + "\n";
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
  ReaderCounters c;
  const auto records = read_all(path, &c);
  std::filesystem::remove(path);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].line, 3u);
  EXPECT_EQ(records[1].kind, "FLASER");
  EXPECT_EQ(c.comments, 1u);
  EXPECT_EQ(c.odometry, 1u);
  EXPECT_EQ(c.malformed, 1u);
  EXPECT_EQ(c.other, 1u);
}

TEST(CarmenReader, ReadsPlainText) {
  const auto path = (std::filesystem::temp_directory_path() / "flydar_carmen_test.clf").string();
  std::ofstream(path) << kFlaser << "\n" << kFlaser;  // last line without newline
  const auto records = read_all(path);
  std::filesystem::remove(path);
  EXPECT_EQ(records.size(), 2u);
}

TEST(CarmenReader, MissingFileThrows) {
  EXPECT_THROW(Reader("/nonexistent/log.clf.gz"), std::runtime_error);
}

}  // namespace
}  // namespace flydar::carmen
