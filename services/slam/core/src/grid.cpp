#include "flydar/slam/grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flydar::slam {
namespace {
constexpr float kValueScale = static_cast<float>(kUpdateMarker - 2) / (kMaxProbability - kMinProbability);

float odds(float p) { return p / (1.0f - p); }
float probability_from_odds(float o) { return o / (1.0f + o); }
}  // namespace

std::uint16_t probability_to_value(float p) {
  p = std::clamp(p, kMinProbability, kMaxProbability);
  return static_cast<std::uint16_t>(std::lround((p - kMinProbability) * kValueScale) + 1);
}

const std::vector<float>& value_to_probability_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kUpdateMarker);
    t[0] = kMinProbability;
    for (std::size_t v = 1; v < t.size(); ++v) {
      t[v] = kMinProbability + static_cast<float>(v - 1) / kValueScale;
    }
    return t;
  }();
  return table;
}

float value_to_probability(std::uint16_t v) { return value_to_probability_table()[v & (kUpdateMarker - 1)]; }

std::vector<std::uint16_t> odds_update_table(float p) {
  std::vector<std::uint16_t> table(kUpdateMarker);
  table[0] = static_cast<std::uint16_t>(probability_to_value(p) + kUpdateMarker);
  for (std::size_t v = 1; v < table.size(); ++v) {
    const float prior = value_to_probability(static_cast<std::uint16_t>(v));
    const float posterior = probability_from_odds(odds(prior) * odds(p));
    table[v] = static_cast<std::uint16_t>(probability_to_value(posterior) + kUpdateMarker);
  }
  return table;
}

ProbabilityGrid::ProbabilityGrid(double resolution_m, const Eigen::Vector2d& center, int cells)
    : resolution_(resolution_m),
      inv_resolution_(1.0 / resolution_m),
      width_(cells),
      height_(cells),
      cells_(static_cast<std::size_t>(cells) * cells, kUnknownValue) {
  // Align the origin to a multiple of the resolution so grids of one resolution share cell edges.
  const Eigen::Vector2d corner = center - 0.5 * resolution_m * Eigen::Vector2d(cells, cells);
  origin_ = Eigen::Vector2d(std::floor(corner.x() * inv_resolution_), std::floor(corner.y() * inv_resolution_)) *
            resolution_m;
}

ProbabilityGrid::ProbabilityGrid(double resolution_m, const Eigen::Vector2d& origin, int width, int height,
                                 std::vector<std::uint16_t> cells, const Box& known)
    : resolution_(resolution_m),
      inv_resolution_(1.0 / resolution_m),
      origin_(origin),
      width_(width),
      height_(height),
      cells_(std::move(cells)),
      known_(known) {
  if (width < 0 || height < 0 || cells_.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("ProbabilityGrid: cell count does not match width x height");
  }
}

void ProbabilityGrid::release() {
  std::vector<std::uint16_t>().swap(cells_);
  width_ = 0;
  height_ = 0;
  known_ = {};
}

void ProbabilityGrid::grow_to_include(const Eigen::Vector2f& p, int margin) {
  Eigen::Array2i c = cell_of(p);
  if (c.x() >= margin && c.y() >= margin && c.x() < width_ - margin && c.y() < height_ - margin) return;
  int new_w = width_, new_h = height_, off_x = 0, off_y = 0;
  while (c.x() + off_x < margin || c.x() + off_x >= new_w - margin) {
    off_x += new_w / 2;  // grow by half the size on each side
    new_w *= 2;
  }
  while (c.y() + off_y < margin || c.y() + off_y >= new_h - margin) {
    off_y += new_h / 2;
    new_h *= 2;
  }
  std::vector<std::uint16_t> grown(static_cast<std::size_t>(new_w) * new_h, kUnknownValue);
  for (int y = 0; y < height_; ++y) {
    std::copy_n(cells_.begin() + static_cast<std::ptrdiff_t>(index(0, y)), width_,
                grown.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y + off_y) * new_w + off_x));
  }
  cells_.swap(grown);
  origin_ -= resolution_ * Eigen::Vector2d(off_x, off_y);
  width_ = new_w;
  height_ = new_h;
  if (!known_.empty()) {
    known_.x0 += off_x;
    known_.x1 += off_x;
    known_.y0 += off_y;
    known_.y1 += off_y;
  }
}

void ProbabilityGrid::note_known(int ix, int iy) {
  if (known_.empty()) {
    known_ = {ix, iy, ix, iy};
    return;
  }
  known_.x0 = std::min(known_.x0, ix);
  known_.y0 = std::min(known_.y0, iy);
  known_.x1 = std::max(known_.x1, ix);
  known_.y1 = std::max(known_.y1, iy);
}

ProbabilityGrid::Box ProbabilityGrid::known_box() const { return known_; }

void ProbabilityGrid::crop_to_known(int margin) {
  if (known_.empty()) return;
  const int x0 = std::max(0, known_.x0 - margin), y0 = std::max(0, known_.y0 - margin);
  const int x1 = std::min(width_ - 1, known_.x1 + margin), y1 = std::min(height_ - 1, known_.y1 + margin);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<std::uint16_t> cropped(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    std::copy_n(cells_.begin() + static_cast<std::ptrdiff_t>(index(x0, y0 + y)), w,
                cropped.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * w));
  }
  cells_.swap(cropped);
  origin_ += resolution_ * Eigen::Vector2d(x0, y0);
  width_ = w;
  height_ = h;
  known_ = {known_.x0 - x0, known_.y0 - y0, known_.x1 - x0, known_.y1 - y0};
}

}  // namespace flydar::slam
