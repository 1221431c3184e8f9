#pragma once
// A PNG picture of the run: the world map, the flown hub trajectory, and the laser's true hit
// points over the revolution nearest the middle of the run (in the world frame, north up).
#include <string>
#include <vector>

#include "flydar/plot/canvas.hpp"
#include "flydar/sim/world.hpp"
#include "output.hpp"

namespace flydar::sim::app {

class PictureOutput : public Output {
 public:
  PictureOutput(std::string path, std::shared_ptr<const World> world, double declination_rad, std::int64_t start_ns,
                std::int64_t end_ns, std::string title);
  void on_truth(const TruthState& s) override;
  void on_laser(const LaserSample& l) override;
  void finish(std::int64_t now_ns) override;
  std::string summary() const override;

 private:
  std::string path_;
  std::shared_ptr<const World> world_;
  double declination_;
  std::int64_t mid_ns_;
  std::string title_;
  std::vector<plot::Point> trajectory_;
  std::vector<plot::Point> scan_;
  std::int64_t last_truth_ns_ = 0;
  bool scan_started_ = false;
  double swept_ = 0.0;
  double last_heading_ = 0.0;
  bool written_ = false;
};

}  // namespace flydar::sim::app
