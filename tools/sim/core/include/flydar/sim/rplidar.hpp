#pragma once
// The laser as an RPLIDAR device on a serial line (protocol of Slamtec's RPLIDAR interface
// documents and SDK headers, written here from them):
//   request:  A5 cmd                            (no payload)
//             A5 cmd size payload[size] xor     (cmd | 0x80; xor of every byte before it)
//   response: A5 5A size(30 bits LE) | mode(2 bits) type, then the data; mode 1 = a stream.
// Answers GET_INFO (0x50), GET_HEALTH (0x52), GET_SAMPLERATE (0x59), GET_LIDAR_CONF (0x84: scan
// mode count, us per sample, max distance, answer type, typical mode, name, desired speed),
// GET_ACC_BOARD_FLAG (0xFF); STOP (0x25) and RESET (0x40, with a boot banner); SCAN (0x20) and
// FORCE_SCAN (0x21): 5-byte standard nodes; EXPRESS_SCAN (0x82): legacy express capsules (84 bytes,
// 32 samples) or ultra capsules (132 bytes, 96 samples, variable-bit-scale predictive distances).
// SET_MOTOR_PWM (0xF0) and HQ_MOTOR_SPEED_CTRL (0xA8) are accepted silently.
//
// Throughput is modelled honestly: a 256000-baud 8N1 line carries 25,600 bytes/s, so standard
// nodes (5 bytes) run at 4 kHz, legacy express at 8 kHz and ultra capsules at the full 16 kHz;
// the device takes every k-th laser sample to reach its mode's rate.
#include <array>
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "flydar/common/config.hpp"
#include "flydar/sim/config.hpp"
#include "flydar/sim/types.hpp"

namespace flydar::sim::rplidar {

namespace cmd {
constexpr std::uint8_t kStop = 0x25, kScan = 0x20, kForceScan = 0x21, kReset = 0x40, kGetInfo = 0x50,
                       kGetHealth = 0x52, kGetSampleRate = 0x59, kExpressScan = 0x82, kGetLidarConf = 0x84,
                       kHqMotorSpeed = 0xA8, kSetMotorPwm = 0xF0, kGetAccBoardFlag = 0xFF;
}
namespace ans {
constexpr std::uint8_t kDevInfo = 0x04, kDevHealth = 0x06, kSampleRate = 0x15, kLidarConf = 0x20, kMeasurement = 0x81,
                       kCapsuled = 0x82, kUltraCapsuled = 0x84, kAccBoardFlag = 0xFF;
}

struct ScanModeInfo {
  const char* name;
  double us_per_sample;
  std::uint8_t answer_type;
  double max_distance_m;  // what the mode's encoding can carry
};
// Scan modes this device offers (ids are the GET_LIDAR_CONF / EXPRESS_SCAN working_mode ids).
// Standard nodes carry distance_q2 in 16 bits (16.38 m), legacy cabins 14-bit mm (16.38 m),
// ultra cabins the variable-bit-scale code (28.7 m).
inline constexpr std::array<ScanModeInfo, 4> kScanModes{{{"Standard", 250.0, ans::kMeasurement, 16.0},
                                                          {"Express", 125.0, ans::kCapsuled, 16.0},
                                                          {"Boost", 62.5, ans::kUltraCapsuled, 25.0},
                                                          {"Sensitivity", 62.5, ans::kUltraCapsuled, 25.0}}};

struct DeviceConfig {
  std::uint8_t model = 0x31;               // major 3 = A3 series (SDK: model >> 4)
  std::uint8_t firmware_major = 1, firmware_minor = 29;
  std::uint8_t hardware = 6;
  std::string serial = "FLYDARSIM0000001"; // 16 bytes
  std::uint32_t baud = 256000;             // RPLIDAR A3 default baud rate
  std::uint16_t typical_mode = 3;          // Sensitivity
  double max_distance_m = 25.0;
  bool reset_banner = true;                // a text banner after RESET, as the firmware prints on boot
  double reset_time_s = 0.5;               // unresponsive after RESET (assumed)
  double start_delay_s = 0.002;            // request -> descriptor (assumed)
  std::uint16_t health_status = 0;         // 0 ok, 1 warning, 2 error
  std::uint16_t health_error_code = 0;
  LaserAngleField angle_field = LaserAngleField::Fixed;  // what the nodes' angle field carries (laser.angle_field)
};
void load_device_config(ConfigMap& yaml, DeviceConfig& config);

struct DeviceStats {
  std::uint64_t requests = 0;
  std::uint64_t bad_requests = 0;        // checksum errors, truncated or unknown commands
  std::uint64_t samples_sent = 0;
  std::uint64_t encoding_losses = 0;     // samples sent as "no return" because the encoding could not carry them
  std::uint64_t ignored_bytes = 0;       // bytes outside a request (or during a reset)
};

// The device's protocol state machine. Pure: the caller feeds request bytes and laser samples with
// their times and collects the response bytes (pacing them at the baud rate is the link's job).
class Device {
 public:
  Device(const DeviceConfig& config, double laser_rate_hz);

