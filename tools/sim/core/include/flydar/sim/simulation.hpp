#pragma once
// A simulated Flydar: world + spin and flight + sensor models, stepped in simulated time.
// Deterministic from SimConfig::seed; never reads a clock; no I/O after construction.
//
//   auto world = World::load("lab");
//   SimConfig cfg = make_scenario("hover");
//   Simulation sim(cfg, world);
//   MySink sink;                       // on_truth / on_imu / on_laser, in time order
//   sim.run(sink);                     // whole scenario at full speed, or
//   sim.run_until(t_ns, sink);         // chunk by chunk (live mode paces this against the host clock)
//
// Each sensor draws its noise from its own random stream, so e.g. switching the laser off
// leaves the IMU stream unchanged.
#include <cstdint>
#include <memory>

#include "flydar/sim/config.hpp"
#include "flydar/sim/types.hpp"
#include "flydar/sim/world.hpp"

namespace flydar::sim {

struct SimStats {
  std::uint64_t imu = 0;               // IMU measurements emitted
  std::uint64_t laser = 0;             // laser samples emitted
  std::uint64_t laser_no_return = 0;   // of which without a return
  std::uint64_t truth = 0;
  std::uint64_t mag_samples = 0;       // magnetometer samples measured
  std::uint64_t mag_delivered = 0;     // of which delivered in an IMU message (fresh bits set)
  std::uint64_t gyro_clipped = 0;      // IMU messages with any gyro clipping bit
};

class Simulation {
 public:
  // Throws std::invalid_argument (inconsistent configuration, a path that leaves free space or is
  // too fast) or ConfigError (a CSV file that cannot be read).
  Simulation(const SimConfig& config, std::shared_ptr<const World> world);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  std::int64_t start_ns() const;
  std::int64_t end_ns() const;       // start + duration (the scenario's length unless set)
  std::int64_t now_ns() const;       // every event up to this instant has been emitted
  bool done() const { return now_ns() >= end_ns(); }
  double duration_s() const;

  // Emits every event with time <= min(t_ns, end_ns()) not yet emitted; returns how many.
  std::size_t run_until(std::int64_t t_ns, Sink& sink);
  std::size_t run(Sink& sink) { return run_until(end_ns(), sink); }

  const SimConfig& config() const;
  const World& world() const;
  const SimStats& stats() const;
  // Magnetic declination used for the world -> magnetic frame rotation, rad (east positive).
  double declination_rad() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flydar::sim
