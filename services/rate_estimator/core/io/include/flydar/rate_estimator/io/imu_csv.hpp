#pragma once
// IMU samples as CSV: a header line naming the columns, then one sample per line. Columns are
// found by name, so extra columns are ignored and the order is free:
//   t_s | t_ns          sample instant (host clock), s or ns            (one of them required)
//   gyro_z              rad/s, body FRD                                 (required)
//   mag_x mag_y mag_z   gauss                                           (required)
//   mag_fresh           1 if the magnetometer value is new              (else: new when it changed)
// The simulator's imu.csv names are accepted too: gx gy gz ax ay az mx my mz, fields_updated
// (bits 6-8: magnetometer new) and gyro_clipping (bit 2: z).
//   gyro_x gyro_y accel_x accel_y accel_z   rad/s, m/s^2                (optional)
//   gyro_clipped        1 if the gyro z clipped                         (optional)
//   gyro_range_rad_s                                                    (optional)
// Lines that do not parse are counted and skipped, never fatal.
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate::io {

class ImuCsvReader {
 public:
  // Reads the header; throws std::runtime_error naming the missing column.
  explicit ImuCsvReader(std::istream& in);
  std::optional<ImuInput> next();
  std::uint64_t lines() const { return lines_; }
  std::uint64_t bad_lines() const { return bad_; }

 private:
  std::istream& in_;
  std::vector<std::string> names_;
  int t_s_ = -1, t_ns_ = -1, gz_ = -1, mx_ = -1, my_ = -1, mz_ = -1, fresh_ = -1, ax_ = -1, ay_ = -1, az_ = -1,
      clip_ = -1, range_ = -1, fields_ = -1, clip_bits_ = -1;
  std::uint64_t lines_ = 0, bad_ = 0;
  bool have_prev_mag_ = false;
  double prev_mag_[3] = {0, 0, 0};
};

void write_imu_csv_header(std::ostream& out);
void write_imu_csv_row(std::ostream& out, const ImuInput& s);

}  // namespace flydar::rate::io