  // Bytes the host sent, arriving at t_ns.
  void receive(std::span<const std::uint8_t> bytes, std::int64_t t_ns);
  // Every laser sample, in time order (the device keeps what its scan mode needs).
  void on_sample(const LaserSample& s);
  // Lets time pass without samples (ends a reset, sends delayed answers).
  void advance(std::int64_t t_ns);
  // Bytes produced so far (appended to `out`); each chunk is produced at a known instant.
  struct Chunk {
    std::int64_t t_ns;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Chunk> take_output();

  bool scanning() const { return state_ == State::Scanning; }
  int scan_mode() const { return mode_; }          // -1 when idle
  const DeviceStats& stats() const { return stats_; }
  // Starts a scan as if the host had asked (for file output without a host): mode id as above.
  void start_scan(int mode, std::int64_t t_ns);

 private:
  enum class State { Idle, Scanning, Resetting };
  void handle_request(std::uint8_t command, std::span<const std::uint8_t> payload, std::int64_t t_ns);
  void emit(std::int64_t t_ns, std::vector<std::uint8_t> bytes);
  void emit_descriptor(std::int64_t t_ns, std::uint32_t size, bool stream, std::uint8_t type);
  void answer_conf(std::uint32_t type, std::span<const std::uint8_t> payload, std::int64_t t_ns);

  DeviceConfig config_;
  double laser_rate_hz_;
  State state_ = State::Idle;
  int mode_ = -1;
  int decimation_ = 1;
  std::uint64_t sample_count_ = 0;
  bool first_capsule_ = true;
  bool first_node_ = true;
  bool angle_heading_ = false;
  std::uint16_t last_angle_q6_ = 0;
  std::int64_t reset_until_ns_ = 0;
  std::int64_t scan_start_ns_ = 0;
  std::vector<std::uint8_t> rx_;       // partial request
  std::int64_t rx_last_ns_ = 0;
  std::vector<std::uint16_t> capsule_;  // distances (mm) of the capsule being filled
  std::uint16_t capsule_angle_q6_ = 0;
  std::vector<Chunk> out_;
  DeviceStats stats_;
};

// ---- pure encoders (public for tests) ----
// Standard 5-byte node: quality 0..63, angle in degrees [0, 360), distance in mm, start flag.
std::array<std::uint8_t, 5> encode_node(std::uint8_t quality6, double angle_deg, double distance_mm, bool start);
// Legacy express capsule from 32 samples (distance mm, 0 = none) with the start angle (q6).
std::array<std::uint8_t, 84> encode_legacy_capsule(std::span<const std::uint16_t, 32> distance_mm,
                                                   std::uint16_t start_angle_q6, bool start);
// Ultra capsule from 96 samples plus the first sample of the next capsule (cabin 31's second
// prediction is relative to it). Each 32-bit cabin holds a major distance (12-bit variable-bit-
// scale code) and two signed 10-bit predictions: the second from the major, the third from the
// NEXT cabin's major. Deltas that do not fit (a jump, or a next major without a return) are sent
// as "no return" and counted.
std::array<std::uint8_t, 132> encode_ultra_capsule(std::span<const std::uint16_t, 96> distance_mm,
                                                   std::uint16_t next_first_mm, std::uint16_t start_angle_q6,
                                                   bool start, std::uint64_t* losses = nullptr);
// Variable-bit-scale code of a distance (mm) and its scale level (SDK RPLIDAR_VARBITSCALE_*).
std::uint32_t varbitscale_encode(std::uint32_t distance_mm, std::uint32_t& scale_level);

}  // namespace flydar::sim::rplidar
