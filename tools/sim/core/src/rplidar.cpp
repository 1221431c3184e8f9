#include "flydar/sim/rplidar.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bytes.hpp"
#include "flydar/common/frames.hpp"

namespace flydar::sim::rplidar {
namespace {

constexpr std::int64_t kRequestTimeoutNs = 100'000'000;  // a partial request older than this is dropped

// Variable-bit-scale levels: [first code, first distance, scale level] (SDK RPLIDAR_VARBITSCALE_*).
struct VbsLevel {
  std::uint32_t code_base, dist_base, level;
};
constexpr VbsLevel kVbs[5] = {{3328, 1u << 14, 4}, {1792, 1u << 12, 3}, {1280, 1u << 11, 2}, {512, 1u << 9, 1}, {0, 0, 0}};

std::uint32_t varbitscale_decode(std::uint32_t code, std::uint32_t& level) {
  for (const VbsLevel& l : kVbs) {
    if (code >= l.code_base) {
      level = l.level;
      return l.dist_base + ((code - l.code_base) << l.level);
    }
  }
  level = 0;
  return 0;
}

std::uint16_t angle_q6_of(const LaserSample& s, bool heading) {
  if (!heading) return 0;
  const double deg = rad_to_deg(s.beam_heading_rad);
  return static_cast<std::uint16_t>(std::clamp(std::lround(deg * 64.0), 0L, 360L * 64 - 1));
}

}  // namespace

std::uint32_t varbitscale_encode(std::uint32_t d, std::uint32_t& level) {
  std::uint32_t code = 4095;
  for (const VbsLevel& l : kVbs) {
    if (d >= l.dist_base) {
      const std::uint32_t half = l.level ? (1u << (l.level - 1)) : 0u;
      code = std::min<std::uint32_t>(4095, l.code_base + ((d - l.dist_base + half) >> l.level));
      break;
    }
  }
  varbitscale_decode(code, level);
  return code;
}

std::array<std::uint8_t, 5> encode_node(std::uint8_t quality6, double angle_deg, double distance_mm, bool start) {
  const auto q2 = static_cast<std::uint16_t>(std::clamp(std::lround(distance_mm * 4.0), 0L, 65535L));
  const auto a = static_cast<std::uint16_t>(std::clamp(std::lround(angle_deg * 64.0), 0L, 32767L));
  const std::uint16_t angle_field = static_cast<std::uint16_t>((a << 1) | 1);  // check bit C = 1
  return {static_cast<std::uint8_t>((std::min<std::uint8_t>(quality6, 63) << 2) | (start ? 0x1 : 0x2)),
          static_cast<std::uint8_t>(angle_field & 0xFF), static_cast<std::uint8_t>(angle_field >> 8),
          static_cast<std::uint8_t>(q2 & 0xFF), static_cast<std::uint8_t>(q2 >> 8)};
}

namespace {
template <std::size_t N>
void finish_capsule(std::array<std::uint8_t, N>& c, std::uint16_t start_angle_q6, bool start) {
  const std::uint16_t a = static_cast<std::uint16_t>((start_angle_q6 & 0x7FFF) | (start ? 0x8000 : 0));
  c[2] = static_cast<std::uint8_t>(a & 0xFF);
  c[3] = static_cast<std::uint8_t>(a >> 8);
  std::uint8_t x = 0;
  for (std::size_t i = 2; i < N; ++i) x ^= c[i];
  c[0] = static_cast<std::uint8_t>(0xA0 | (x & 0x0F));
  c[1] = static_cast<std::uint8_t>(0x50 | (x >> 4));
}
}  // namespace

std::array<std::uint8_t, 84> encode_legacy_capsule(std::span<const std::uint16_t, 32> d, std::uint16_t start_angle_q6,
                                                   bool start) {
  std::array<std::uint8_t, 84> c{};
  for (std::size_t cabin = 0; cabin < 16; ++cabin) {
    const std::size_t o = 4 + cabin * 5;
    for (std::size_t k = 0; k < 2; ++k) {
      const auto mm = static_cast<std::uint16_t>(std::min<std::uint32_t>(d[cabin * 2 + k], 0x3FFF));
      const auto field = static_cast<std::uint16_t>(mm << 2);  // angle offset bits 0 (fixed laser)
      c[o + k * 2] = static_cast<std::uint8_t>(field & 0xFF);
      c[o + k * 2 + 1] = static_cast<std::uint8_t>(field >> 8);
    }
    c[o + 4] = 0;  // offset_angles_q3
  }
  finish_capsule(c, start_angle_q6, start);
  return c;
}

std::array<std::uint8_t, 132> encode_ultra_capsule(std::span<const std::uint16_t, 96> d, std::uint16_t next_first_mm,
                                                   std::uint16_t start_angle_q6, bool start, std::uint64_t* losses) {
  std::array<std::uint8_t, 132> c{};
  constexpr std::int32_t kInvalid = 0x1FF;
  auto major_of = [&](std::size_t cabin) -> std::uint32_t { return cabin < 32 ? d[cabin * 3] : next_first_mm; };
  auto predict = [&](std::uint32_t dist, std::uint32_t base, std::uint32_t level) -> std::uint32_t {
    if (dist == 0) return kInvalid;
    const double p = std::round((static_cast<double>(dist) - static_cast<double>(base)) / static_cast<double>(1u << level));
    if (p < -511 || p > 510) {
      if (losses) ++*losses;
      return kInvalid;
    }
    return static_cast<std::uint32_t>(static_cast<std::int32_t>(p)) & 0x3FF;
  };
  for (std::size_t cabin = 0; cabin < 32; ++cabin) {
    std::uint32_t lvl1 = 0, lvl2 = 0;
    const std::uint32_t code1 = varbitscale_encode(major_of(cabin), lvl1);
    const std::uint32_t code2 = varbitscale_encode(major_of(cabin + 1), lvl2);
    std::uint32_t base1 = varbitscale_decode(code1, lvl1);
    const std::uint32_t base2 = varbitscale_decode(code2, lvl2);
    if (base1 == 0 && base2 != 0) {  // the decoder predicts from the next major when this one is empty
      base1 = base2;
      lvl1 = lvl2;
    }
    const std::uint32_t p1 = predict(d[cabin * 3 + 1], base1, lvl1);
    const std::uint32_t p2 = predict(d[cabin * 3 + 2], base2, lvl2);
    const std::uint32_t word = (code1 & 0xFFF) | (p1 << 12) | (p2 << 22);
    for (std::size_t b = 0; b < 4; ++b) c[4 + cabin * 4 + b] = static_cast<std::uint8_t>(word >> (8 * b));
  }
  finish_capsule(c, start_angle_q6, start);
  return c;
}

void load_device_config(ConfigMap& m, DeviceConfig& c) {
  int model = c.model, typical = c.typical_mode;
  m.get("model", model, 0, 255);
  c.model = static_cast<std::uint8_t>(model);
  m.get("serial", c.serial);
  m.get("baud", c.baud, 1200u, 10'000'000u);
  m.get("typical_mode", typical, 0, static_cast<int>(kScanModes.size()) - 1);
  c.typical_mode = static_cast<std::uint16_t>(typical);
  m.get("reset_banner", c.reset_banner);
  m.get("reset_time_s", c.reset_time_s, 0.0, 60.0);
  m.get("start_delay_s", c.start_delay_s, 0.0, 10.0);
  int status = c.health_status, code = c.health_error_code;
  m.get("health_status", status, 0, 2);
  m.get("health_error_code", code, 0, 65535);
  c.health_status = static_cast<std::uint16_t>(status);
  c.health_error_code = static_cast<std::uint16_t>(code);
}

Device::Device(const DeviceConfig& config, double laser_rate_hz)
    : config_(config), laser_rate_hz_(laser_rate_hz), angle_heading_(config.angle_field == LaserAngleField::Heading) {}

void Device::emit(std::int64_t t_ns, std::vector<std::uint8_t> bytes) { out_.push_back({t_ns, std::move(bytes)}); }

void Device::emit_descriptor(std::int64_t t_ns, std::uint32_t size, bool stream, std::uint8_t type) {
  const std::uint32_t v = (size & 0x3FFFFFFF) | (stream ? (1u << 30) : 0u);
  emit(t_ns, {0xA5, 0x5A, static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8),
              static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 24), type});
}

