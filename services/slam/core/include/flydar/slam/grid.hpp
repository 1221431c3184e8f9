#pragma once
// Probability grid: occupancy probabilities of square cells, stored as 15-bit values so that a
// hit or miss update is a table lookup (the representation of Hess et al., "Real-Time Loop Closure
// in 2D LIDAR SLAM", ICRA 2016, section IV). Value 0 means unknown; 1..32767 map linearly onto
// [kMinProbability, kMaxProbability]. The grid grows (doubling) to include new points; only a
// window of it is allocated (the stored box), itself grown to cover the cells that were written:
// a young submap's doubled extent is mostly never observed. Cells outside the window are unknown.
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace flydar::slam {

constexpr float kMinProbability = 0.1f;
constexpr float kMaxProbability = 0.9f;
constexpr std::uint16_t kUnknownValue = 0;
constexpr std::uint16_t kUpdateMarker = 1u << 15;

std::uint16_t probability_to_value(float p);
float value_to_probability(std::uint16_t v);           // unknown -> kMinProbability
const std::vector<float>& value_to_probability_table();  // 32768 entries, unknown -> kMinProbability
// Table of v -> value after one observation with odds(`p`) (update markers added), size 32768.
std::vector<std::uint16_t> odds_update_table(float p);

class ProbabilityGrid {
 public:
  // Cells that were ever updated: [min, max] inclusive; empty() if none.
  struct Box {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
    bool empty() const { return x1 < x0; }
  };

  // A grid of `cells` x `cells` centred on `center` (m).
  ProbabilityGrid(double resolution_m, const Eigen::Vector2d& center, int cells = 128);
  // An unknown grid of `width` x `height` cells, all stored, with lower corner `origin`.
  ProbabilityGrid(double resolution_m, const Eigen::Vector2d& origin, int width, int height);
  // A grid of `width` x `height` cells with lower corner `origin`, whose `stored` box holds `cells`
  // (row-major), and known box `known` (as kept by CompactGrid).
  ProbabilityGrid(double resolution_m, const Eigen::Vector2d& origin, int width, int height, const Box& stored,
                  std::vector<std::uint16_t> cells, const Box& known);

  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }  // outer corner of cell (0, 0)
  int width() const { return width_; }
  int height() const { return height_; }

  // Cell containing point p (may lie outside the grid).
  Eigen::Array2i cell_of(const Eigen::Vector2f& p) const {
    return {static_cast<int>(std::floor((static_cast<double>(p.x()) - origin_.x()) * inv_resolution_)),
            static_cast<int>(std::floor((static_cast<double>(p.y()) - origin_.y()) * inv_resolution_))};
  }
  Eigen::Vector2d cell_center(int ix, int iy) const {
    return origin_ + resolution_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  // The allocated window, in cells of the grid; every cell ever written lies inside it.
  Box stored_box() const { return {stored_x0_, stored_y0_, stored_x0_ + stored_w_ - 1, stored_y0_ + stored_h_ - 1}; }
  bool stored(int ix, int iy) const {
    return static_cast<unsigned>(ix - stored_x0_) < static_cast<unsigned>(stored_w_) &&
           static_cast<unsigned>(iy - stored_y0_) < static_cast<unsigned>(stored_h_);
  }
  std::uint16_t value(int ix, int iy) const { return stored(ix, iy) ? cells_[index(ix, iy)] : kUnknownValue; }
  float probability(int ix, int iy) const { return value_to_probability(value(ix, iy)); }
  // A stored cell (grow_to_include() stores the cells around the points it was given).
  std::uint16_t& mutable_value(int ix, int iy) { return cells_[index(ix, iy)]; }
  // Index of a stored cell in values().
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy - stored_y0_) * static_cast<std::size_t>(stored_w_) +
           static_cast<std::size_t>(ix - stored_x0_);
  }
  // The stored cells, row-major over stored_box().
  const std::vector<std::uint16_t>& values() const { return cells_; }
  std::vector<std::uint16_t>& mutable_values() { return cells_; }

  // Grows (by doubling, keeping cells aligned) until p lies inside with `margin` cells to spare,
  // and extends the stored window (by at least half its size, or 64 cells) to those cells.
  void grow_to_include(const Eigen::Vector2f& p, int margin = 2);
  Box known_box() const;
  void note_known(int ix, int iy);
  std::size_t memory_bytes() const { return cells_.capacity() * sizeof(std::uint16_t); }
  // Frees spare capacity and crops the grid (and its stored window) to its known cells plus `margin`.
  void crop_to_known(int margin = 2);
  // Frees the cells: the grid becomes 0 x 0 (unknown everywhere), same resolution and origin.
  void release();

 private:
  double resolution_;
  double inv_resolution_;
  Eigen::Vector2d origin_;
  int width_, height_;
  int stored_x0_ = 0, stored_y0_ = 0, stored_w_ = 0, stored_h_ = 0;
  std::vector<std::uint16_t> cells_;  // stored_w_ x stored_h_
  Box known_;
};

}  // namespace flydar::slam
