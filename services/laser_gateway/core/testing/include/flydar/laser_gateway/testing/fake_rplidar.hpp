#pragma once
// Test support: frame encoders and a transport-free emulated RPLIDAR. Written from the protocol
// description in frames.hpp; used by the gateway's tests and benchmarks only.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "flydar/laser_gateway/frames.hpp"
#include "flydar/laser_gateway/protocol.hpp"

namespace flydar::laser::testing {

// A standard node: quality 0..63, angle in degrees, distance in mm (0 = no return).
std::vector<std::uint8_t> encode_standard_node(bool start, std::uint8_t quality, double angle_deg, double distance_mm);
// Variable bit scale code of a distance in mm (rounded down to the code's step).
std::uint32_t encode_varbitscale(std::uint32_t mm);
// Capsules. `distances_mm` holds samples_per_frame(format) distances (0 = no return); the ultra
// encoder also needs the first distance of the next capsule (its last sample is predicted from it).
// An ultra prediction beyond 10 bits of its base's scale is sent as "invalid" (decoded as no return).
std::vector<std::uint8_t> encode_capsule(FrameFormat format, double start_angle_deg, bool start_flag,
                                         std::span<const std::uint32_t> distances_mm, std::uint32_t next_first_mm = 0);
// A descriptor and its payload (for a measurement type: the stream's descriptor alone).
std::vector<std::uint8_t> response(AnswerType type, std::span<const std::uint8_t> payload);

// An emulated device: answers requests, then streams frames of the format its scan request
// selects (SCAN: standard; EXPRESS_SCAN mode 0: legacy capsules; other modes: `express_format`).
class FakeRplidar {
 public:
  struct Options {
    FrameFormat express_format = FrameFormat::CapsuleUltra;
    HealthStatus health = HealthStatus::Good;
    std::uint16_t health_error_code = 0;
    bool answers = true;            // false: a device that ignores every request
    bool answers_sample_rate = true;
    double head_deg_per_sample = 0.0225;  // device angle advance per sample (360 deg / 16000)
  };
  FakeRplidar();
  explicit FakeRplidar(const Options& options);

  // Distance in mm of the sample with device index i (default: default_distance_mm).
  std::function<std::uint32_t(std::uint64_t)> distance_mm;
  // A triangle wave between 1 and 4 m (every ultra prediction representable), no return at i % 96 == 50.
  static std::uint32_t default_distance_mm(std::uint64_t i);

  // Bytes from the host.
  void receive(std::span<const std::uint8_t> bytes);
  // Appends the next `frames` measurement frames to the output (if scanning).
  void stream_frames(std::size_t frames);
  std::vector<std::uint8_t> take_tx();

  bool scanning() const { return format_.has_value(); }
  std::optional<FrameFormat> format() const { return format_; }
  std::uint64_t next_index() const { return index_; }
  std::vector<std::uint8_t> commands() const { return commands_; }  // every command byte received
  Options& options() { return options_; }

 private:
  void handle(std::uint8_t cmd, std::span<const std::uint8_t> payload);
  std::uint32_t distance(std::uint64_t i) const;

  Options options_;
  std::vector<std::uint8_t> rx_;
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> commands_;
  std::optional<FrameFormat> format_;
  bool first_frame_ = true;
  std::uint64_t index_ = 0;
};

}  // namespace flydar::laser::testing
