// bench-slam: the SLAM core on the public 2D benchmark (Kümmerle et al. 2009), beside
// Cartographer's published numbers. Each (dataset, odometry on/off) runs in its own child process
// so that its wall time, CPU time and peak RSS are its own.
//
//   bench-slam [--data DIR] [--datasets intel,aces,...] [--modes off,on] [--config FILE.yaml]
//              [--out DIR] [--tum-out DIR] [--trace-out DIR] [--seconds S]
//   With odometry the last column is the log's odometry alone (dead reckoning) under the same
//   relations: what using the odometry has to improve on.
//   --trace-out: a CSV per run, one line per scan: the local tracker's prediction and match beside
//   the odometry (where a run stalls, slips or distrusts its odometry); written by the child, so
//   its time counts in the run's. Beside it a CSV of the loop closures, each with its residual
//   after the final optimisation (how far the graph leaves the node from where the closure puts it).
//   --tum-out: the trajectories only (no map: peak RSS stays that of the SLAM run itself).
//   --seconds: only the first S seconds of each log (and the relations inside them), for fast
//   iteration; the full logs are the benchmark.
//   DIR: default $FLYDAR_DATA, else ../shared/data/slam-benchmark from the repository root.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "flydar/carmen/reader.hpp"
#include "flydar/common/cli.hpp"
#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/eval/slam/metrics.hpp"
#include "flydar/slam/config.hpp"
#include "flydar/slam/map_io.hpp"
#include "offline.hpp"

namespace fs = std::filesystem;
using namespace flydar;

