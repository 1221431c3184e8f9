#include "flydar/laser_gateway/testing/fake_rplidar.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace flydar::laser::testing {
namespace {

void put_u16(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v & 0xFF));
  out.push_back(static_cast<std::uint8_t>((v >> 8) & 0xFF));
}
void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  put_u16(out, v & 0xFFFF);
  put_u16(out, v >> 16);
}
std::uint32_t angle_q6(double deg) {
  double a = std::fmod(deg, 360.0);
  if (a < 0) a += 360.0;
  return static_cast<std::uint32_t>(std::lround(a * 64.0)) & 0x7FFFu;
}
// Prediction field for `mm` against a base: 511 (marked invalid, decoded as no return) when mm is
// 0 or beyond the 10-bit reach of the base's scale.
std::uint32_t prediction(std::uint32_t mm, const VarBitScale& base) {
  if (mm == 0) return 511;
  const auto step = static_cast<std::int64_t>(1) << base.level;
  const std::int64_t diff = static_cast<std::int64_t>(mm) - static_cast<std::int64_t>(base.mm);
  const std::int64_t p = std::llround(static_cast<double>(diff) / static_cast<double>(step));
  if (p < -511 || p > 510) return 511;
  return static_cast<std::uint32_t>(p) & 0x3FFu;
}

}  // namespace

std::vector<std::uint8_t> encode_standard_node(bool start, std::uint8_t quality, double angle_deg, double distance_mm) {
  std::vector<std::uint8_t> out;
  out.push_back(static_cast<std::uint8_t>((quality << 2) | (start ? 0x1 : 0x2)));
  put_u16(out, (angle_q6(angle_deg) << 1) | 0x1u);
  put_u16(out, static_cast<std::uint32_t>(std::lround(distance_mm * 4.0)) & 0xFFFFu);
  return out;
}

std::uint32_t encode_varbitscale(std::uint32_t mm) {
  if (mm >= 16384) return std::min<std::uint32_t>(4095, 3328 + ((mm - 16384) >> 4));
  if (mm >= 4096) return 1792 + ((mm - 4096) >> 3);
  if (mm >= 2048) return 1280 + ((mm - 2048) >> 2);
  if (mm >= 512) return 512 + ((mm - 512) >> 1);
  return mm;
}

std::vector<std::uint8_t> encode_capsule(FrameFormat format, double start_angle_deg, bool start_flag,
                                         std::span<const std::uint32_t> d, std::uint32_t next_first_mm) {
  std::vector<std::uint8_t> out{0xA0, 0x50};
  put_u16(out, angle_q6(start_angle_deg) | (start_flag ? 0x8000u : 0u));
  switch (format) {
    case FrameFormat::CapsuleLegacy:
      for (std::size_t c = 0; c < 16; ++c) {
        put_u16(out, (std::min<std::uint32_t>(d[2 * c], 16383) << 2));
        put_u16(out, (std::min<std::uint32_t>(d[2 * c + 1], 16383) << 2));
        out.push_back(0);  // no angle compensation
      }
      break;
    case FrameFormat::CapsuleDense:
      for (std::size_t k = 0; k < 40; ++k) put_u16(out, std::min<std::uint32_t>(d[k], 65535));
      break;
    case FrameFormat::CapsuleUltra:
      for (std::size_t c = 0; c < 32; ++c) {
        const std::uint32_t major = encode_varbitscale(d[3 * c]);
        const std::uint32_t next_mm = c + 1 < 32 ? d[3 * (c + 1)] : next_first_mm;
        const VarBitScale m1 = decode_varbitscale(major);
        const VarBitScale m2 = decode_varbitscale(encode_varbitscale(next_mm));
        const VarBitScale base1 = (m1.mm == 0 && m2.mm != 0) ? m2 : m1;
        const std::uint32_t p1 = prediction(d[3 * c + 1], base1);
        const std::uint32_t p2 = prediction(d[3 * c + 2], m2);
        put_u32(out, major | (p1 << 12) | (p2 << 22));
      }
      break;
    case FrameFormat::Standard: return {};
  }
  const std::uint8_t cs = capsule_checksum(out.data(), out.size());
  out[0] = static_cast<std::uint8_t>(0xA0 | (cs & 0x0F));
  out[1] = static_cast<std::uint8_t>(0x50 | (cs >> 4));
  return out;
}

