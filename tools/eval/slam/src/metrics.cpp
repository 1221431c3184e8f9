#include "flydar/eval/slam/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace flydar::eval::slam {
namespace {

std::int64_t stamp_to_ns(const std::string& t) {
  const auto dot = t.find('.');
  const long long sec = std::stoll(t.substr(0, dot));
  std::string frac = dot == std::string::npos ? "" : t.substr(dot + 1);
  frac.resize(9, '0');
  return sec * 1'000'000'000LL + std::stoll(frac);
}

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  if (v.empty()) return m;
  double sum = 0.0;
  for (double x : v) sum += x;
  m.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - m.mean) * (x - m.mean);
    m.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return m;
}

}  // namespace

std::vector<Relation> read_relations(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open relations '" + path + "'");
  std::vector<Relation> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto k = line.find_first_not_of(" \t\r");
    if (k == std::string::npos || line[k] == '#') continue;
    std::istringstream s(line);
    std::string t1, t2;
    double x, y, z, roll, pitch, yaw;
    if (!(s >> t1 >> t2 >> x >> y >> z >> roll >> pitch >> yaw)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 't1 t2 x y z roll pitch yaw'");
    }
    try {
      out.push_back({stamp_to_ns(t1), stamp_to_ns(t2), Rigid2{x, y, yaw}});
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": bad timestamp");
    }
  }
  return out;
}

long find_pose(const std::vector<StampedPose2>& poses, std::int64_t t, std::int64_t tolerance_ns) {
  auto it = std::lower_bound(poses.begin(), poses.end(), t,
                             [](const StampedPose2& p, std::int64_t v) { return p.stamp_ns < v; });
  long best = -1;
  std::int64_t best_d = tolerance_ns + 1;
  for (auto c : {it, it == poses.begin() ? it : it - 1}) {
    if (c == poses.end()) continue;
    const std::int64_t d = std::abs(c->stamp_ns - t);
    if (d < best_d) {
      best_d = d;
      best = static_cast<long>(c - poses.begin());
    }
  }
  return best;
}

std::vector<RelationError> relation_errors(const std::vector<StampedPose2>& trajectory,
                                           const std::vector<Relation>& relations, std::int64_t tolerance_ns,
                                           std::size_t* missing) {
  std::vector<StampedPose2> sorted = trajectory;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<RelationError> out;
  out.reserve(relations.size());
  std::size_t lost = 0;
  for (const auto& rel : relations) {
    const long i = find_pose(sorted, rel.t1_ns, tolerance_ns), j = find_pose(sorted, rel.t2_ns, tolerance_ns);
    if (i < 0 || j < 0) {
      ++lost;
      continue;
    }
    const Rigid2 delta = sorted[static_cast<std::size_t>(i)].pose.inverse() * sorted[static_cast<std::size_t>(j)].pose;
    const Rigid2 e = rel.delta.inverse() * delta;
    out.push_back({rel.t1_ns, rel.t2_ns, e.norm(), std::abs(e.theta) * 180.0 / std::numbers::pi});
  }
  if (missing) *missing = lost;
  return out;
}

RelationMetric relation_metric(const std::vector<StampedPose2>& trajectory, const std::vector<Relation>& relations,
                               std::int64_t tolerance_ns) {
  std::size_t missing = 0;
  const std::vector<RelationError> errors = relation_errors(trajectory, relations, tolerance_ns, &missing);
  return relation_metric(errors, missing);
}

RelationMetric relation_metric(const std::vector<RelationError>& errors, std::size_t missing) {
  RelationMetric m;
  m.missing = missing;
  std::vector<double> t, t2, r, r2;
  for (const auto& e : errors) {
    t.push_back(e.translation_m);
    t2.push_back(e.translation_m * e.translation_m);
    r.push_back(e.rotation_deg);
    r2.push_back(e.rotation_deg * e.rotation_deg);
  }
  m.relations = t.size();
  m.translation_m = mean_std(t);
  m.translation2_m2 = mean_std(t2);
  m.rotation_deg = mean_std(r);
  m.rotation2_deg2 = mean_std(r2);
  return m;
}

std::vector<RelationErrorBin> relation_errors_by_time(const std::vector<RelationError>& errors,
                                                      std::int64_t origin_ns, double bin_s) {
  if (!(bin_s > 0.0)) throw std::invalid_argument("relation_errors_by_time: bin_s must be > 0");
  std::map<std::pair<long long, long long>, RelationErrorBin> bins;
  const auto bin_of = [&](std::int64_t t) {
    return static_cast<long long>(std::floor(static_cast<double>(t - origin_ns) * 1e-9 / bin_s));
  };
  for (const auto& e : errors) {
    const auto key = std::make_pair(bin_of(e.t1_ns), bin_of(e.t2_ns));
    RelationErrorBin& b = bins[key];
    b.t1_s = static_cast<double>(key.first) * bin_s;
    b.t2_s = static_cast<double>(key.second) * bin_s;
    ++b.relations;
    b.translation_sum_m += e.translation_m;
    b.translation_max_m = std::max(b.translation_max_m, e.translation_m);
  }
  std::vector<RelationErrorBin> out;
  out.reserve(bins.size());
  for (const auto& [key, b] : bins) out.push_back(b);
  std::stable_sort(out.begin(), out.end(), [](const RelationErrorBin& a, const RelationErrorBin& b) {
    return a.translation_sum_m > b.translation_sum_m;
  });
  return out;
}

AteResult absolute_trajectory_error(const std::vector<StampedPose2>& estimate, const std::vector<StampedPose2>& truth,
                                    std::int64_t tolerance_ns) {
  std::vector<StampedPose2> sorted = truth;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<Eigen::Vector2d> e, g;
  for (const auto& p : estimate) {
    const long i = find_pose(sorted, p.stamp_ns, tolerance_ns);
    if (i < 0) continue;
    e.push_back(p.pose.translation());
    g.push_back(sorted[static_cast<std::size_t>(i)].pose.translation());
  }
  AteResult result;
  result.matched = e.size();
  if (e.empty()) return result;
  Eigen::Vector2d me = Eigen::Vector2d::Zero(), mg = Eigen::Vector2d::Zero();
  for (std::size_t k = 0; k < e.size(); ++k) {
    me += e[k];
    mg += g[k];
  }
  me /= static_cast<double>(e.size());
  mg /= static_cast<double>(g.size());
  // Best rotation: angle of sum of cross/dot products of the centred point pairs.
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const Eigen::Vector2d a = e[k] - me, b = g[k] - mg;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const double theta = e.size() > 1 ? std::atan2(sxy, sxx) : 0.0;
  const Rigid2 R{0.0, 0.0, theta};
  const Eigen::Vector2d t = mg - R * me;
  result.T_truth_estimate = {t.x(), t.y(), theta};
  double ss = 0.0;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double d = (result.T_truth_estimate * e[k] - g[k]).norm();
    ss += d * d;
    result.max_m = std::max(result.max_m, d);
  }
  result.rms_m = std::sqrt(ss / static_cast<double>(e.size()));
  return result;
}

}  // namespace flydar::eval::slam
