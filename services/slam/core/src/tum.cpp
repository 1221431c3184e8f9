#include "flydar/slam/tum.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace flydar::slam {

void write_tum(const std::string& path, const std::vector<StampedPose2>& poses) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write trajectory '" + path + "'");
  for (const auto& p : poses) {
    const long long sec = p.stamp_ns / 1'000'000'000;
    const long long nsec = p.stamp_ns % 1'000'000'000;
    std::fprintf(f, "%lld.%09lld %.6f %.6f 0 0 0 %.9f %.9f\n", sec, nsec, p.pose.x, p.pose.y,
                 std::sin(p.pose.theta / 2.0), std::cos(p.pose.theta / 2.0));
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write trajectory '" + path + "'");
}

std::vector<StampedPose2> read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open trajectory '" + path + "'");
  std::vector<StampedPose2> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto k = line.find_first_not_of(" \t\r");
    if (k == std::string::npos || line[k] == '#') continue;
    std::istringstream s(line);
    std::string t;
    double x, y, z, qx, qy, qz, qw;
    if (!(s >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 't x y z qx qy qz qw'");
    }
    // Stamp text -> ns exactly (seconds and fraction separately).
    const auto dot = t.find('.');
    const long long sec = std::stoll(t.substr(0, dot));
    std::string frac = dot == std::string::npos ? "" : t.substr(dot + 1);
    frac.resize(9, '0');
    StampedPose2 p;
    p.stamp_ns = sec * 1'000'000'000LL + std::stoll(frac);
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    p.pose = {x, y, yaw};
    out.push_back(p);
  }
  return out;
}

}  // namespace flydar::slam
