#pragma once
// TUM trajectory text: one pose a line, "t x y z qx qy qz qw" (t in s, position in m, unit
// quaternion); planar poses have z = 0 and a rotation about z. '#' lines are comments.
#include <cstdint>
#include <string>
#include <vector>

#include "flydar/slam/rigid2.hpp"

namespace flydar::slam {

struct StampedPose2 {
  std::int64_t stamp_ns = 0;
  Rigid2 pose;
};

// Writes the poses (stamps printed with 9 decimals). Throws std::runtime_error if it cannot write.
void write_tum(const std::string& path, const std::vector<StampedPose2>& poses);
// Reads a TUM file, projecting each pose onto the plane (yaw from the quaternion). Throws
// std::runtime_error on a missing file or a malformed line (naming the line).
std::vector<StampedPose2> read_tum(const std::string& path);

}  // namespace flydar::slam
