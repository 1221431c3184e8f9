#pragma once
// The single-point laser fixed to the body: one range per sample along the beam (body +x turned
// by yaw_deg) from its mounting offset.
//
// The beam is traced in 3D: its horizontal projection is cast through the occupancy grid (exact
// grid traversal, World::cast), walls are vertical, so the slant range is the horizontal distance
// over the cosine of the beam's elevation; a tilted beam may end on the floor (z = 0) or ceiling
// first. Measured range = true range + N(0, max(noise_min, noise_fraction * r)); no return
// (range 0, quality 0) beyond range_max_m or below range_min_m, at random (dropout_probability),
// more often at grazing incidence and near the maximum range. Quality falls with incidence and
// range (1..255).
#include <cstdint>

#include "flydar/sim/config.hpp"
#include "flydar/sim/types.hpp"
#include "flydar/sim/world.hpp"
#include "flight.hpp"
#include "rng.hpp"

namespace flydar::sim {

class LaserModel {
 public:
  LaserModel(const LaserConfig& config, double declination_rad, std::uint64_t seed);
  // The sample with this index measured at t_ns in flight state s.
  LaserSample measure(std::uint64_t index, std::int64_t t_ns, const FlightState& s, const World& world);

 private:
  LaserConfig cfg_;
  double declination_;
  Rng rng_;
  Eigen::Vector3d dir_b_;
};

}  // namespace flydar::sim
