#pragma once
// Compact storage of a finished probability grid: a lossless, immutable copy of its cells,
// compressed with Zstandard (Collet and Kucherawy, RFC 8878) after splitting the 16-bit values
// into a plane of low bytes and a plane of high bytes (most cells are never observed, value 0,
// and the observed ones take few distinct values: both planes compress well). A finished submap
// keeps only this; whoever needs its cells (the loop-closure search) decompresses it into a
// ProbabilityGrid equal to the original cell for cell, and may cache that copy.
#include <cstdint>
#include <vector>

#include "flydar/slam/grid.hpp"

namespace flydar::slam {

class CompactGrid {
 public:
  CompactGrid() = default;  // empty: decompresses to a 0 x 0 grid
  // Compresses `grid` (its stored cells, geometry and known box).
  explicit CompactGrid(const ProbabilityGrid& grid);

  // The original grid: same resolution, origin, size, stored and known boxes, and values.
  ProbabilityGrid decompress() const;
  std::size_t memory_bytes() const { return bytes_.capacity(); }
  // Bytes of the uncompressed stored cells (2 per cell).
  std::size_t raw_bytes() const { return stored_cells() * 2u; }

 private:
  double resolution_ = 0.05;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  std::size_t stored_cells() const {
    return stored_.empty() ? 0u
                           : static_cast<std::size_t>(stored_.x1 - stored_.x0 + 1) *
                                 static_cast<std::size_t>(stored_.y1 - stored_.y0 + 1);
  }

  ProbabilityGrid::Box stored_, known_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace flydar::slam