std::vector<Device::Chunk> Device::take_output() {
  std::vector<Chunk> out;
  out.swap(out_);
  return out;
}

void Device::advance(std::int64_t t_ns) {
  if (state_ == State::Resetting && t_ns >= reset_until_ns_) {
    state_ = State::Idle;
    if (config_.reset_banner) {
      const std::string banner = "RP LIDAR System.\r\nFirmware Ver " + std::to_string(config_.firmware_major) + "." +
                                 std::to_string(config_.firmware_minor) + " - flydar-sim, HW Ver " +
                                 std::to_string(config_.hardware) + "\r\nModel: " + std::to_string(config_.model) +
                                 "\r\n";
      emit(reset_until_ns_, std::vector<std::uint8_t>(banner.begin(), banner.end()));
    }
  }
}

void Device::receive(std::span<const std::uint8_t> bytes, std::int64_t t_ns) {
  advance(t_ns);
  if (state_ == State::Resetting) {
    stats_.ignored_bytes += bytes.size();
    return;
  }
  if (!rx_.empty() && t_ns - rx_last_ns_ > kRequestTimeoutNs) {
    ++stats_.bad_requests;  // a request that never completed
    rx_.clear();
  }
  rx_last_ns_ = t_ns;
  for (std::uint8_t b : bytes) {
    if (rx_.empty()) {
      if (b != 0xA5) {
        ++stats_.ignored_bytes;
        continue;
      }
      rx_.push_back(b);
      continue;
    }
    rx_.push_back(b);
    const std::uint8_t command = rx_[1];
    if ((command & 0x80) == 0) {
      handle_request(command, {}, t_ns);
      rx_.clear();
      continue;
    }
    if (rx_.size() < 3) continue;
    const std::size_t size = rx_[2];
    if (rx_.size() < 4 + size) continue;
    std::uint8_t x = 0;
    for (std::size_t i = 0; i + 1 < rx_.size(); ++i) x ^= rx_[i];
    if (x == rx_.back()) {
      handle_request(command, std::span<const std::uint8_t>(rx_).subspan(3, size), t_ns);
    } else {
      ++stats_.bad_requests;
    }
    rx_.clear();
    if (state_ == State::Resetting) break;
  }
}

