#include "flydar/eval_rate/report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/eval_rate/crb.hpp"
#include "flydar/rate_estimator/io/estimate_csv.hpp"
#include "flydar/rate_estimator/io/imu_file.hpp"

namespace flydar::eval {

EstimateSeries read_estimate_csv(const std::string& path, double time_offset_s) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  rate::io::EstimateCsvReader r(in);
  EstimateSeries s;
  while (auto o = r.next()) {
    s.t_s.push_back(ns_to_s(o->t_ns) + time_offset_s);
    s.rate_hz.push_back(rad_s_to_hz(o->rate_rad_s));
    s.heading_rad.push_back(o->heading_rad);
    s.tracking.push_back(o->state == rate::State::Tracking);
    s.heading_valid.push_back(o->heading_valid);
  }
  if (s.t_s.empty()) throw std::runtime_error(path + ": no estimates");
  return s;
}

GyroTrace read_gyro_trace(const std::string& path, double time_offset_s) {
  rate::io::ImuFileReader r(path);
  GyroTrace g;
  while (auto s = r.next()) {
    g.t_s.push_back(ns_to_s(s->t_ns) + time_offset_s);
    g.rate_hz.push_back(rad_s_to_hz(s->gyro_z_rad_s));
  }
  return g;
}

void print_metrics_table(std::ostream& out, const std::vector<MetricsRow>& rows, const CrbSettings& crb) {
  const bool with_crb = crb.amplitude_g > 0 && crb.noise_g > 0 && crb.mag_hz > 0;
  out << "| estimate | RMS rate error (Hz) | max (Hz) | steady RMS (Hz) | steady std (Hz) |";
  if (with_crb) out << " CRB " << crb.window_s << " s (Hz) | std / CRB |";
  out << " settling to 1% (s, median) | heading RMS (deg) | tracking |\n|---|---|---|---|---|";
  if (with_crb) out << "---|---|";
  out << "---|---|---|\n";
  char buf[512];
  for (const auto& r : rows) {
    std::snprintf(buf, sizeof buf, "| %s | %.4f | %.3f | %.4f | %.4f |", r.name.c_str(), r.m.rms_rate_hz,
                  r.m.max_abs_rate_hz, r.m.steady_rms_hz, r.m.steady_std_hz);
    out << buf;
    if (with_crb) {
      const double bound = crb_frequency_std_hz(crb.amplitude_g, crb.noise_g, crb.mag_hz, crb.window_s, r.axes);
      std::snprintf(buf, sizeof buf, " %.5f | %.2f |", bound, r.m.steady_std_hz / bound);
      out << buf;
    }
    std::snprintf(buf, sizeof buf, " %.3f | %.2f | %.1f%% |\n", r.m.settling_median_s, r.m.heading_rms_deg,
                  100.0 * r.m.tracking_fraction);
    out << buf;
  }
}

}  // namespace flydar::eval
