#include "flydar/rate_estimator/io/estimate_csv.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "flydar/common/frames.hpp"
#include "flydar/rate_estimator/io/csv.hpp"

namespace flydar::rate::io {

void write_estimate_header(std::ostream& out) {
  out << "t_s,rate_hz,heading_rad,rate_rad_s,state,method,heading_valid,gyro_bias_rad_s,rate_variance,"
         "heading_variance,gyro_saturated,revolution\n";
}

void write_estimate_row(std::ostream& out, const RateOutput& o) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%lld.%09lld,%.6f,%.6f,%.6f,%s,%s,%d,%.6g,%.6g,%.6g,%d,%u\n",
                static_cast<long long>(o.t_ns / 1'000'000'000), static_cast<long long>(o.t_ns % 1'000'000'000),
                rad_s_to_hz(o.rate_rad_s), o.heading_rad, o.rate_rad_s, to_string(o.state), to_string(o.method),
                o.heading_valid ? 1 : 0, o.gyro_bias_rad_s, o.rate_variance, o.heading_variance,
                o.gyro_saturated ? 1 : 0, o.revolution);
  out << buf;
}

std::optional<State> parse_state(const std::string& s) {
  if (s == "initialising") return State::Initialising;
  if (s == "tracking") return State::Tracking;
  if (s == "lost") return State::Lost;
  return std::nullopt;
}

EstimateCsvReader::EstimateCsvReader(std::istream& in) : in_(in) {
  std::string header;
  if (!std::getline(in_, header)) throw std::runtime_error("empty estimate CSV (no header line)");
  const auto names = split_csv(header);
  columns_ = names.size();
  auto col = [&](const char* name) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  };
  t_ = col("t_s");
  hz_ = col("rate_hz");
  heading_ = col("heading_rad");
  state_ = col("state");
  method_ = col("method");
  valid_ = col("heading_valid");
  bias_ = col("gyro_bias_rad_s");
  rvar_ = col("rate_variance");
  hvar_ = col("heading_variance");
  sat_ = col("gyro_saturated");
  rev_ = col("revolution");
  for (auto [idx, name] : {std::pair{t_, "t_s"}, {hz_, "rate_hz"}, {heading_, "heading_rad"}, {state_, "state"},
                           {valid_, "heading_valid"}}) {
    if (idx < 0) throw std::runtime_error(std::string("estimate CSV has no ") + name + " column");
  }
}

std::optional<RateOutput> EstimateCsvReader::next() {
  std::string line;
  while (std::getline(in_, line)) {
    if (line.empty()) continue;
    const auto f = split_csv(line);
    if (f.size() < columns_) {
      ++bad_;
      continue;
    }
    auto num = [&](int i, double d = 0.0) {
      if (i < 0) return d;
      char* end = nullptr;
      const double v = std::strtod(f[static_cast<std::size_t>(i)].c_str(), &end);
      return end && *end == '\0' ? v : std::nan("");
    };
    RateOutput o;
    // t_s "seconds.nanoseconds": split to keep nanoseconds exact.
    const std::string& ts = f[static_cast<std::size_t>(t_)];
    const auto dot = ts.find('.');
    char* end = nullptr;
    const long long sec = std::strtoll(ts.substr(0, dot).c_str(), &end, 10);
    long long frac = 0;
    if (dot != std::string::npos) {
      std::string digits = ts.substr(dot + 1);
      digits.resize(9, '0');
      frac = std::strtoll(digits.c_str(), nullptr, 10);
    }
    o.t_ns = sec * 1'000'000'000LL + (ts.front() == '-' ? -frac : frac);
    o.rate_rad_s = hz_to_rad_s(num(hz_));
    o.heading_rad = num(heading_);
    const auto st = parse_state(f[static_cast<std::size_t>(state_)]);
    if (!st || !std::isfinite(o.rate_rad_s)) {
      ++bad_;
      continue;
    }
    o.state = *st;
    o.method = method_ >= 0 && f[static_cast<std::size_t>(method_)] == "paper" ? Method::Paper : Method::Own;
    o.heading_valid = num(valid_) != 0.0;
    o.gyro_bias_rad_s = num(bias_);
    o.rate_variance = num(rvar_);
    o.heading_variance = num(hvar_);
    o.gyro_saturated = num(sat_) != 0.0;
    o.revolution = static_cast<std::uint32_t>(num(rev_));
    return o;
  }
  return std::nullopt;
}

}  // namespace flydar::rate::io
