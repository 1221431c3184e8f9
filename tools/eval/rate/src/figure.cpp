#include "flydar/eval_rate/figure.hpp"

#include <cmath>
#include <numbers>

#include "flydar/plot/figure.hpp"

namespace flydar::eval {
namespace {

double wrap_deg(double rad) {
  double d = std::remainder(rad, 2 * std::numbers::pi) * 180.0 / std::numbers::pi;
  return d;
}

}  // namespace

std::string write_rate_figure(const std::string& path, const TruthSeries& truth, const GyroTrace& gyro,
                              const std::vector<NamedEstimate>& estimates, const FigureOptions& o) {
  plot::Figure fig(o.width_px, o.height_px);
  fig.title(o.title.empty() ? "Spin rate estimation" : o.title);

  // Truth sampled on its own grid (decimated to about 20k points).
  std::vector<double> tt, tr;
  const auto& times = truth.times();
  const std::size_t stride = std::max<std::size_t>(1, times.size() / 20000);
  for (std::size_t i = 0; i < times.size(); i += stride) {
    tt.push_back(times[i]);
    tr.push_back(truth.rates()[i]);
  }
  const double t0 = tt.front();
  auto rel = [t0](const std::vector<double>& t) {
    std::vector<double> out(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) out[i] = t[i] - t0;
    return out;
  };
  const auto ttr = rel(tt);
  const auto tg = rel(gyro.t_s);

  const plot::Color est_colors[] = {plot::colors::cycle(0), plot::colors::cycle(1), plot::colors::cycle(3),
                                    plot::colors::cycle(4)};
  auto& rate = fig.add_panel("Rotation rate: truth, saturated gyro and estimates", "time (s)", "rate (Hz)");
  rate.line(tg, gyro.rate_hz, "gyro z (saturated)", plot::colors::cycle(2), 3.0);
  rate.line(ttr, tr, "truth", plot::colors::kBlack, 2.0);
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    rate.line(rel(estimates[k].series.t_s), estimates[k].series.rate_hz, estimates[k].name, est_colors[k % 4], 1.2);
  }
  rate.hline(o.gyro_limit_hz, "gyro limit").height_weight(1.4);

  auto& err = fig.add_panel("Rate error (estimate - truth)", "time (s)", "error (Hz)");
  double worst = 0.01;
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    const auto& s = estimates[k].series;
    std::vector<double> e(s.t_s.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      e[i] = s.tracking[i] ? s.rate_hz[i] - truth.rate_hz(s.t_s[i]) : std::numeric_limits<double>::quiet_NaN();
      if (std::isfinite(e[i])) worst = std::max(worst, std::abs(e[i]));
    }
    err.line(rel(s.t_s), e, estimates[k].name, est_colors[k % 4], 1.0);
  }
  err.hline(0.0);
  err.ylim(-std::min(worst, 0.25), std::min(worst, 0.25));

  // Zoom on one step of the command.
  const auto steps = truth.command_steps();
  int zi = o.zoom_step;
  if (zi < 0) {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (truth.command_hz(steps[i].first + 0.01) > o.gyro_limit_hz + 0.2) {
        zi = static_cast<int>(i);
        break;
      }
    }
  }
  if (zi >= 0 && static_cast<std::size_t>(zi) < steps.size()) {
    const double a = steps[static_cast<std::size_t>(zi)].first - o.zoom_before_s;
    const double b = steps[static_cast<std::size_t>(zi)].first + o.zoom_after_s;
    auto& zoom = fig.add_panel("Zoom on a step of the command (saturated gyro)", "time (s)", "rate (Hz)");
    std::vector<double> zt, zr;
    for (std::size_t i = 0; i < times.size(); ++i) {
      if (times[i] >= a && times[i] <= b) {
        zt.push_back(times[i] - t0);
        zr.push_back(truth.rates()[i]);
      }
    }
    zoom.line(zt, zr, "truth", plot::colors::kBlack, 2.0);
    for (std::size_t k = 0; k < estimates.size(); ++k) {
      const auto& s = estimates[k].series;
      std::vector<double> x, y;
      for (std::size_t i = 0; i < s.t_s.size(); ++i) {
        if (s.t_s[i] >= a && s.t_s[i] <= b) {
          x.push_back(s.t_s[i] - t0);
          y.push_back(s.rate_hz[i]);
        }
      }
      zoom.line(x, y, estimates[k].name, est_colors[k % 4], 1.5);
    }
    zoom.xlim(a - t0, b - t0).independent_x();
  }

  auto& head = fig.add_panel("Heading error (estimate - truth) where valid, clipped to +-30 deg", "time (s)",
                             "error (deg)");
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    const auto& s = estimates[k].series;
    std::vector<double> e(s.t_s.size());
    for (std::size_t i = 0; i < e.size(); ++i) {
      e[i] = (s.tracking[i] && s.heading_valid[i]) ? wrap_deg(s.heading_rad[i] - truth.heading_rad(s.t_s[i]))
                                                   : std::numeric_limits<double>::quiet_NaN();
    }
    head.line(rel(s.t_s), e, estimates[k].name, est_colors[k % 4], 1.0);
  }
  head.hline(0.0);
  head.ylim(-30.0, 30.0);
  fig.share_x();
  const auto st = fig.save_png(path);
  return st ? std::string() : st.error;
}

}  // namespace flydar::eval
