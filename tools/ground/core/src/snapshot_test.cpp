#include "flydar/ground/snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "flydar/map/map_io.hpp"

namespace flydar::ground {
namespace fs = std::filesystem;

namespace {
std::string fresh_dir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("flydar-ground-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

OccupancyMap room() {
  // 40 x 30 cells of 0.1 m, origin (-2, -1.5): free inside, walls round the edge, unknown corner.
  OccupancyMap m = OccupancyMap::filled(40, 30, 0.1, OccupancyMap::kFree, {-2.0, -1.5, 0.0});
  for (int c = 0; c < 40; ++c) {
    m.set(c, 0, OccupancyMap::kOccupied);
    m.set(c, 29, OccupancyMap::kOccupied);
  }
  for (int r = 0; r < 30; ++r) {
    m.set(0, r, OccupancyMap::kOccupied);
    m.set(39, r, OccupancyMap::kOccupied);
  }
  for (int r = 20; r < 29; ++r) {
    for (int c = 30; c < 39; ++c) m.set(c, r, OccupancyMap::kUnknown);
  }
  return m;
}

std::vector<PoseSample> square_path() {
  std::vector<PoseSample> t;
  for (int i = 0; i < 40; ++i) {
    PoseSample p;
    p.stamp_ns = 1'765'000'000'000'000'000 + std::int64_t{i} * 150'000'000 + 7;
    const double s = i / 10.0;
    p.x_m = -1.0 + (i < 10 ? s : 1.0);
    p.y_m = -0.5 + (i < 10 ? 0.0 : (i - 10) / 30.0);
    p.yaw_rad = 0.1 * i - 1.0;
    t.push_back(p);
  }
  return t;
}
}  // namespace

TEST(Snapshot, MapFilesParseBackToTheSameMap) {
  const std::string dir = fresh_dir("map");
  const OccupancyMap map = room();
  const auto files = write_snapshot(dir, "snap", &map, square_path());
  EXPECT_EQ(files.map_yaml, dir + "/snap_map.yaml");
  MapMetadata md;
  const OccupancyMap back = load_map(files.map_yaml, &md);
  EXPECT_EQ(back.width, map.width);
  EXPECT_EQ(back.height, map.height);
  EXPECT_DOUBLE_EQ(back.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(back.origin.x_m, -2.0);
  EXPECT_DOUBLE_EQ(back.origin.y_m, -1.5);
  EXPECT_EQ(back.cells, map.cells);  // trinary map: exact round trip
  EXPECT_EQ(md.image, "snap_map.pgm");
  fs::remove_all(dir);
}

TEST(Snapshot, TrajectoryParsesBackAsTum) {
  const std::string dir = fresh_dir("tum");
  const auto path = square_path();
  const auto files = write_snapshot(dir, "run", nullptr, path);
  EXPECT_TRUE(files.map_yaml.empty());
  const auto tum = read_tum(files.trajectory_tum);
  ASSERT_EQ(tum.size(), path.size());
  for (std::size_t i = 0; i < tum.size(); ++i) {
    EXPECT_NEAR(tum[i].t_s, static_cast<double>(path[i].stamp_ns) * 1e-9, 1e-6);
    EXPECT_NEAR(tum[i].x, path[i].x_m, 1e-6);
    EXPECT_NEAR(tum[i].y, path[i].y_m, 1e-6);
    EXPECT_EQ(tum[i].z, 0.0);
    EXPECT_NEAR(2 * std::atan2(tum[i].qz, tum[i].qw), path[i].yaw_rad, 1e-8);
    EXPECT_NEAR(tum[i].qx * tum[i].qx + tum[i].qy * tum[i].qy + tum[i].qz * tum[i].qz + tum[i].qw * tum[i].qw, 1.0, 1e-8);
  }
  fs::remove_all(dir);
}

TEST(Snapshot, TumReaderNamesTheBadLine) {
  const std::string dir = fresh_dir("badtum");
  fs::create_directories(dir);
  const std::string file = dir + "/bad.tum";
  {
    std::ofstream f(file);
    f << "# comment\n1 2 3 4 0 0 0 1\n\n5 6 7\n";
  }
  try {
    read_tum(file);
    ADD_FAILURE() << "no error for a short line";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum:4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_tum(dir + "/missing.tum"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Snapshot, PictureShowsTheTrajectoryOnTheMap) {
  const OccupancyMap map = room();
  const auto path = square_path();
  plot::MapImage img = map_picture(map, path, 800);
  ASSERT_TRUE(img.valid());
  EXPECT_EQ(img.map_area().width(), 40 * 8);  // magnified to the target, at most 8 px per cell
  EXPECT_EQ(img.map_area().height(), 30 * 8);
  // A pose in the middle of the path is drawn in the trajectory colour; a free cell far from it
  // stays white, walls black, the unknown corner grey.
  auto at = [&](double x, double y) {
    const auto p = img.transform().to_pixel(x, y);
    return img.canvas().pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  };
  EXPECT_EQ(at(path[5].x_m, path[5].y_m), plot::colors::cycle(1));
  EXPECT_EQ(at(0.0, 0.7), plot::colors::kWhite);
  EXPECT_EQ(at(-1.95, 0.0), plot::colors::kBlack);
  EXPECT_EQ(at(1.15, 0.65), plot::Color::hex(0xcdcdcd));
}

TEST(Snapshot, PngIsWrittenAndReadable) {
  const std::string dir = fresh_dir("png");
  const OccupancyMap map = room();
  const auto files = write_snapshot(dir, "s", &map, square_path());
  plot::Canvas back(0, 0);
  ASSERT_TRUE(plot::read_png(files.map_png, back).ok);
  EXPECT_GE(back.width(), 320);
  EXPECT_GE(back.height(), 240);
  fs::remove_all(dir);
}

TEST(Snapshot, NothingToWriteWritesNothing) {
  const std::string dir = fresh_dir("empty");
  EXPECT_TRUE(write_snapshot(dir, "x", nullptr, {}).empty());
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Snapshot, NamesNeverOverwriteEarlierSnapshots) {
  const std::string dir = fresh_dir("names");
  EXPECT_EQ(unique_snapshot_name(dir, "ground"), "ground");
  write_snapshot(dir, "ground", nullptr, square_path());
  EXPECT_EQ(unique_snapshot_name(dir, "ground"), "ground-2");
  write_snapshot(dir, "ground-2", nullptr, square_path());
  EXPECT_EQ(unique_snapshot_name(dir, "ground"), "ground-3");
  fs::remove_all(dir);
}

TEST(Snapshot, UnwritableFolderIsAClearError) {
  try {
    const OccupancyMap map = room();
    write_snapshot("/proc/flydar-cannot-write-here", "x", &map, {});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/flydar-cannot-write-here"), std::string::npos) << e.what();
  }
}

}  // namespace flydar::ground