std::vector<std::uint8_t> response(AnswerType type, std::span<const std::uint8_t> payload) {
  const auto shape = expected_shape(static_cast<std::uint8_t>(type));
  Descriptor d{static_cast<std::uint32_t>(shape && shape->mode == 1 ? shape->size : payload.size()),
               static_cast<std::uint8_t>(shape ? shape->mode : 0), static_cast<std::uint8_t>(type)};
  const auto head = encode_descriptor(d);
  std::vector<std::uint8_t> out(head.begin(), head.end());
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

FakeRplidar::FakeRplidar() : FakeRplidar(Options{}) {}
FakeRplidar::FakeRplidar(const Options& options) : options_(options) {}

std::uint32_t FakeRplidar::default_distance_mm(std::uint64_t i) {
  if (i % 96 == 50) return 0;
  const auto phase = static_cast<std::int64_t>(i % 6000) - 3000;
  return static_cast<std::uint32_t>(1000 + (phase < 0 ? -phase : phase));
}

std::uint32_t FakeRplidar::distance(std::uint64_t i) const { return distance_mm ? distance_mm(i) : default_distance_mm(i); }

void FakeRplidar::receive(std::span<const std::uint8_t> bytes) {
  rx_.insert(rx_.end(), bytes.begin(), bytes.end());
  std::size_t pos = 0;
  while (pos < rx_.size()) {
    if (rx_[pos] != kRequestSync) {
      ++pos;
      continue;
    }
    if (pos + 2 > rx_.size()) break;
    const std::uint8_t cmd = rx_[pos + 1];
    if ((cmd & kCommandHasPayload) == 0) {
      handle(cmd, {});
      pos += 2;
      continue;
    }
    if (pos + 3 > rx_.size()) break;
    const std::size_t size = rx_[pos + 2];
    if (pos + 4 + size > rx_.size()) break;
    std::span<const std::uint8_t> payload(rx_.data() + pos + 3, size);
    if (request_checksum(cmd, payload) == rx_[pos + 3 + size]) handle(cmd, payload);
    pos += 4 + size;
  }
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(pos));
}

void FakeRplidar::handle(std::uint8_t cmd, std::span<const std::uint8_t> payload) {
  commands_.push_back(cmd);
  if (!options_.answers) return;
  switch (static_cast<Command>(cmd)) {
    case Command::Stop: format_.reset(); break;
    case Command::Reset: {
      format_.reset();
      const char banner[] = "RP LIDAR System.\r\nFirmware Ver 1.29 - rtm, HW Ver 6\r\nModel: 61\r\n";
      tx_.insert(tx_.end(), banner, banner + sizeof banner - 1);
      break;
    }
    case Command::GetHealth: {
      const std::uint8_t p[3] = {static_cast<std::uint8_t>(options_.health),
                                 static_cast<std::uint8_t>(options_.health_error_code & 0xFF),
                                 static_cast<std::uint8_t>(options_.health_error_code >> 8)};
      const auto r = response(AnswerType::DeviceHealth, p);
      tx_.insert(tx_.end(), r.begin(), r.end());
      break;
    }
    case Command::GetInfo: {
      std::uint8_t p[20] = {0x61, 29, 1, 6};
      for (int i = 0; i < 16; ++i) p[4 + i] = static_cast<std::uint8_t>(0x10 + i);
      const auto r = response(AnswerType::DeviceInfo, p);
      tx_.insert(tx_.end(), r.begin(), r.end());
      break;
    }
    case Command::GetSampleRate: {
      if (!options_.answers_sample_rate) break;
      const std::uint8_t p[4] = {250, 0, 62, 0};  // 250 us standard, 62 us express
      const auto r = response(AnswerType::SampleRate, p);
      tx_.insert(tx_.end(), r.begin(), r.end());
      break;
    }
    case Command::Scan:
    case Command::ForceScan:
      format_ = FrameFormat::Standard;
      break;
    case Command::ExpressScan:
      format_ = (!payload.empty() && payload[0] != 0) ? options_.express_format : FrameFormat::CapsuleLegacy;
      break;
    default: return;
  }
  if (format_ && (static_cast<Command>(cmd) == Command::Scan || static_cast<Command>(cmd) == Command::ForceScan ||
                  static_cast<Command>(cmd) == Command::ExpressScan)) {
    const auto r = response(static_cast<AnswerType>(answer_type_of(*format_)), {});
    tx_.insert(tx_.end(), r.begin(), r.end());
    first_frame_ = true;
    index_ = 0;
  }
}

void FakeRplidar::stream_frames(std::size_t frames) {
  if (!format_) return;
  const std::size_t spf = samples_per_frame(*format_);
  for (std::size_t f = 0; f < frames; ++f) {
    const double angle = static_cast<double>(index_) * options_.head_deg_per_sample;
    if (*format_ == FrameFormat::Standard) {
      const std::uint32_t mm = distance(index_);
      const auto node = encode_standard_node(index_ % 16000 == 0, mm ? 40 : 0, angle, mm);
      tx_.insert(tx_.end(), node.begin(), node.end());
    } else {
      std::vector<std::uint32_t> d(spf);
      for (std::size_t k = 0; k < spf; ++k) d[k] = distance(index_ + k);
      const auto capsule = encode_capsule(*format_, angle, first_frame_, d, distance(index_ + spf));
      tx_.insert(tx_.end(), capsule.begin(), capsule.end());
    }
    first_frame_ = false;
    index_ += spf;
  }
}

std::vector<std::uint8_t> FakeRplidar::take_tx() { return std::exchange(tx_, {}); }

}  // namespace flydar::laser::testing