namespace {

struct Dataset {
  std::string name, log, relations, title;
  double carto_t, carto_t_std, carto_r, carto_r_std, carto_ratio;  // ratio 0: not published
};

const std::vector<Dataset> kDatasets = {
    {"intel", "intel.clf.gz", "intel.relations", "Intel", 0.0229, 0.0239, 0.453, 1.335, 2691.0 / 179.0},
    {"aces", "aces.clf.gz", "aces.relations", "ACES", 0.0375, 0.0426, 0.373, 0.469, 1366.0 / 41.0},
    {"mit-csail", "mit-csail.clf.gz", "mit-csail.relations", "MIT CSAIL", 0.0319, 0.0363, 0.369, 0.365,
     424.0 / 35.0},
    {"fr079", "fr079.clf.gz", "fr079.relations", "Freiburg 079", 0.0452, 0.0354, 0.538, 0.718, 1061.0 / 62.0},
    {"fr-clinic", "fr-clinic.clf.gz", "fr-clinic.relations", "Freiburg hospital", 0.1078, 0.1943, 0.747, 2.047, 0.0},
};

std::string default_data_dir() {
  if (const char* env = std::getenv("FLYDAR_DATA")) return env;
  for (const char* rel : {"/../shared/data/slam-benchmark", "/../../shared/data/slam-benchmark"}) {
    const fs::path p = fs::path(std::string(FLYDAR_SOURCE_DIR) + rel);
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  }
  return std::string(FLYDAR_SOURCE_DIR) + "/../shared/data/slam-benchmark";
}

std::optional<slam::Rigid2> odometry_of(const carmen::LaserRecord& record) {
  if (!record.odometry) return std::nullopt;
  return slam::Rigid2{record.odometry->x, record.odometry->y, record.odometry->theta};
}

// The relations of `relations_path`; with `seconds` > 0 only those inside the trajectory's time.
std::vector<eval::slam::Relation> relations_within(const std::string& relations_path,
                                                   const std::vector<slam::StampedPose2>& trajectory, double seconds) {
  auto relations = eval::slam::read_relations(relations_path);
  if (seconds > 0.0 && !trajectory.empty()) {
    const std::int64_t end = trajectory.back().stamp_ns + 1'000'000;
    std::erase_if(relations, [&](const eval::slam::Relation& x) { return x.t1_ns > end || x.t2_ns > end; });
  }
  return relations;
}

// Child: runs one dataset and prints "key value" lines to fd.
// The first `seconds` of a log (0: all of it), as slam::run_offline() runs it.
// With `trace` (a CSV file name): one line per scan, the local tracker's view of it (see --help).
slam::OfflineResult run_excerpt(const std::string& log, slam::Slam& s, double seconds, const std::string& trace = {}) {
  if (seconds <= 0.0 && trace.empty()) return slam::run_offline(log, s);
  std::FILE* out = nullptr;
  if (!trace.empty()) {
    out = std::fopen(trace.c_str(), "w");
    if (!out) throw std::runtime_error("cannot write '" + trace + "'");
    std::fprintf(out,
                 "stamp_s,accepted,prediction,odometry_dx,odometry_dy,odometry_dtheta_deg,predicted_dx,predicted_dy,"
                 "predicted_dtheta_deg,matched_dx,matched_dy,matched_dtheta_deg,score,window_m,node,loop_closed\n");
  }
  std::optional<slam::Rigid2> previous_local, previous_odometry;
  slam::OfflineResult r;
  carmen::Reader reader(log);
  carmen::LaserRecord record;
  std::int64_t first = 0, last = 0;
  while (reader.next(record)) {
    if (r.scans_read == 0) first = record.stamp_ns;
    if (seconds > 0.0 && static_cast<double>(record.stamp_ns - first) * 1e-9 > seconds) break;
    slam::Scan scan;
    scan.stamp_ns = record.stamp_ns;
    scan.ranges_m = std::move(record.ranges_m);
    scan.angles_rad = std::move(record.angles_rad);
    scan.range_max_m = record.range_max_m;
    scan.odometry = odometry_of(record);
    last = std::max(last, scan.stamp_ns);
    const slam::ScanResult result = s.add_scan(scan);
    ++r.scans_read;
    if (out) {
      // Motions since the previous accepted scan, each in the frame of its own previous pose.
      const slam::Rigid2 nan{std::nan(""), std::nan(""), std::nan("")};
      const auto delta = [&](const std::optional<slam::Rigid2>& from, const slam::Rigid2& to) {
        return from ? from->inverse() * to : nan;
      };
      const double deg = 180.0 / std::numbers::pi;
      const slam::Rigid2 od = scan.odometry ? delta(previous_odometry, *scan.odometry) : nan;
      const slam::Rigid2 pd = result.accepted ? delta(previous_local, result.predicted_local_pose) : nan;
      const slam::Rigid2 md = result.accepted ? delta(previous_local, result.local_pose) : nan;
      std::fprintf(out, "%.6f,%d,%s,%.4f,%.4f,%.3f,%.4f,%.4f,%.3f,%.4f,%.4f,%.3f,%.4f,%.3f,%d,%d\n",
                   static_cast<double>(scan.stamp_ns) * 1e-9, result.accepted ? 1 : 0,
                   result.accepted ? result.prediction_source : result.reject_reason.c_str(), od.x, od.y, od.theta * deg,
                   pd.x, pd.y, pd.theta * deg, md.x, md.y, md.theta * deg, result.match_score, result.search_window_m,
                   result.node_added ? 1 : 0, result.loop_closed ? 1 : 0);
      if (result.accepted) {
        previous_local = result.local_pose;
        previous_odometry = scan.odometry;
      }
    }
  }
  if (out && std::fclose(out) != 0) throw std::runtime_error("cannot write '" + trace + "'");
  s.finish();
  r.trajectory = slam::to_stamped(s.trajectory());
  r.counters = s.counters();
  r.data_duration_s = static_cast<double>(last - first) * 1e-9;
  return r;
}

// The log's own odometry as the trajectory (dead reckoning), scored with the same relations (those
// inside the first `seconds`, if > 0): what the SLAM with odometry has to improve on. Runs in the
// parent, outside the child's measured time and memory.
eval::slam::RelationMetric odometry_alone(const std::string& log, const std::string& relations_path, double seconds) {
  std::vector<slam::StampedPose2> trajectory;
  carmen::Reader reader(log);
  carmen::LaserRecord record;
  std::int64_t first = 0;
  bool any = false;
  while (reader.next(record)) {
    if (!any) first = record.stamp_ns;
    any = true;
    if (seconds > 0.0 && static_cast<double>(record.stamp_ns - first) * 1e-9 > seconds) break;
    if (const auto pose = odometry_of(record)) trajectory.push_back({record.stamp_ns, *pose});
  }
  return eval::slam::relation_metric(trajectory, relations_within(relations_path, trajectory, seconds));
}

// With --trace-out: one line per loop closure, after the final optimisation (PoseGraph::loop_residual:
// where the closure puts its node, in the frame of the node's final estimate); `dropped`: by the
// pruning after the final optimisation (loop_prune_residual_m), the residual then against the
// graph solved without it.
void write_loop_closures(const std::string& path, const slam::PoseGraph& graph) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  std::fprintf(out,
               "node_stamp_s,node,submap,submap_first_stamp_s,submap_last_stamp_s,wide,score,residual_x_m,"
               "residual_y_m,residual_theta_deg,residual_m,dropped\n");
  const auto stamp_s = [&](int node) { return ns_to_s(graph.nodes()[static_cast<std::size_t>(node)].stamp_ns); };
  for (const auto& loop : graph.loop_closures()) {
    const auto& submap_nodes = graph.submaps()[static_cast<std::size_t>(loop.submap)].nodes;
    const slam::Rigid2 r = graph.loop_residual(loop);
    std::fprintf(out, "%.6f,%d,%d,%.6f,%.6f,%d,%.4f,%.4f,%.4f,%.3f,%.4f,%d\n", stamp_s(loop.node), loop.node,
                 loop.submap, stamp_s(submap_nodes.front()), stamp_s(submap_nodes.back()), loop.wide ? 1 : 0, loop.score,
                 r.x, r.y, rad_to_deg(r.theta), r.norm(), loop.dropped ? 1 : 0);
  }
  if (std::fclose(out) != 0) throw std::runtime_error("cannot write '" + path + "'");
}

