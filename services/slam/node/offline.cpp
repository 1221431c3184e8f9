#include "offline.hpp"

#include <algorithm>
#include <stdexcept>

#include "convert.hpp"
#include "flydar/carmen/reader.hpp"
#include "mcap_scans.hpp"

namespace flydar::slam {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

OfflineResult run_mcap(const std::string& input, Slam& slam, const std::function<void(double, std::size_t)>& progress) {
  OfflineResult result;
  std::int64_t first = 0, last = 0;
  const McapScanCounters c = read_mcap_scans(
      input,
      [&](const msg::PlanarScan& m) {
        const Scan scan = from_msg(m);
        if (result.scans_read == 0) first = scan.stamp_ns;
        last = std::max(last, scan.stamp_ns);
        slam.add_scan(scan);
        ++result.scans_read;
      },
      [&](double fraction) {
        if (progress) progress(fraction, result.scans_read);
      });
  slam.finish();
  result.undecodable_messages = c.undecodable;
  result.file_problems = c.problems;
  result.data_duration_s = result.scans_read > 0 ? static_cast<double>(last - first) * 1e-9 : 0.0;
  return result;
}

}  // namespace

std::vector<StampedPose2> to_stamped(const std::vector<TrajectoryPose>& poses) {
  std::vector<StampedPose2> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back({p.stamp_ns, p.pose});
  return out;
}

OfflineResult run_offline(const std::string& input, Slam& slam, const std::function<void(double, std::size_t)>& progress) {
  if (ends_with(input, ".mcap")) {
    OfflineResult result = run_mcap(input, slam, progress);
    result.trajectory = to_stamped(slam.trajectory());
    result.counters = slam.counters();
    return result;
  }
  if (!(ends_with(input, ".clf") || ends_with(input, ".clf.gz") || ends_with(input, ".log") ||
        ends_with(input, ".log.gz"))) {
    throw std::runtime_error("unknown input format '" + input +
                             "' (expected a CARMEN .clf or .clf.gz log or an MCAP .mcap recording)");
  }
  OfflineResult result;
  carmen::Reader reader(input);
  carmen::LaserRecord record;
  std::int64_t first = 0, last = 0;
  while (reader.next(record)) {
    Scan scan;
    scan.stamp_ns = record.stamp_ns;
    scan.ranges_m = std::move(record.ranges_m);
    scan.angles_rad = std::move(record.angles_rad);
    scan.range_max_m = record.range_max_m;
    if (record.odometry) scan.odometry = Rigid2{record.odometry->x, record.odometry->y, record.odometry->theta};
    if (result.scans_read == 0) first = scan.stamp_ns;
    last = std::max(last, scan.stamp_ns);
    slam.add_scan(scan);
    ++result.scans_read;
    if (progress && result.scans_read % 50 == 0) progress(reader.progress(), result.scans_read);
  }
  slam.finish();
  if (progress) progress(1.0, result.scans_read);
  result.trajectory = to_stamped(slam.trajectory());
  result.counters = slam.counters();
  result.malformed_lines = reader.counters().malformed;
  result.data_duration_s = result.scans_read > 0 ? static_cast<double>(last - first) * 1e-9 : 0.0;
  return result;
}

}  // namespace flydar::slam
