#include "flydar/fuzz/targets.hpp"

#include <array>

namespace flydar::fuzz {

std::span<const Target> targets() {
  static const std::array<Target, 5> all{{
      {"mavlink_parser", &mavlink_parser},
      {"rplidar_parser", &rplidar_parser},
      {"carmen_reader", &carmen_reader},
      {"mcap_reader", &mcap_reader},
      {"config_loader", &config_loader},
  }};
  return all;
}

}  // namespace flydar::fuzz
