#pragma once
// Helpers for the simulator's tests: scratch files and quick configurations.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "flydar/sim/config.hpp"
#include "flydar/sim/world.hpp"

namespace flydar::sim::testing {

// A scratch folder named after the running test, removed at the end.
class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("flydar-sim-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  ~Scratch() { std::filesystem::remove_all(dir_); }
  std::string put(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

// A "custom" flight spinning at a constant rate at the lab's first survey point: no tilt, no
// laser, ideal magnetometer unless the test changes it.
inline SimConfig constant_spin(const Scratch& scratch, double rate_hz, double duration_s) {
  SimConfig c = make_scenario("custom");
  const std::string r = std::to_string(rate_hz);
  c.flight.rate_csv = scratch.put("rate_" + r + ".csv", "t_s,rate_hz\n0," + r + "\n1," + r + "\n");
  c.flight.tilt_rms_deg = 0.0;
  c.duration_s = duration_s;
  c.laser.enabled = false;
  return c;
}

inline std::shared_ptr<World> lab() {
  static std::shared_ptr<World> w = World::load("lab");
  return w;
}

}  // namespace flydar::sim::testing
