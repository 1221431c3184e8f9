#include "picture_output.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/plot/map_render.hpp"

namespace flydar::sim::app {

PictureOutput::PictureOutput(std::string path, std::shared_ptr<const World> world, double declination_rad,
                             std::int64_t start_ns, std::int64_t end_ns, std::string title)
    : path_(std::move(path)),
      world_(std::move(world)),
      declination_(declination_rad),
      mid_ns_(start_ns + (end_ns - start_ns) / 2),
      title_(std::move(title)) {}

void PictureOutput::on_truth(const TruthState& s) {
  if (!trajectory_.empty() && s.t_ns - last_truth_ns_ < 100'000'000) return;  // 10 Hz is plenty
  last_truth_ns_ = s.t_ns;
  trajectory_.push_back({s.position_m.x(), s.position_m.y()});
}

void PictureOutput::on_laser(const LaserSample& l) {
  if (l.t_ns < mid_ns_ || swept_ >= kTwoPi) return;
  // One revolution from the middle of the run: accumulate the swept heading.
  if (scan_started_) swept_ += std::abs(wrap_pi(l.beam_heading_rad - last_heading_));
  scan_started_ = true;
  last_heading_ = l.beam_heading_rad;
  if (l.true_range_m <= 0 || l.hit_floor_or_ceiling) return;
  const double a = l.beam_angle_rad - declination_;  // magnetic -> world frame
  const double r = l.true_range_m;
  scan_.push_back({l.origin_m.x() + r * std::cos(a), l.origin_m.y() + r * std::sin(a)});
}

void PictureOutput::finish(std::int64_t) {
  if (written_) return;
  written_ = true;
  const OccupancyMap& m = world_->map();
  plot::GridView grid{m.width, m.height, m.resolution_m, m.origin.x_m, m.origin.y_m, m.cells.data()};
  plot::MapStyle style;
  style.px_per_cell = m.width < 400 ? 4 : 2;
  style.title = title_;
  plot::MapImage img(grid, style);
  img.trajectory(trajectory_, "hub trajectory", plot::colors::cycle(0), 2.0);
  img.points(scan_, "one revolution of laser hits", plot::colors::cycle(1), 3.0);
  if (auto st = img.save_png(path_); !st) spdlog::error("{}: {}", path_, st.error);
}

std::string PictureOutput::summary() const { return "picture: " + path_; }

}  // namespace flydar::sim::app
