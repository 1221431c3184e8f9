#pragma once
// RPLIDAR measurement frames (the payload that follows a multiple-response descriptor):
//
//  standard node (type 0x81, 5 bytes):
//    byte 0   bit 0 S (first sample of a new head revolution), bit 1 !S, bits 7..2 quality (6 bits)
//    byte 1-2 bit 0 check bit C = 1, bits 15..1 angle in 1/64 degree
//    byte 3-4 distance in 1/4 mm (0 = no return)
//  capsules (all start with the same 4-byte header):
//    byte 0   high nibble 0xA, low nibble checksum bits 3..0
//    byte 1   high nibble 0x5, low nibble checksum bits 7..4
//    byte 2-3 bits 14..0 start angle in 1/64 degree, bit 15 S (first capsule after the scan started)
//    checksum = XOR of bytes 2 .. end
//  - legacy express (type 0x82, 84 bytes): 16 cabins of 5 bytes, 2 samples each: u16 distance
//    (bits 15..2, mm) with 2 high bits of the angle compensation in bits 1..0, then one byte with
//    the two low nibbles of the 6-bit signed compensation angles (1/8 degree).
//  - ultra (type 0x84, 132 bytes): 32 cabins of u32, 3 samples each:
//        bits 11..0 major distance (variable bit scale code), bits 21..12 and 31..22 two signed
//        10-bit predictions; sample 2 is major + (p1 << scale), sample 3 is the *next* cabin's
//        major + (p2 << its scale); p = 511 or -512 means "no return". The next cabin of the last
//        one is the first cabin of the following capsule.
//        Variable bit scale: codes below 512 are mm; from 512, 1280, 1792, 3328 on, each code step
//        is 2, 4, 8, 16 mm (bases 512, 2048, 4096, 16384 mm; largest distance 28656 mm).
//  - dense (type 0x85, 84 bytes): 40 u16 distances in mm.
// In all capsule formats the angles of a capsule's samples span from its start angle to the next
// capsule's start angle. Decoding therefore needs the following capsule; a capsule whose successor
// may be lost (any bytes discarded after it) is decoded alone: angles extrapolated, the ultra
// capsule's last sample marked no return.
//
// Sources: Slamtec "RPLIDAR Interface Protocol and Application Notes" and the Slamtec SDK's
// sl_lidar_cmd.h structures and capsule decoders, re-implemented here.
// The device angle is reported for diagnostics only: on Flydar the laser module is fixed to the
// airframe and the sample's direction comes from the airframe heading at the sample's instant.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace flydar::laser {

enum class FrameFormat : std::uint8_t { Standard, CapsuleLegacy, CapsuleUltra, CapsuleDense };

std::optional<FrameFormat> frame_format_of(std::uint8_t answer_type);
std::uint8_t answer_type_of(FrameFormat format);
std::size_t frame_size(FrameFormat format);
std::size_t samples_per_frame(FrameFormat format);
const char* format_name(FrameFormat format);

struct Sample {
  float range_m = 0.0f;     // 0 = no return
  std::uint8_t quality = 0; // 0 = no return; standard nodes: 6-bit quality << 2; capsules: kCapsuleQuality
  float angle_deg = 0.0f;   // device angle, degrees [0, 360) (diagnostics only)
};

// Capsules carry no quality; a returned sample gets this value (the SDK's convention, 47 << 2).
inline constexpr std::uint8_t kCapsuleQuality = 188;
inline constexpr std::uint32_t kUltraMaxDistanceMm = 28656;

// ---- standard nodes ----
inline constexpr std::size_t kStandardNodeSize = 5;
// Start bits complementary and check bit set.
bool standard_node_valid(const std::uint8_t* node);
bool standard_node_start(const std::uint8_t* node);
Sample decode_standard_node(const std::uint8_t* node);

// ---- capsules ----
bool capsule_sync_ok(const std::uint8_t* frame);
std::uint8_t capsule_checksum(const std::uint8_t* frame, std::size_t size);   // computed over bytes 2..size-1
std::uint8_t capsule_stored_checksum(const std::uint8_t* frame);
bool capsule_valid(const std::uint8_t* frame, std::size_t size);              // sync nibbles and checksum
double capsule_start_angle_deg(const std::uint8_t* frame);
bool capsule_start_flag(const std::uint8_t* frame);

// Variable bit scale code (12 bits) -> distance in mm, and its scale level (0..4: step 1 << level).
struct VarBitScale {
  std::uint32_t mm;
  std::uint32_t level;
};
VarBitScale decode_varbitscale(std::uint32_t code);

// Decodes capsule `frame` of `format` into samples_per_frame(format) samples in `out`.
// `next` is the following capsule or nullptr when it is missing; `fallback_span_deg` is the angle
// span to assume then (the previous capsule's span). Returns the number of samples that could not
// be decoded for lack of the successor (marked no return).
std::size_t decode_capsule(FrameFormat format, const std::uint8_t* frame, const std::uint8_t* next,
                           double fallback_span_deg, std::span<Sample> out);
// Angle from this capsule's start to the next one's, degrees in [0, 360).
double capsule_span_deg(const std::uint8_t* frame, const std::uint8_t* next);

}  // namespace flydar::laser
