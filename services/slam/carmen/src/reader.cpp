#include "flydar/carmen/reader.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

namespace flydar::carmen {
namespace {

constexpr float kFlaserMaxRangeM = 81.9f;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.emplace_back(line, i, j - i);
    i = j;
  }
  return out;
}

bool to_double(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e;
}

bool to_int(const std::string& s, long& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  auto [p, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && p == e;
}

}  // namespace

std::optional<std::int64_t> parse_stamp_ns(const std::string& text) {
  const std::size_t dot = text.find('.');
  const std::string whole = text.substr(0, dot);
  long sec = 0;
  // Seconds beyond what int64 nanoseconds hold (year 2262) are malformed, not an overflow.
  constexpr long kMaxSec = std::numeric_limits<std::int64_t>::max() / 1'000'000'000 - 1;
  if (whole.empty() || !to_int(whole, sec) || sec < 0 || sec > kMaxSec) return std::nullopt;
  std::int64_t frac_ns = 0;
  if (dot != std::string::npos) {
    std::string frac = text.substr(dot + 1);
    if (frac.size() > 9) frac.resize(9);
    while (frac.size() < 9) frac.push_back('0');
    long f = 0;
    if (!to_int(frac, f) || f < 0) return std::nullopt;
    frac_ns = f;
  }
  return static_cast<std::int64_t>(sec) * 1'000'000'000 + frac_ns;
}

std::optional<LaserRecord> parse_laser_line(const std::string& line) {
  const auto t = split(line);
  if (t.empty()) return std::nullopt;
  LaserRecord r;
  r.kind = t[0];
  auto num = [&](std::size_t i, double& v) { return i < t.size() && to_double(t[i], v); };
  double start = 0.0, res = 0.0, max_range = 0.0;
  long n = 0;
  std::size_t i = 0;  // index of the first range
  if (t[0] == "ROBOTLASER1") {
    double fov = 0.0;
    if (t.size() < 9 || !num(2, start) || !num(3, fov) || !num(4, res) || !num(5, max_range) || !to_int(t[8], n)) {
      return std::nullopt;
    }
    i = 9;
  } else if (t[0] == "FLASER") {
    if (t.size() < 2 || !to_int(t[1], n)) return std::nullopt;
    i = 2;
    start = -std::numbers::pi / 2.0;
    res = n > 1 ? std::numbers::pi / static_cast<double>(n % 2 == 1 ? n - 1 : n) : 0.0;
    max_range = kFlaserMaxRangeM;
  } else {
    return std::nullopt;
  }
  if (n <= 0 || n > 100000 || i + static_cast<std::size_t>(n) > t.size()) return std::nullopt;
  r.ranges_m.resize(static_cast<std::size_t>(n));
  r.angles_rad.resize(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    double v = 0.0;
    if (!num(i + static_cast<std::size_t>(k), v)) return std::nullopt;
    r.ranges_m[static_cast<std::size_t>(k)] = static_cast<float>(v);
    r.angles_rad[static_cast<std::size_t>(k)] = static_cast<float>(start + static_cast<double>(k) * res);
  }
  std::size_t j = i + static_cast<std::size_t>(n);
  if (t[0] == "ROBOTLASER1") {
    long m = 0;
    if (j >= t.size() || !to_int(t[j], m) || m < 0) return std::nullopt;
    j += 1 + static_cast<std::size_t>(m);
  }
  Pose pose;
  if (!num(j, pose.x) || !num(j + 1, pose.y) || !num(j + 2, pose.theta)) return std::nullopt;
  // Timestamp: third field from the end (timestamp host logger_timestamp).
  if (t.size() < j + 6) return std::nullopt;
  const std::string& stamp = t[t.size() - 3];
  const auto ns = parse_stamp_ns(stamp);
  if (!ns || !to_double(stamp, r.stamp_s)) return std::nullopt;
  r.stamp_ns = *ns;
  r.odometry = pose;
  r.range_max_m = static_cast<float>(max_range);
  return r;
}

struct Reader::Impl {
  gzFile file = nullptr;
  double size = 1.0;
  std::vector<char> buffer = std::vector<char>(1 << 16);
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) throw std::runtime_error("cannot open CARMEN log '" + path + "'");
  impl_->size = std::max(1.0, static_cast<double>(st.st_size));
  impl_->file = gzopen(path.c_str(), "rb");
  if (!impl_->file) throw std::runtime_error("cannot open CARMEN log '" + path + "'");
  gzbuffer(impl_->file, 1 << 17);
}

Reader::~Reader() {
  if (impl_->file) gzclose(impl_->file);
}

double Reader::progress() const {
  return std::min(1.0, static_cast<double>(gzoffset(impl_->file)) / impl_->size);
}

bool Reader::read_line(std::string& line) {
  line.clear();
  while (true) {
    char* got = gzgets(impl_->file, impl_->buffer.data(), static_cast<int>(impl_->buffer.size()));
    if (!got) return !line.empty();
    line.append(got);
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
  }
}

bool Reader::next(LaserRecord& out) {
  std::string line;
  while (read_line(line)) {
    ++counters_.lines;
    std::size_t k = line.find_first_not_of(" \t");
    if (k == std::string::npos) continue;
    if (line[k] == '#') {
      ++counters_.comments;
      continue;
    }
    if (line.compare(k, 12, "ROBOTLASER1 ") == 0 || line.compare(k, 7, "FLASER ") == 0) {
      auto r = parse_laser_line(line);
      if (!r) {
        ++counters_.malformed;
        continue;
      }
      r->line = counters_.lines;
      ++counters_.lasers;
      out = std::move(*r);
      return true;
    }
    if (line.compare(k, 5, "ODOM ") == 0) {
      ++counters_.odometry;
    } else {
      ++counters_.other;
    }
  }
  return false;
}

std::vector<LaserRecord> read_all(const std::string& path, ReaderCounters* counters) {
  Reader reader(path);
  std::vector<LaserRecord> out;
  LaserRecord r;
  while (reader.next(r)) out.push_back(std::move(r));
  if (counters) *counters = reader.counters();
  return out;
}

}  // namespace flydar::carmen