void Device::start_scan(int mode, std::int64_t t_ns) {
  const ScanModeInfo& info = kScanModes[static_cast<std::size_t>(mode)];
  const std::int64_t t = t_ns + static_cast<std::int64_t>(config_.start_delay_s * 1e9);
  const std::uint32_t size = info.answer_type == ans::kMeasurement ? 5 : (info.answer_type == ans::kCapsuled ? 84 : 132);
  emit_descriptor(t, size, true, info.answer_type);
  state_ = State::Scanning;
  mode_ = mode;
  decimation_ = std::max(1, static_cast<int>(std::lround(laser_rate_hz_ * info.us_per_sample * 1e-6)));
  sample_count_ = 0;
  first_capsule_ = first_node_ = true;
  capsule_.clear();
  scan_start_ns_ = t;
}

void Device::handle_request(std::uint8_t command, std::span<const std::uint8_t> payload, std::int64_t t_ns) {
  ++stats_.requests;
  const std::int64_t t = t_ns + static_cast<std::int64_t>(config_.start_delay_s * 1e9);
  if (command == cmd::kSetMotorPwm || command == cmd::kHqMotorSpeed) return;  // motor control: accepted
  // Any other request ends a running scan first.
  state_ = State::Idle;
  mode_ = -1;
  capsule_.clear();
  std::vector<std::uint8_t> data;
  LeWriter w(data);
  switch (command) {
    case cmd::kStop:
      return;
    case cmd::kReset:
      state_ = State::Resetting;
      reset_until_ns_ = t_ns + static_cast<std::int64_t>(config_.reset_time_s * 1e9);
      rx_.clear();
      return;
    case cmd::kScan:
    case cmd::kForceScan:
      start_scan(0, t_ns);
      return;
    case cmd::kGetInfo: {
      w.u8(config_.model);
      w.u8(config_.firmware_minor);
      w.u8(config_.firmware_major);
      w.u8(config_.hardware);
      std::string serial = config_.serial;
      serial.resize(16, '0');
      for (char ch : serial) w.u8(static_cast<std::uint8_t>(ch));
      emit_descriptor(t, 20, false, ans::kDevInfo);
      emit(t, data);
      return;
    }
    case cmd::kGetHealth:
      w.u8(static_cast<std::uint8_t>(config_.health_status));
      w.u16(config_.health_error_code);
      emit_descriptor(t, 3, false, ans::kDevHealth);
      emit(t, data);
      return;
    case cmd::kGetSampleRate:
      w.u16(static_cast<std::uint16_t>(kScanModes[0].us_per_sample));
      w.u16(static_cast<std::uint16_t>(kScanModes[1].us_per_sample));
      emit_descriptor(t, 4, false, ans::kSampleRate);
      emit(t, data);
      return;
    case cmd::kGetAccBoardFlag:
      w.u32(1);  // motor speed control supported
      emit_descriptor(t, 4, false, ans::kAccBoardFlag);
      emit(t, data);
      return;
    case cmd::kGetLidarConf: {
      if (payload.size() < 4) break;
      const std::uint32_t type = static_cast<std::uint32_t>(payload[0]) | (static_cast<std::uint32_t>(payload[1]) << 8) |
                                 (static_cast<std::uint32_t>(payload[2]) << 16) |
                                 (static_cast<std::uint32_t>(payload[3]) << 24);
      answer_conf(type, payload.subspan(4), t);
      return;
    }
    case cmd::kExpressScan: {
      if (payload.size() < 5) break;
      const std::uint8_t working_mode = payload[0];
      if (working_mode >= kScanModes.size()) break;
      start_scan(working_mode == 0 ? 1 : working_mode, t_ns);  // 0: legacy express (SDK without scan modes)
      return;
    }
    default:
      break;
  }
  --stats_.requests;
  ++stats_.bad_requests;
}

