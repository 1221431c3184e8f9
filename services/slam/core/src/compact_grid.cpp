#include "flydar/slam/compact_grid.hpp"

#include <zstd.h>

#include <stdexcept>
#include <string>

namespace flydar::slam {
namespace {

// Fast levels: a finished submap is compressed once; level 3 is ZSTD's default trade-off.
constexpr int kLevel = 3;

}  // namespace

CompactGrid::CompactGrid(const ProbabilityGrid& grid)
    : resolution_(grid.resolution()),
      origin_(grid.origin()),
      width_(grid.width()),
      height_(grid.height()),
      stored_(grid.stored_box()),
      known_(grid.known_box()) {
  const auto& cells = grid.values();
  const std::size_t n = cells.size();
  std::vector<std::uint8_t> planes(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    planes[i] = static_cast<std::uint8_t>(cells[i] & 0xffu);
    planes[n + i] = static_cast<std::uint8_t>(cells[i] >> 8);
  }
  bytes_.resize(ZSTD_compressBound(planes.size()));
  const std::size_t size = ZSTD_compress(bytes_.data(), bytes_.size(), planes.data(), planes.size(), kLevel);
  if (ZSTD_isError(size)) throw std::runtime_error(std::string("grid compression failed: ") + ZSTD_getErrorName(size));
  bytes_.resize(size);
  bytes_.shrink_to_fit();
}

ProbabilityGrid CompactGrid::decompress() const {
  const std::size_t n = stored_cells();
  std::vector<std::uint8_t> planes(2 * n);
  if (n > 0) {
    const std::size_t size = ZSTD_decompress(planes.data(), planes.size(), bytes_.data(), bytes_.size());
    if (ZSTD_isError(size) || size != planes.size()) throw std::runtime_error("grid decompression failed");
  }
  std::vector<std::uint16_t> cells(n);
  for (std::size_t i = 0; i < n; ++i) {
    cells[i] = static_cast<std::uint16_t>(planes[i] | (planes[n + i] << 8));
  }
  return ProbabilityGrid(resolution_, origin_, width_, height_, stored_, std::move(cells), known_);
}

}  // namespace flydar::slam
