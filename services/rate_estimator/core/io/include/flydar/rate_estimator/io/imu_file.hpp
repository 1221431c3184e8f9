#pragma once
// Reads IMU samples for the rate estimator from a file, whatever it holds:
//   - a QGroundControl telemetry log (.tlog, or content: 8-byte big-endian stamps + frames):
//     the stamps are the arrival times the clock mapping uses;
//   - a raw MAVLink byte stream (anything starting with a MAVLink start marker): no arrival
//     times, so samples are stamped with the autopilot's own clock;
//   - an IMU CSV (.csv, see imu_csv.hpp).
// MAVLink goes through the IMU gateway's own parser and sample builder (the same code as live).
#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "flydar/imu_gateway/imu_sample.hpp"
#include "flydar/imu_gateway/parser.hpp"
#include "flydar/imu_gateway/sample_builder.hpp"
#include "flydar/imu_gateway/tlog.hpp"
#include "flydar/rate_estimator/io/imu_csv.hpp"
#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate::io {

enum class ImuFileFormat { Tlog, RawMavlink, Csv };
const char* to_string(ImuFileFormat f);

// The pure conversion the live node uses too.
ImuInput to_input(const imu::ImuSample& s);

class ImuFileReader {
 public:
  // Throws std::runtime_error if the file cannot be opened or its format recognised.
  explicit ImuFileReader(const std::string& path, const imu::SampleBuilderConfig& gateway = {});
  std::optional<ImuInput> next();
  ImuFileFormat format() const { return format_; }
  std::uint64_t bytes_total() const { return size_; }
  std::uint64_t bytes_read();
  // Everything counted on the way (parser, sample builder, CSV lines).
  std::map<std::string, std::uint64_t> counters() const;

 private:
  bool refill();
  std::ifstream in_;
  ImuFileFormat format_;
  std::uint64_t size_ = 0;
  std::unique_ptr<mavlink::TlogReader> tlog_;
  std::unique_ptr<ImuCsvReader> csv_;
  mavlink::Parser parser_;
  imu::SampleBuilder builder_;
  std::vector<ImuInput> pending_;
  std::size_t pending_pos_ = 0;
  bool eof_ = false;
};

}  // namespace flydar::rate::io
