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
      stored_w_(cells),
      stored_h_(cells),
      cells_(static_cast<std::size_t>(cells) * cells, kUnknownValue) {
  // Align the origin to a multiple of the resolution so grids of one resolution share cell edges.
  const Eigen::Vector2d corner = center - 0.5 * resolution_m * Eigen::Vector2d(cells, cells);
  origin_ = Eigen::Vector2d(std::floor(corner.x() * inv_resolution_), std::floor(corner.y() * inv_resolution_)) *
            resolution_m;
}

ProbabilityGrid::ProbabilityGrid(double resolution_m, const Eigen::Vector2d& origin, int width, int height)
    : ProbabilityGrid(resolution_m, origin, width, height, Box{0, 0, width - 1, height - 1},
                      std::vector<std::uint16_t>(static_cast<std::size_t>(std::max(width, 0)) *
                                                     static_cast<std::size_t>(std::max(height, 0)),
                                                 kUnknownValue),
                      Box{}) {}

ProbabilityGrid::ProbabilityGrid(double resolution_m, const Eigen::Vector2d& origin, int width, int height,
                                 const Box& stored, std::vector<std::uint16_t> cells, const Box& known)
    : resolution_(resolution_m),
      inv_resolution_(1.0 / resolution_m),
      origin_(origin),
      width_(width),
      height_(height),
      stored_x0_(stored.x0),
      stored_y0_(stored.y0),
      stored_w_(stored.empty() ? 0 : stored.x1 - stored.x0 + 1),
      stored_h_(stored.empty() ? 0 : stored.y1 - stored.y0 + 1),
      cells_(std::move(cells)),
      known_(known) {
  if (width < 0 || height < 0 ||
      cells_.size() != static_cast<std::size_t>(stored_w_) * static_cast<std::size_t>(stored_h_)) {
    throw std::invalid_argument("ProbabilityGrid: cell count does not match the stored box");
  }
}

void ProbabilityGrid::release() {
  std::vector<std::uint16_t>().swap(cells_);
  width_ = height_ = 0;
  stored_x0_ = stored_y0_ = stored_w_ = stored_h_ = 0;
  known_ = {};
}

void ProbabilityGrid::grow_to_include(const Eigen::Vector2f& p, int margin) {
  Eigen::Array2i c = cell_of(p);
  if (c.x() < margin || c.y() < margin || c.x() >= width_ - margin || c.y() >= height_ - margin) {
    // The extent doubles (half the size on each side): the same sequence of origins whatever is stored.
    int new_w = width_, new_h = height_, off_x = 0, off_y = 0;
    while (c.x() + off_x < margin || c.x() + off_x >= new_w - margin) {
      off_x += new_w / 2;
      new_w *= 2;
    }
    while (c.y() + off_y < margin || c.y() + off_y >= new_h - margin) {
      off_y += new_h / 2;
      new_h *= 2;
    }
    origin_ -= resolution_ * Eigen::Vector2d(off_x, off_y);
    width_ = new_w;
    height_ = new_h;
    stored_x0_ += off_x;
    stored_y0_ += off_y;
    if (!known_.empty()) {
      known_.x0 += off_x;
      known_.x1 += off_x;
      known_.y0 += off_y;
      known_.y1 += off_y;
    }
    c += Eigen::Array2i(off_x, off_y);
  }
  // The stored window must hold the cells within `margin` of p.
  const Box need{c.x() - margin, c.y() - margin, c.x() + margin, c.y() + margin};
  const Box have = stored_box();
  if (need.x0 >= have.x0 && need.y0 >= have.y0 && need.x1 <= have.x1 && need.y1 <= have.y1) return;
  // Extend each side that falls short by at least half the window (or 64 cells), within the extent.
  const int step_x = std::max(stored_w_ / 2, 64), step_y = std::max(stored_h_ / 2, 64);
  Box next = have;
  if (stored_w_ == 0 || stored_h_ == 0) {
    next = need;
  } else {
    if (need.x0 < have.x0) next.x0 = std::min(need.x0, have.x0 - step_x);
    if (need.x1 > have.x1) next.x1 = std::max(need.x1, have.x1 + step_x);
    if (need.y0 < have.y0) next.y0 = std::min(need.y0, have.y0 - step_y);
    if (need.y1 > have.y1) next.y1 = std::max(need.y1, have.y1 + step_y);
  }
  next = {std::max(next.x0, 0), std::max(next.y0, 0), std::min(next.x1, width_ - 1), std::min(next.y1, height_ - 1)};
  const int w = next.x1 - next.x0 + 1, h = next.y1 - next.y0 + 1;
  std::vector<std::uint16_t> grown(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), kUnknownValue);
  for (int y = 0; y < stored_h_; ++y) {
    std::copy_n(cells_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * static_cast<std::size_t>(stored_w_)),
                stored_w_,
                grown.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y + stored_y0_ - next.y0) * static_cast<std::size_t>(w) +
                                                            static_cast<std::size_t>(stored_x0_ - next.x0)));
  }
  cells_.swap(grown);
  stored_x0_ = next.x0;
  stored_y0_ = next.y0;
  stored_w_ = w;
  stored_h_ = h;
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
  std::vector<std::uint16_t> cropped(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      cropped[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = value(x0 + x, y0 + y);
    }
  }
  cells_.swap(cropped);
  origin_ += resolution_ * Eigen::Vector2d(x0, y0);
  width_ = stored_w_ = w;
  height_ = stored_h_ = h;
  stored_x0_ = stored_y0_ = 0;
  known_ = {known_.x0 - x0, known_.y0 - y0, known_.x1 - x0, known_.y1 - y0};
}

}  // namespace flydar::slam
