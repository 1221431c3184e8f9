#include "flydar/mcap/compression.hpp"

#include <zlib.h>
#include <zstd.h>

namespace flydar::mcap {

std::string compression_name(Compression c) { return c == Compression::Zstd ? "zstd" : ""; }

std::uint32_t crc32_update(std::uint32_t crc, ByteSpan data) {
  // zlib takes uInt lengths: feed large buffers in pieces.
  uLong c = crc;
  std::size_t done = 0;
  while (done < data.size()) {
    const std::size_t n = std::min<std::size_t>(data.size() - done, 1u << 30);
    c = ::crc32(c, data.data() + done, static_cast<uInt>(n));
    done += n;
  }
  return static_cast<std::uint32_t>(c);
}

Bytes zstd_compress(ByteSpan data, int level) {
  Bytes out(ZSTD_compressBound(data.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), data.data(), data.size(), level);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

Bytes zstd_decompress(ByteSpan data, std::uint64_t expected_size, std::uint64_t max_size) {
  if (expected_size > max_size) {
    throw FormatError("zstd chunk claims " + std::to_string(expected_size) +
                      " uncompressed bytes, more than the limit of " + std::to_string(max_size));
  }
  const unsigned long long frame_size = ZSTD_getFrameContentSize(data.data(), data.size());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR) throw FormatError("chunk records are not a zstd frame");
  if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != expected_size) {
    throw FormatError("zstd frame holds " + std::to_string(frame_size) + " bytes but the chunk says " +
                      std::to_string(expected_size));
  }
  Bytes out(static_cast<std::size_t>(expected_size));
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
  if (ZSTD_isError(n)) throw FormatError(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n));
  if (n != expected_size) {
    throw FormatError("zstd chunk inflated to " + std::to_string(n) + " bytes, expected " +
                      std::to_string(expected_size));
  }
  return out;
}

}  // namespace flydar::mcap