void run_child(const Dataset& d, const std::string& dir, bool odometry, const slam::SlamConfig& base,
               const std::string& out_dir, const std::string& tum_dir, const std::string& trace_dir, double seconds,
               int fd) {
  slam::SlamConfig config = base;
  config.use_odometry = odometry;
  slam::Slam s(config);
  const std::string run_name = d.name + (odometry ? "-odom" : "-noodom");  // the stem of every file it writes
  const std::string trace = trace_dir.empty() ? std::string{} : trace_dir + "/" + run_name + ".trace.csv";
  const auto r = run_excerpt(dir + "/" + d.log, s, seconds, trace);
  if (!trace_dir.empty())
    write_loop_closures(trace_dir + "/" + run_name + ".loops.csv", s.graph());
  const auto m =
      eval::slam::relation_metric(r.trajectory, relations_within(dir + "/" + d.relations, r.trajectory, seconds));
  std::ostringstream o;
  o << "t " << m.translation_m.mean << " ts " << m.translation_m.std << " r " << m.rotation_deg.mean << " rs "
    << m.rotation_deg.std << " n " << m.relations << " missing " << m.missing << " dur " << r.data_duration_s
    << " scans " << r.scans_read << " accepted " << r.counters.scans_accepted << " nodes " << r.counters.nodes
    << " submaps " << r.counters.submaps << " loops " << r.counters.loop_closures << " searches "
    << r.counters.loop_searches << " odom_distrusted " << r.counters.odometry_distrusted << " odom_proven " << r.counters.odometry_proven << " odom_vindicated " << r.counters.odometry_vindicated
    << " gap_turns " << r.counters.gap_turns
    << " low_score " << r.counters.low_score_scans << " loops_dropped " << r.counters.loops_dropped
    << " matcher_builds " << s.graph().stats().matcher_builds << " wide_searches " << s.graph().stats().wide_loop_searches << " wide_candidates "
    << s.graph().stats().wide_loop_candidates << " wide_closures " << s.graph().stats().wide_loop_closures << " graph_mb "
    << static_cast<double>(s.memory_bytes()) / (1024.0 * 1024.0) << "\n";
  std::fprintf(stderr, "%s %s: %s", d.name.c_str(), odometry ? "on" : "off", o.str().c_str());
  if (!tum_dir.empty()) slam::write_tum(tum_dir + "/" + run_name + ".tum", r.trajectory);
  if (!out_dir.empty()) {
    const std::string stem = out_dir + "/" + run_name;
    slam::write_tum(stem + ".tum", r.trajectory);
    const auto map = s.map();
    // At most 4096 pixels a side (a diverged run's map can be hundreds of metres across).
    constexpr int kMaxSidePx = 4096;
    auto image = slam::render_map_within(map, kMaxSidePx);
    std::vector<slam::Rigid2> path;
    for (const auto& p : r.trajectory) path.push_back(p.pose);
    slam::draw_path(image, map, 1.0 / slam::cells_per_pixel(map, kMaxSidePx), path, {220, 30, 30});
    slam::write_png(stem + ".png", image);
  }
  const std::string text = o.str();
  if (::write(fd, text.data(), text.size()) < 0) std::_Exit(3);
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("bench-slam", [&] {
    CLI::App app{"SLAM benchmark on the Kümmerle et al. 2009 datasets, beside Cartographer"};
    std::string data = default_data_dir(), datasets = "intel,aces,mit-csail,fr079,fr-clinic", modes = "off,on";
    std::string config_path, out_dir, tum_dir, trace_dir;
    double seconds = 0.0;
    app.add_option("--data", data, "benchmark folder")->capture_default_str();
    app.add_option("--datasets", datasets, "comma-separated names")->capture_default_str();
    app.add_option("--modes", modes, "odometry modes: off, on or off,on")->capture_default_str();
    app.add_option("--config", config_path, "SLAM configuration YAML (default: built-in defaults)");
    app.add_option("--out", out_dir, "folder for trajectories (TUM) and map pictures (PNG)");
    app.add_option("--tum-out", tum_dir, "folder for the trajectories (TUM) only, no maps");
    app.add_option("--trace-out", trace_dir,
                   "folder for a per-scan trace (CSV) of each run: the odometry's, predicted and matched motion "
                   "since the previous accepted scan (each in the frame of its previous pose), score, search window, "
                   "where the prediction came from, node and loop closure; and one of the loop closures: node, "
                   "submap, score and residual after the final optimisation");
    app.add_option("--seconds", seconds, "only the first S seconds of each log (0: all)")->check(CLI::NonNegativeNumber);
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    slam::SlamConfig config;
    if (!config_path.empty()) config = slam::load_slam_config_file(config_path);
    if (!fs::exists(data)) {
      std::printf("benchmark data folder '%s' is absent: nothing measured\n", data.c_str());
      return 1;
    }
    if (!out_dir.empty()) fs::create_directories(out_dir);
    if (!tum_dir.empty()) fs::create_directories(tum_dir);
    if (!trace_dir.empty()) fs::create_directories(trace_dir);
    std::printf("data: %s\n", data.c_str());
    std::printf("%-18s %-5s %-21s %-21s %-15s %-15s %8s %8s %8s %7s %6s %6s %10s  %s\n", "dataset", "odom",
                "trans err m (ours)", "trans err m (carto)", "rot deg (ours)", "rot deg (carto)", "ratio", "cpu", "carto",
                "RSS MB", "loops", "nodes", "relations", "odometry alone m / deg");
    int failures = 0;
    for (const auto& d : kDatasets) {
      if (("," + datasets + ",").find("," + d.name + ",") == std::string::npos) continue;
      for (const bool odom : {false, true}) {
        if (("," + modes + ",").find(odom ? ",on," : ",off,") == std::string::npos) continue;
        int fds[2];
        if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
        std::fflush(stdout);
        const auto t0 = std::chrono::steady_clock::now();
        const pid_t pid = ::fork();
        if (pid == 0) {
          ::close(fds[0]);
          try {
            run_child(d, data, odom, config, out_dir, tum_dir, trace_dir, seconds, fds[1]);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "bench-slam: %s: %s\n", d.name.c_str(), e.what());
            std::_Exit(2);
          }
          std::_Exit(0);
        }
        ::close(fds[1]);
        std::string text;
        char buf[4096];
        ssize_t k;
        while ((k = ::read(fds[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(k));
        ::close(fds[0]);
        int status = 0;
        struct rusage ru {};
        ::wait4(pid, &status, 0, &ru);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
          std::printf("%-18s %-5s FAILED (status %d)\n", d.title.c_str(), odom ? "on" : "off", status);
          ++failures;
          continue;
        }
        std::istringstream in(text);
        std::string key;
        double t = 0, ts = 0, r = 0, rs = 0, dur = 0, loops = 0, nodes = 0, n = 0, missing = 0, v = 0;
        while (in >> key >> v) {
          if (key == "t") t = v;
          if (key == "ts") ts = v;
          if (key == "r") r = v;
          if (key == "rs") rs = v;
          if (key == "dur") dur = v;
          if (key == "loops") loops = v;
          if (key == "nodes") nodes = v;
          if (key == "n") n = v;
          if (key == "missing") missing = v;
        }
        char ours_t[32], carto_t[32], ours_r[32], carto_r[32], carto_ratio[16];
        std::snprintf(ours_t, sizeof ours_t, "%.4f +- %.4f", t, ts);
        std::snprintf(carto_t, sizeof carto_t, "%.4f +- %.4f", d.carto_t, d.carto_t_std);
        std::snprintf(ours_r, sizeof ours_r, "%.3f +- %.3f", r, rs);
        std::snprintf(carto_r, sizeof carto_r, "%.3f +- %.3f", d.carto_r, d.carto_r_std);
        if (d.carto_ratio > 0) {
          std::snprintf(carto_ratio, sizeof carto_ratio, "%.1fx", d.carto_ratio);
        } else {
          std::snprintf(carto_ratio, sizeof carto_ratio, "-");
        }
        // "ratio": data duration / wall time; "cpu": data duration / CPU time of the child (the
        // figure to compare on a shared machine).
        const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                           1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
        // With odometry: the log's odometry alone, scored the same way (in this process, after the
        // child: not in its time or memory).
        char alone[48] = "-";
        if (odom) {
          const auto a = odometry_alone(data + "/" + d.log, data + "/" + d.relations, seconds);
          if (a.relations > 0) std::snprintf(alone, sizeof alone, "%.4f / %.3f", a.translation_m.mean, a.rotation_deg.mean);
        }
        std::printf("%-18s %-5s %-21s %-21s %-15s %-15s %7.1fx %7.1fx %8s %7.0f %6.0f %6.0f %5.0f/%-4.0f  %-22s%s\n",
                    d.title.c_str(), odom ? "on" : "off", ours_t, carto_t, ours_r, carto_r, dur / wall,
                    dur / std::max(cpu, 1e-3), carto_ratio, static_cast<double>(ru.ru_maxrss) / 1024.0, loops, nodes, n,
                    n + missing, alone, t <= d.carto_t ? "" : "  (worse)");
        std::fflush(stdout);
      }
    }
    return failures ? 1 : 0;
  });
}