void Device::answer_conf(std::uint32_t type, std::span<const std::uint8_t> payload, std::int64_t t) {
  std::uint16_t mode = 0;
  if (payload.size() >= 2) mode = static_cast<std::uint16_t>(payload[0] | (payload[1] << 8));
  std::vector<std::uint8_t> data;
  LeWriter w(data);
  w.u32(type);
  const bool mode_ok = mode < kScanModes.size();
  const ScanModeInfo& info = kScanModes[mode_ok ? mode : 0];
  switch (type) {
    case 0x70: w.u16(static_cast<std::uint16_t>(kScanModes.size())); break;                    // SCAN_MODE_COUNT
    case 0x71: w.u32(static_cast<std::uint32_t>(std::lround(info.us_per_sample * 256))); break;  // US_PER_SAMPLE, q8
    case 0x74: w.u32(static_cast<std::uint32_t>(std::lround(info.max_distance_m * 256))); break; // MAX_DISTANCE, q8 m
    case 0x75: w.u8(info.answer_type); break;                                                  // ANS_TYPE
    case 0x7C: w.u16(config_.typical_mode); break;                                             // TYPICAL
    case 0x7F:                                                                                 // NAME
      for (const char* p = info.name; *p; ++p) w.u8(static_cast<std::uint8_t>(*p));
      w.u8(0);
      break;
    case 0x01:  // DESIRED_ROT_FREQ: rpm, pwm reference
      w.u16(600);
      w.u16(660);
      break;
    default:
      ++stats_.bad_requests;
      --stats_.requests;
      return;
  }
  if (!mode_ok && (type == 0x71 || type == 0x74 || type == 0x75 || type == 0x7F)) {
    ++stats_.bad_requests;
    --stats_.requests;
    return;
  }
  emit_descriptor(t, static_cast<std::uint32_t>(data.size()), false, ans::kLidarConf);
  emit(t, data);
}

void Device::on_sample(const LaserSample& s) {
  advance(s.t_ns);
  if (state_ != State::Scanning || s.t_ns < scan_start_ns_) return;
  if (sample_count_++ % static_cast<std::uint64_t>(decimation_) != 0) return;
  const ScanModeInfo& info = kScanModes[static_cast<std::size_t>(mode_)];
  double mm = s.quality ? static_cast<double>(s.range_m) * 1000.0 : 0.0;
  if (mm > info.max_distance_m * 1000.0 + 380.0) {  // beyond what the encoding carries
    mm = 0.0;
    ++stats_.encoding_losses;
  }
  const std::uint16_t angle = angle_q6_of(s, angle_heading_);
  if (info.answer_type == ans::kMeasurement) {
    const bool start = angle_heading_ ? (angle < last_angle_q6_) : first_node_;
    first_node_ = false;
    last_angle_q6_ = angle;
    const auto node = encode_node(static_cast<std::uint8_t>(s.quality >> 2), angle / 64.0, mm, start);
    ++stats_.samples_sent;
    emit(s.t_ns, std::vector<std::uint8_t>(node.begin(), node.end()));
    return;
  }
  const std::size_t per_capsule = info.answer_type == ans::kCapsuled ? 32 : 96;
  if (info.answer_type == ans::kUltraCapsuled && capsule_.size() == per_capsule) {
    // This sample is the next capsule's first: the held capsule can be encoded now.
    std::array<std::uint16_t, 96> d{};
    std::copy(capsule_.begin(), capsule_.end(), d.begin());
    const auto c = encode_ultra_capsule(d, static_cast<std::uint16_t>(std::lround(mm)), capsule_angle_q6_,
                                        first_capsule_, &stats_.encoding_losses);
    first_capsule_ = false;
    stats_.samples_sent += 96;
    emit(s.t_ns, std::vector<std::uint8_t>(c.begin(), c.end()));
    capsule_.clear();
  }
  if (capsule_.empty()) capsule_angle_q6_ = angle;
  capsule_.push_back(static_cast<std::uint16_t>(std::lround(mm)));
  if (info.answer_type == ans::kCapsuled && capsule_.size() == per_capsule) {
    std::array<std::uint16_t, 32> d{};
    std::copy(capsule_.begin(), capsule_.end(), d.begin());
    const auto c = encode_legacy_capsule(d, capsule_angle_q6_, first_capsule_);
    first_capsule_ = false;
    stats_.samples_sent += 32;
    emit(s.t_ns, std::vector<std::uint8_t>(c.begin(), c.end()));
    capsule_.clear();
  }
}

}  // namespace flydar::sim::rplidar
