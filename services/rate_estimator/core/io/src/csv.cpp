#include "flydar/rate_estimator/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace flydar::rate::io {

std::vector<std::string> split_csv(std::string_view line) {
  std::vector<std::string> out;
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string_view f = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
    while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
    out.emplace_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool parse_numbers(const std::vector<std::string>& fields, std::vector<double>& out) {
  out.resize(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].empty()) {
      out[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    char* end = nullptr;
    errno = 0;
    out[i] = std::strtod(fields[i].c_str(), &end);
    if (end == fields[i].c_str() || *end != '\0') return false;
  }
  return true;
}

}  // namespace flydar::rate::io
