#pragma once
// CRC32 and chunk compression as MCAP uses them: CRC-32 (ISO-HDLC, the zlib/PNG polynomial
// 0xEDB88320, init and final xor 0xFFFFFFFF) and zstd frames (RFC 8878, libzstd).
#include <cstdint>
#include <string>

#include "flydar/mcap/records.hpp"

namespace flydar::mcap {

enum class Compression { None, Zstd };

// "" or "zstd".
std::string compression_name(Compression c);

// Running CRC32: crc32_update(crc32_update(0, a), b) == crc32 of a followed by b.
std::uint32_t crc32_update(std::uint32_t crc, ByteSpan data);
inline std::uint32_t crc32(ByteSpan data) { return crc32_update(0, data); }

// zstd-compresses `data` at `level` (1..19).
Bytes zstd_compress(ByteSpan data, int level);
// Decompresses one zstd frame that must inflate to exactly `expected_size` bytes; throws
// FormatError otherwise (corrupt frame, wrong size). `expected_size` is checked against
// `max_size` before anything is allocated.
Bytes zstd_decompress(ByteSpan data, std::uint64_t expected_size, std::uint64_t max_size);

}  // namespace flydar::mcap
