#include "flydar/rate_estimator/io/imu_csv.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "flydar/rate_estimator/io/csv.hpp"

namespace flydar::rate::io {

ImuCsvReader::ImuCsvReader(std::istream& in) : in_(in) {
  std::string header;
  if (!std::getline(in_, header)) throw std::runtime_error("empty IMU CSV (no header line)");
  names_ = split_csv(header);
  auto col = [&](const char* name, const char* alias = nullptr) {
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name || (alias && names_[i] == alias)) return static_cast<int>(i);
    return -1;
  };
  t_s_ = col("t_s");
  t_ns_ = col("t_ns");
  // Aliases: the simulator's imu.csv (gx.., fields_updated, gyro_clipping bit masks).
  gz_ = col("gyro_z", "gz");
  mx_ = col("mag_x", "mx");
  my_ = col("mag_y", "my");
  mz_ = col("mag_z", "mz");
  fresh_ = col("mag_fresh");
  fields_ = col("fields_updated");
  ax_ = col("accel_x", "ax");
  ay_ = col("accel_y", "ay");
  az_ = col("accel_z", "az");
  clip_ = col("gyro_clipped");
  clip_bits_ = col("gyro_clipping");
  range_ = col("gyro_range_rad_s");
  if (t_s_ < 0 && t_ns_ < 0) throw std::runtime_error("IMU CSV has no t_s or t_ns column");
  for (auto [idx, name] : {std::pair{gz_, "gyro_z"}, {mx_, "mag_x"}, {my_, "mag_y"}, {mz_, "mag_z"}}) {
    if (idx < 0) throw std::runtime_error(std::string("IMU CSV has no ") + name + " column");
  }
}

std::optional<ImuInput> ImuCsvReader::next() {
  std::string line;
  std::vector<double> v;
  while (std::getline(in_, line)) {
    ++lines_;
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split_csv(line);
    if (fields.size() < names_.size() || !parse_numbers(fields, v)) {
      ++bad_;
      continue;
    }
    ImuInput s;
    s.t_ns = t_ns_ >= 0 ? static_cast<std::int64_t>(v[static_cast<std::size_t>(t_ns_)])
                        : static_cast<std::int64_t>(std::llround(v[static_cast<std::size_t>(t_s_)] * 1e9));
    auto at = [&](int i, double d = 0.0) { return i >= 0 ? v[static_cast<std::size_t>(i)] : d; };
    s.gyro_z_rad_s = at(gz_);
    s.mag_x = at(mx_);
    s.mag_y = at(my_);
    s.mag_z = at(mz_);
    s.accel_x = at(ax_);
    s.accel_y = at(ay_);
    s.accel_z = at(az_);
    s.accel_fresh = ax_ >= 0 && ay_ >= 0;
    s.gyro_clipped = at(clip_) != 0.0 || (clip_bits_ >= 0 && (static_cast<int>(at(clip_bits_)) & 0x04) != 0);
    s.gyro_range_rad_s = at(range_);
    if (fresh_ >= 0) {
      s.mag_fresh = at(fresh_) != 0.0;
    } else if (fields_ >= 0) {
      s.mag_fresh = (static_cast<int>(at(fields_)) & 0x01C0) != 0;
    } else {
      s.mag_fresh = !have_prev_mag_ || s.mag_x != prev_mag_[0] || s.mag_y != prev_mag_[1] || s.mag_z != prev_mag_[2];
    }
    have_prev_mag_ = true;
    prev_mag_[0] = s.mag_x;
    prev_mag_[1] = s.mag_y;
    prev_mag_[2] = s.mag_z;
    return s;
  }
  return std::nullopt;
}

void write_imu_csv_header(std::ostream& out) {
  out << "t_ns,gyro_z,mag_x,mag_y,mag_z,mag_fresh,accel_x,accel_y,accel_z,gyro_clipped,gyro_range_rad_s\n";
}

void write_imu_csv_row(std::ostream& out, const ImuInput& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%lld,%.9g,%.9g,%.9g,%.9g,%d,%.9g,%.9g,%.9g,%d,%.9g\n",
                static_cast<long long>(s.t_ns), s.gyro_z_rad_s, s.mag_x, s.mag_y, s.mag_z, s.mag_fresh ? 1 : 0,
                s.accel_x, s.accel_y, s.accel_z, s.gyro_clipped ? 1 : 0, s.gyro_range_rad_s);
  out << buf;
}

}  // namespace flydar::rate::io
