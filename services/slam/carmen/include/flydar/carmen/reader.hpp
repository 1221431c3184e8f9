#pragma once
// Reader of CARMEN robot logs (text, one message a line, '#' comments; gzip or plain, read through
// zlib): ROBOTLASER1 and FLASER laser messages, and ODOM. Each laser record carries its own beam
// angles (start + i * resolution), maximum range (FLASER carries none: CARMEN's 81.9 m of the SICK
// lasers it was written for) and the sensor's odometry pose at the scan stamp.
//
//   ROBOTLASER1 type start fov res max_range accuracy remission_mode n r1..rn m rem1..remm
//               laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fwd side turn ts host lts
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta ts host lts
//   ODOM x y theta tv rv accel ts host lts
//
// Malformed lines are skipped and counted, never fatal.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flydar::carmen {

struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;
};

struct LaserRecord {
  double stamp_s = 0.0;             // the scan's own timestamp
  std::int64_t stamp_ns = 0;        // the same, ns (exact decimal conversion)
  std::vector<float> ranges_m;
  std::vector<float> angles_rad;    // per beam, in the laser frame
  float range_max_m = 0.0f;         // at or beyond: no return
  std::optional<Pose> odometry;     // laser pose in the odometry frame
  std::string kind;                 // "ROBOTLASER1" or "FLASER"
  std::uint64_t line = 0;           // 1-based line number
};

struct ReaderCounters {
  std::uint64_t lines = 0;
  std::uint64_t comments = 0;
  std::uint64_t lasers = 0;
  std::uint64_t odometry = 0;
  std::uint64_t other = 0;       // messages of other types (ignored)
  std::uint64_t malformed = 0;   // laser lines that could not be parsed
};

// Parses one ROBOTLASER1 or FLASER line; nullopt if malformed or of another type.
std::optional<LaserRecord> parse_laser_line(const std::string& line);
// Decimal timestamp text -> ns, without going through double ("976052905.167303").
std::optional<std::int64_t> parse_stamp_ns(const std::string& text);

class Reader {
 public:
  // Throws std::runtime_error if the file cannot be opened.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Next laser record; false at the end of the file.
  bool next(LaserRecord& out);
  const ReaderCounters& counters() const { return counters_; }
  // Fraction of the file consumed so far (compressed bytes), for progress bars.
  double progress() const;

 private:
  bool read_line(std::string& line);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ReaderCounters counters_;
};

// Reads every laser record of a file (throws std::runtime_error if it cannot be opened).
std::vector<LaserRecord> read_all(const std::string& path, ReaderCounters* counters = nullptr);

}  // namespace flydar::carmen
