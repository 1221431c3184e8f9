#include "flydar/eval_rate/truth_csv.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "flydar/rate_estimator/io/csv.hpp"

namespace flydar::eval {

TruthSeries read_truth_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::vector<std::string> names;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    names = rate::io::split_csv(line);
    break;
  }
  auto col = [&](const char* n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  };
  const int t_ns = col("t_ns"), t_s = col("t_s"), hz = col("rate_hz"), rad = col("rate_rad_s"),
            heading = col("heading_rad"), cmd = col("rate_command_hz");
  if (t_ns < 0 && t_s < 0) throw std::runtime_error(path + ": no t_ns or t_s column");
  if (hz < 0 && rad < 0) throw std::runtime_error(path + ": no rate_hz or rate_rad_s column");
  if (heading < 0) throw std::runtime_error(path + ": no heading_rad column");
  std::vector<double> t, r, h, c;
  std::vector<double> v;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto f = rate::io::split_csv(line);
    if (f.size() < names.size() || !rate::io::parse_numbers(f, v)) continue;
    auto at = [&](int i) { return v[static_cast<std::size_t>(i)]; };
    t.push_back(t_ns >= 0 ? at(t_ns) * 1e-9 : at(t_s));
    r.push_back(hz >= 0 ? at(hz) : at(rad) / (2 * std::numbers::pi));
    h.push_back(at(heading));
    if (cmd >= 0) c.push_back(at(cmd));
  }
  if (t.size() < 2) throw std::runtime_error(path + ": fewer than two truth rows");
  return TruthSeries(std::move(t), std::move(r), std::move(h), std::move(c));
}

}  // namespace flydar::eval
