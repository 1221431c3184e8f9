#include "flydar/laser_gateway/frames.hpp"

#include <cmath>

#include "flydar/laser_gateway/protocol.hpp"

namespace flydar::laser {
namespace {

float mm_to_m(std::int64_t mm) { return mm > 0 ? static_cast<float>(mm) * 0.001f : 0.0f; }

float wrap_deg(double a) {
  double r = std::fmod(a, 360.0);
  if (r < 0) r += 360.0;
  return static_cast<float>(r >= 360.0 ? 0.0 : r);
}

Sample ranged(std::int64_t mm, double angle_deg) {
  Sample s;
  s.angle_deg = wrap_deg(angle_deg);
  if (mm > 0) {
    s.range_m = mm_to_m(mm);
    s.quality = kCapsuleQuality;
  }
  return s;
}

// 10-bit two's complement field.
std::int32_t sign_extend10(std::uint32_t v) {
  v &= 0x3FFu;
  return (v & 0x200u) ? static_cast<std::int32_t>(v) - 1024 : static_cast<std::int32_t>(v);
}
// 6-bit two's complement field.
std::int32_t sign_extend6(std::uint32_t v) {
  v &= 0x3Fu;
  return (v & 0x20u) ? static_cast<std::int32_t>(v) - 64 : static_cast<std::int32_t>(v);
}

constexpr std::size_t kCapsuleHeader = 4;

void decode_legacy(const std::uint8_t* f, double start, double step, std::span<Sample> out) {
  for (std::size_t c = 0; c < 16; ++c) {
    const std::uint8_t* cabin = f + kCapsuleHeader + c * 5;
    const std::uint16_t d1 = read_u16(cabin);
    const std::uint16_t d2 = read_u16(cabin + 2);
    const std::uint8_t offsets = cabin[4];
    const std::int32_t off1 = sign_extend6((offsets & 0x0Fu) | ((d1 & 0x3u) << 4));
    const std::int32_t off2 = sign_extend6((offsets >> 4) | ((d2 & 0x3u) << 4));
    const double a1 = start + step * static_cast<double>(2 * c) - off1 / 8.0;
    const double a2 = start + step * static_cast<double>(2 * c + 1) - off2 / 8.0;
    out[2 * c] = ranged(d1 >> 2, a1);
    out[2 * c + 1] = ranged(d2 >> 2, a2);
  }
}

void decode_dense(const std::uint8_t* f, double start, double step, std::span<Sample> out) {
  for (std::size_t k = 0; k < 40; ++k) {
    out[k] = ranged(read_u16(f + kCapsuleHeader + 2 * k), start + step * static_cast<double>(k));
  }
}

// Returns the number of undecodable samples (the last one when `next` is missing).
std::size_t decode_ultra(const std::uint8_t* f, const std::uint8_t* next, double start, double step,
                         std::span<Sample> out) {
  std::size_t undecodable = 0;
  for (std::size_t c = 0; c < 32; ++c) {
    const std::uint32_t word = read_u32(f + kCapsuleHeader + 4 * c);
    const std::uint8_t* next_cabin = c + 1 < 32 ? f + kCapsuleHeader + 4 * (c + 1)
                                                : (next ? next + kCapsuleHeader : nullptr);
    const VarBitScale major = decode_varbitscale(word & 0xFFFu);
    const std::int32_t p1 = sign_extend10(word >> 12);
    const std::int32_t p2 = sign_extend10(word >> 22);
    std::optional<VarBitScale> major2;
    if (next_cabin) major2 = decode_varbitscale(read_u32(next_cabin) & 0xFFFu);

    VarBitScale base1 = major;
    if (major.mm == 0 && major2 && major2->mm != 0) base1 = *major2;
    auto predicted = [](std::int32_t p, const VarBitScale& base) -> std::int64_t {
      if (p == 511 || p == -512) return 0;  // marked "no return"
      return static_cast<std::int64_t>(base.mm) + static_cast<std::int64_t>(p) * (std::int64_t{1} << base.level);
    };
    const std::int64_t d0 = major.mm;
    const std::int64_t d1 = predicted(p1, base1);
    std::int64_t d2 = 0;
    if (major2) {
      d2 = predicted(p2, *major2);
    } else {
      ++undecodable;
    }
    const double a = start + step * static_cast<double>(3 * c);
    out[3 * c] = ranged(d0, a);
    out[3 * c + 1] = ranged(d1, a + step);
    out[3 * c + 2] = ranged(d2, a + 2 * step);
  }
  return undecodable;
}

}  // namespace

std::optional<FrameFormat> frame_format_of(std::uint8_t answer_type) {
  switch (static_cast<AnswerType>(answer_type)) {
    case AnswerType::Measurement: return FrameFormat::Standard;
    case AnswerType::CapsuleLegacy: return FrameFormat::CapsuleLegacy;
    case AnswerType::CapsuleUltra: return FrameFormat::CapsuleUltra;
    case AnswerType::CapsuleDense: return FrameFormat::CapsuleDense;
    default: return std::nullopt;
  }
}

std::uint8_t answer_type_of(FrameFormat format) {
  switch (format) {
    case FrameFormat::Standard: return static_cast<std::uint8_t>(AnswerType::Measurement);
    case FrameFormat::CapsuleLegacy: return static_cast<std::uint8_t>(AnswerType::CapsuleLegacy);
    case FrameFormat::CapsuleUltra: return static_cast<std::uint8_t>(AnswerType::CapsuleUltra);
    case FrameFormat::CapsuleDense: return static_cast<std::uint8_t>(AnswerType::CapsuleDense);
  }
  return 0;
}

std::size_t frame_size(FrameFormat format) {
  switch (format) {
    case FrameFormat::Standard: return kStandardNodeSize;
    case FrameFormat::CapsuleLegacy: return 84;
    case FrameFormat::CapsuleUltra: return 132;
    case FrameFormat::CapsuleDense: return 84;
  }
  return 0;
}

std::size_t samples_per_frame(FrameFormat format) {
  switch (format) {
    case FrameFormat::Standard: return 1;
    case FrameFormat::CapsuleLegacy: return 32;
    case FrameFormat::CapsuleUltra: return 96;
    case FrameFormat::CapsuleDense: return 40;
  }
  return 0;
}

const char* format_name(FrameFormat format) {
  switch (format) {
    case FrameFormat::Standard: return "standard";
    case FrameFormat::CapsuleLegacy: return "express";
    case FrameFormat::CapsuleUltra: return "ultra";
    case FrameFormat::CapsuleDense: return "dense";
  }
  return "?";
}

bool standard_node_valid(const std::uint8_t* node) {
  const bool s = (node[0] & 0x1u) != 0;
  const bool not_s = (node[0] & 0x2u) != 0;
  return s != not_s && (node[1] & 0x1u) != 0;
}

bool standard_node_start(const std::uint8_t* node) { return (node[0] & 0x1u) != 0; }

Sample decode_standard_node(const std::uint8_t* node) {
  Sample s;
  const std::uint16_t angle_q6 = static_cast<std::uint16_t>(read_u16(node + 1) >> 1);
  const std::uint16_t dist_q2 = read_u16(node + 3);
  s.angle_deg = wrap_deg(angle_q6 / 64.0);
  if (dist_q2 != 0) {
    s.range_m = static_cast<float>(dist_q2) * 0.00025f;
    // A returned sample keeps a non-zero quality even if the device reports 0.
    const auto q = static_cast<std::uint8_t>(node[0] & 0xFCu);
    s.quality = q != 0 ? q : std::uint8_t{1};
  }
  return s;
}

bool capsule_sync_ok(const std::uint8_t* frame) { return (frame[0] >> 4) == 0xA && (frame[1] >> 4) == 0x5; }

std::uint8_t capsule_checksum(const std::uint8_t* frame, std::size_t size) {
  std::uint8_t c = 0;
  for (std::size_t i = 2; i < size; ++i) c = static_cast<std::uint8_t>(c ^ frame[i]);
  return c;
}

std::uint8_t capsule_stored_checksum(const std::uint8_t* frame) {
  return static_cast<std::uint8_t>((frame[0] & 0x0Fu) | ((frame[1] & 0x0Fu) << 4));
}

bool capsule_valid(const std::uint8_t* frame, std::size_t size) {
  return capsule_sync_ok(frame) && capsule_stored_checksum(frame) == capsule_checksum(frame, size);
}

double capsule_start_angle_deg(const std::uint8_t* frame) { return (read_u16(frame + 2) & 0x7FFFu) / 64.0; }

bool capsule_start_flag(const std::uint8_t* frame) { return (read_u16(frame + 2) & 0x8000u) != 0; }

VarBitScale decode_varbitscale(std::uint32_t code) {
  struct Band {
    std::uint32_t code_base, mm_base, level;
  };
  static constexpr Band kBands[] = {{3328, 16384, 4}, {1792, 4096, 3}, {1280, 2048, 2}, {512, 512, 1}};
  code &= 0xFFFu;
  for (const Band& b : kBands) {
    if (code >= b.code_base) return {b.mm_base + ((code - b.code_base) << b.level), b.level};
  }
  return {code, 0};
}

double capsule_span_deg(const std::uint8_t* frame, const std::uint8_t* next) {
  double span = capsule_start_angle_deg(next) - capsule_start_angle_deg(frame);
  if (span < 0) span += 360.0;
  return span;
}

std::size_t decode_capsule(FrameFormat format, const std::uint8_t* frame, const std::uint8_t* next,
                           double fallback_span_deg, std::span<Sample> out) {
  const std::size_t n = samples_per_frame(format);
  if (format == FrameFormat::Standard || out.size() < n) return 0;
  const double start = capsule_start_angle_deg(frame);
  const double span = next ? capsule_span_deg(frame, next) : fallback_span_deg;
  const double step = span / static_cast<double>(n);
  switch (format) {
    case FrameFormat::CapsuleLegacy: decode_legacy(frame, start, step, out); return 0;
    case FrameFormat::CapsuleDense: decode_dense(frame, start, step, out); return 0;
    case FrameFormat::CapsuleUltra: return decode_ultra(frame, next, start, step, out);
    case FrameFormat::Standard: break;
  }
  return 0;
}

}  // namespace flydar::laser
