// bench-sim: how much faster than real time the simulation runs, per scenario, with and without
// the 16 kHz laser, and the cost of the device encoders. Medians of --runs runs, side by side.
//
//   build/bin/bench-sim [--seconds 30] [--runs 3]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "flydar/sim/mavlink.hpp"
#include "flydar/sim/recording.hpp"
#include "flydar/sim/rplidar.hpp"

namespace {

using flydar::sim::ImuMeasurement;
using flydar::sim::LaserSample;

struct Counting : flydar::sim::Sink {
  std::uint64_t n = 0;
  void on_truth(const flydar::sim::TruthState&) override { ++n; }
  void on_imu(const ImuMeasurement&) override { ++n; }
  void on_laser(const LaserSample&) override { ++n; }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  double sim_s = 30.0;
  int runs = 3;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--seconds")) sim_s = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--runs")) runs = std::max(1, std::atoi(argv[i + 1]));
  }
  std::printf("simulation speed, %.0f s simulated, median of %d runs\n\n", sim_s, runs);
  std::printf("| scenario | world | laser | wall s | x real time | events/s |\n|---|---|---|---|---|---|\n");
  struct Case {
    const char* scenario;
    const char* world;
    bool laser;
  };
  const Case cases[] = {{"rig", "lab", false},    {"rig", "lab", true},       {"hover", "lab", false},
                        {"hover", "lab", true},   {"survey", "lab", true},    {"survey", "office", true}};
  for (const Case& c : cases) {
    auto world = flydar::sim::World::load(c.world);
    std::vector<double> wall;
    std::uint64_t events = 0;
    for (int r = 0; r < runs; ++r) {
      flydar::sim::SimConfig cfg = flydar::sim::make_scenario(c.scenario);
      cfg.duration_s = sim_s;
      cfg.laser.enabled = c.laser;
      const auto t0 = std::chrono::steady_clock::now();
      flydar::sim::Simulation sim(cfg, world);
      Counting sink;
      sim.run(sink);
      wall.push_back(seconds_since(t0));
      events = sink.n;
    }
    const double w = median(wall);
    std::printf("| %s | %s | %s | %.3f | %.1f | %.3g |\n", c.scenario, c.world, c.laser ? "16 kHz" : "off", w, sim_s / w,
                static_cast<double>(events) / w);
  }

  // Encoders: one simulated survey's data, encoded as the device / autopilot would.
  flydar::sim::SimConfig cfg = flydar::sim::make_scenario("survey");
  cfg.duration_s = std::min(sim_s, 20.0);
  const auto rec = flydar::sim::simulate(cfg, flydar::sim::World::load("lab"));
  std::printf("\nencoders over %.0f s of survey data (%zu laser samples, %zu IMU samples), median of %d runs\n\n",
              cfg.duration_s, rec.laser.size(), rec.imu.size(), runs);
  std::printf("| encoder | wall s | items/s | x real time |\n|---|---|---|---|\n");
  const char* modes[] = {"standard (4 kHz)", "express (8 kHz)", "ultra (16 kHz)"};
  const std::uint8_t mode_ids[] = {0, 1, 3};
  for (int k = 0; k < 3; ++k) {
    std::vector<double> wall;
    for (int r = 0; r < runs; ++r) {
      flydar::sim::rplidar::Device dev({}, cfg.laser.rate_hz);
      const auto t0 = std::chrono::steady_clock::now();
      dev.start_scan(mode_ids[k], 0);
      std::size_t bytes = 0;
      for (const auto& s : rec.laser) {
        dev.on_sample(s);
        for (auto& chunk : dev.take_output()) bytes += chunk.bytes.size();
      }
      wall.push_back(seconds_since(t0));
      if (bytes == 0) std::printf("(no output)\n");
    }
    const double w = median(wall);
    std::printf("| RPLIDAR %s | %.4f | %.3g | %.0f |\n", modes[k], w, static_cast<double>(rec.laser.size()) / w,
                cfg.duration_s / w);
  }
  std::vector<double> wall;
  for (int r = 0; r < runs; ++r) {
    flydar::sim::mavlink::Streamer streamer({}, cfg);
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t bytes = 0;
    for (const auto& m : rec.imu) {
      for (const auto& p : streamer.on_imu(m, true)) bytes += p.bytes.size();
    }
    wall.push_back(seconds_since(t0));
    if (bytes == 0) std::printf("(no output)\n");
  }
  const double w = median(wall);
  std::printf("| MAVLink HIGHRES_IMU v2 | %.4f | %.3g | %.0f |\n", w, static_cast<double>(rec.imu.size()) / w, cfg.duration_s / w);
  return 0;
}
