#pragma once
// est.csv: the rate estimator's offline output, one row per tick after a header line:
//   t_s,rate_hz,heading_rad,rate_rad_s,state,method,heading_valid,gyro_bias_rad_s,
//   rate_variance,heading_variance,gyro_saturated,revolution
// t_s is the tick instant on the host clock (UTC seconds; for a recording without arrival
// times, the autopilot's clock); state is initialising|tracking|lost; method paper|own.
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate::io {

void write_estimate_header(std::ostream& out);
void write_estimate_row(std::ostream& out, const RateOutput& o);

// Reads est.csv back (columns by name: t_s, rate_hz, heading_rad, state, heading_valid required).
class EstimateCsvReader {
 public:
  explicit EstimateCsvReader(std::istream& in);  // throws std::runtime_error on a bad header
  std::optional<RateOutput> next();
  std::uint64_t bad_lines() const { return bad_; }

 private:
  std::istream& in_;
  int t_ = -1, hz_ = -1, heading_ = -1, state_ = -1, method_ = -1, valid_ = -1, bias_ = -1, rvar_ = -1, hvar_ = -1,
      sat_ = -1, rev_ = -1;
  std::size_t columns_ = 0;
  std::uint64_t bad_ = 0;
};

std::optional<State> parse_state(const std::string& s);

}  // namespace flydar::rate::io
