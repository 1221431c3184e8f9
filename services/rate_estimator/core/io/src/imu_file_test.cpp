#include "flydar/rate_estimator/io/imu_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "flydar/imu_gateway/tlog.hpp"
#include "mavlink_stream.hpp"
#include "synthetic.hpp"

using namespace flydar;
using namespace flydar::rate;

namespace {
std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("flydar_rate_io_" + std::to_string(::getpid()) + "_" + name))
      .string();
}
std::vector<ImuInput> sample_run() {
  rate::testing::SyntheticConfig c;
  c.duration_s = 2.0;
  c.command = {{0.0, 7.0}};
  return rate::testing::generate(c).samples;
}
std::vector<ImuInput> read_all(io::ImuFileReader& r) {
  std::vector<ImuInput> out;
  while (auto s = r.next()) out.push_back(*s);
  return out;
}
}  // namespace

TEST(ImuFile, ReadsATlogUsingItsStampsAsArrivalTimes) {
  const auto samples = sample_run();
  const std::string path = temp("a.tlog");
  {
    std::ofstream f(path, std::ios::binary);
    const auto frames = rate::testing::encode_stream(samples);
    const std::int64_t utc0 = 1'700'000'000'000'000LL;  // us
    for (std::size_t i = 0; i < frames.size(); ++i) {
      // Arrival = measurement + 2 ms on the UTC clock (the autopilot's clock starts at boot);
      // one frame per record.
      std::span<const std::uint8_t> rest(frames[i]);
      while (!rest.empty()) {
        const std::size_t n = mavlink::frame_length(rest);
        ASSERT_GT(n, 0u);
        mavlink::write_tlog_record(f, static_cast<std::uint64_t>(utc0 + samples[i].t_ns / 1000 + 2000), rest.first(n));
        rest = rest.subspan(n);
      }
    }
  }
  io::ImuFileReader r(path);
  EXPECT_EQ(r.format(), io::ImuFileFormat::Tlog);
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), samples.size());
  for (std::size_t i = 0; i < got.size(); i += 37) {
    // Stamps: on the UTC clock, mapped through the constant 2 ms latency (never later than arrival).
    EXPECT_NEAR(static_cast<double>(got[i].t_ns), 1.7e18 + static_cast<double>(samples[i].t_ns) + 2e6, 1e3);
    EXPECT_NEAR(got[i].gyro_z_rad_s, samples[i].gyro_z_rad_s, 1e-5);
    EXPECT_NEAR(got[i].mag_y, samples[i].mag_y, 1e-6);
    EXPECT_EQ(got[i].mag_fresh, samples[i].mag_fresh);
    EXPECT_TRUE(got[i].accel_fresh);
  }
  EXPECT_EQ(r.counters().at("crc_errors"), 0u);
  EXPECT_EQ(r.counters().at("tlog_bytes_skipped"), 0u);
  std::filesystem::remove(path);
}

TEST(ImuFile, ReadsARawStreamWithGarbageOnTheAutopilotClock) {
  const auto samples = sample_run();
  const std::string path = temp("b.mavlink");
  {
    std::ofstream f(path, std::ios::binary);
    const auto frames = rate::testing::encode_stream(samples, {.version = mavlink::Version::V1});
    for (std::size_t i = 0; i < frames.size(); ++i) {
      f.write(reinterpret_cast<const char*>(frames[i].data()), static_cast<std::streamsize>(frames[i].size()));
      if (i % 50 == 0) f.write("\xFD\x10garbage", 9);
    }
  }
  io::ImuFileReader r(path);
  EXPECT_EQ(r.format(), io::ImuFileFormat::RawMavlink);
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), samples.size());
  EXPECT_EQ(got[100].t_ns, samples[100].t_ns / 1000 * 1000);
  EXPECT_GT(r.counters().at("bytes_discarded"), 0u);
  std::filesystem::remove(path);
}

TEST(ImuFile, ReadsAnImuCsvAndCountsBadLines) {
  const auto samples = sample_run();
  const std::string path = temp("c.csv");
  {
    std::ofstream f(path);
    io::write_imu_csv_header(f);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      io::write_imu_csv_row(f, samples[i]);
      if (i == 10) f << "this,is,not,a,number,row,,,,,\n";
    }
  }
  io::ImuFileReader r(path);
  EXPECT_EQ(r.format(), io::ImuFileFormat::Csv);
  const auto got = read_all(r);
  ASSERT_EQ(got.size(), samples.size());
  EXPECT_EQ(got[200].t_ns, samples[200].t_ns);
  EXPECT_NEAR(got[200].mag_x, samples[200].mag_x, 1e-9);
  EXPECT_EQ(got[200].mag_fresh, samples[200].mag_fresh);
  EXPECT_EQ(r.counters().at("csv_bad_lines"), 1u);
  std::filesystem::remove(path);
}

TEST(ImuFile, RejectsWhatItCannotRead) {
  EXPECT_THROW(io::ImuFileReader("/nonexistent/x.tlog"), std::runtime_error);
  const std::string path = temp("d.txt");
  {
    std::ofstream f(path);
    f << "hello world, not telemetry\n";
  }
  EXPECT_THROW(io::ImuFileReader r(path), std::runtime_error);
  const std::string csv = temp("e.csv");
  {
    std::ofstream f(csv);
    f << "time,gz\n1,2\n";
  }
  EXPECT_THROW(io::ImuFileReader r(csv), std::runtime_error);
  std::filesystem::remove(path);
  std::filesystem::remove(csv);
}
