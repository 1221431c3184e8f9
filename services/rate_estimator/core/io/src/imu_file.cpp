#include "flydar/rate_estimator/io/imu_file.hpp"

#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace flydar::rate::io {

const char* to_string(ImuFileFormat f) {
  switch (f) {
    case ImuFileFormat::Tlog: return "tlog";
    case ImuFileFormat::RawMavlink: return "raw MAVLink";
    case ImuFileFormat::Csv: return "IMU CSV";
  }
  return "?";
}

ImuInput to_input(const imu::ImuSample& s) {
  ImuInput in;
  in.t_ns = s.stamp_ns;
  in.gyro_z_rad_s = s.gyro.z;
  in.mag_x = s.mag.x;
  in.mag_y = s.mag.y;
  in.mag_z = s.mag.z;
  in.accel_x = s.accel.x;
  in.accel_y = s.accel.y;
  in.accel_z = s.accel.z;
  in.gyro_fresh = (s.fresh & imu::kFreshGyro) != 0;
  in.accel_fresh = (s.fresh & imu::kFreshAccel) != 0;
  in.mag_fresh = (s.fresh & imu::kFreshMag) != 0;
  in.gyro_clipped = (s.gyro_clipping & imu::kClipZ) != 0;
  in.gyro_range_rad_s = s.gyro_range_rad_s;
  return in;
}

namespace {
bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}
}  // namespace

ImuFileReader::ImuFileReader(const std::string& path, const imu::SampleBuilderConfig& gateway)
    : in_(path, std::ios::binary), builder_(gateway) {
  if (!in_) throw std::runtime_error("cannot open " + path);
  std::error_code ec;
  size_ = std::filesystem::file_size(path, ec);
  char head[16] = {};
  in_.read(head, sizeof head);
  const auto got = in_.gcount();
  in_.clear();
  in_.seekg(0);
  const auto b = [&](int i) { return static_cast<std::uint8_t>(head[i]); };
  const bool magic0 = got > 0 && (b(0) == mavlink::kMagicV1 || b(0) == mavlink::kMagicV2);
  const bool magic8 = got > 8 && (b(8) == mavlink::kMagicV1 || b(8) == mavlink::kMagicV2);
  if (ends_with(path, ".csv")) {
    format_ = ImuFileFormat::Csv;
  } else if (ends_with(path, ".tlog") || (!magic0 && magic8)) {
    format_ = ImuFileFormat::Tlog;
  } else if (magic0 || ends_with(path, ".mavlink") || ends_with(path, ".bin")) {
    format_ = ImuFileFormat::RawMavlink;
  } else {
    throw std::runtime_error(path + ": not a MAVLink stream, tlog or IMU CSV");
  }
  if (format_ == ImuFileFormat::Csv) csv_ = std::make_unique<ImuCsvReader>(in_);
  if (format_ == ImuFileFormat::Tlog) tlog_ = std::make_unique<mavlink::TlogReader>(in_);
}

std::uint64_t ImuFileReader::bytes_read() {
  if (eof_) return size_;
  const auto p = in_.tellg();
  return p < 0 ? size_ : static_cast<std::uint64_t>(p);
}

bool ImuFileReader::refill() {
  pending_.clear();
  pending_pos_ = 0;
  auto on_frame = [&](std::optional<std::int64_t> arrival) {
    return [this, arrival](const mavlink::Frame& f) {
      auto r = builder_.add(f, arrival);
      if (r.sample) pending_.push_back(to_input(*r.sample));
    };
  };
  if (format_ == ImuFileFormat::Tlog) {
    auto rec = tlog_->next();
    if (!rec) {
      eof_ = true;
      parser_.flush(on_frame(std::nullopt));
      return !pending_.empty();
    }
    parser_.feed(rec->frame, on_frame(static_cast<std::int64_t>(rec->utc_us) * 1000));
    return true;
  }
  char buf[16384];
  in_.read(buf, sizeof buf);
  const auto n = in_.gcount();
  if (n <= 0) {
    eof_ = true;
    parser_.flush(on_frame(std::nullopt));
    return !pending_.empty();
  }
  parser_.feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(buf), static_cast<std::size_t>(n)),
               on_frame(std::nullopt));
  return true;
}

std::optional<ImuInput> ImuFileReader::next() {
  if (format_ == ImuFileFormat::Csv) {
    auto s = csv_->next();
    if (!s) eof_ = true;
    return s;
  }
  while (pending_pos_ >= pending_.size()) {
    if (eof_ || !refill()) return std::nullopt;
  }
  return pending_[pending_pos_++];
}

std::map<std::string, std::uint64_t> ImuFileReader::counters() const {
  std::map<std::string, std::uint64_t> c;
  if (format_ == ImuFileFormat::Csv) {
    c["csv_bad_lines"] = csv_->bad_lines();
    return c;
  }
  const auto& p = parser_.stats();
  c["frames"] = p.frames;
  c["unknown_frames"] = p.unknown_frames;
  c["bytes_discarded"] = p.bytes_discarded;
  c["crc_errors"] = p.crc_errors;
  c["length_errors"] = p.length_errors;
  c["sequence_gaps"] = p.sequence_gaps;
  for (const auto& [k, v] : builder_.rejections()) c["rejected_" + k] = v;
  for (const auto& [k, v] : builder_.events()) c[k] = v;
  if (tlog_) c["tlog_bytes_skipped"] = tlog_->bytes_skipped();
  return c;
}

}  // namespace flydar::rate::io
