#pragma once
// SLAM accuracy metrics.
//
// Relation metric of Kümmerle et al., "On measuring the accuracy of SLAM algorithms" (Autonomous
// Robots 27(4), 2009), as ../shared/data/slam-benchmark/README.md defines it: for every reference
// relation (i, j) with delta*_ij, the trajectory's delta_ij = x_i^-1 (+) x_j, the error
// e = delta*_ij^-1 (+) delta_ij; mean and sample standard deviation over all relations of
// |translation(e)| (m), its square (m^2), |rotation(e)| (deg) and its square (deg^2). Poses are
// looked up by the scan stamp within a tolerance (1 ms).
//
// Absolute trajectory error (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems",
// IROS 2012), in the plane: poses matched by stamp, the estimate aligned to the truth by the
// least-squares rigid motion of SE(2) (Umeyama, 1991, without scale), RMS of the position errors.
#include <cstdint>
#include <string>
#include <vector>

#include "flydar/slam/tum.hpp"

namespace flydar::eval::slam {

using flydar::slam::Rigid2;
using flydar::slam::StampedPose2;

struct Relation {
  std::int64_t t1_ns = 0;
  std::int64_t t2_ns = 0;
  Rigid2 delta;  // pose at t2 in the frame of the pose at t1
};

// "timestamp1 timestamp2 x y z roll pitch yaw" per line. Throws std::runtime_error naming the line.
std::vector<Relation> read_relations(const std::string& path);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // sample standard deviation
};

struct RelationMetric {
  std::size_t relations = 0;  // evaluated
  std::size_t missing = 0;    // a stamp without a pose within the tolerance
  MeanStd translation_m, translation2_m2, rotation_deg, rotation2_deg2;
};

RelationMetric relation_metric(const std::vector<StampedPose2>& trajectory, const std::vector<Relation>& relations,
                               std::int64_t tolerance_ns = 1'000'000);

// One relation's error, for the relations whose two stamps both found a pose.
struct RelationError {
  std::int64_t t1_ns = 0;
  std::int64_t t2_ns = 0;
  double translation_m = 0.0;  // |translation(e)|
  double rotation_deg = 0.0;   // |rotation(e)|
};

// Every relation's error, in the order of `relations` (missing ones left out; *missing counts them).
std::vector<RelationError> relation_errors(const std::vector<StampedPose2>& trajectory,
                                           const std::vector<Relation>& relations, std::int64_t tolerance_ns = 1'000'000,
                                           std::size_t* missing = nullptr);

// The metric of errors relation_errors() found (`missing`: the relations it left out).
RelationMetric relation_metric(const std::vector<RelationError>& errors, std::size_t missing);

// Where in a log the error lies: the relations grouped by the times of their two stamps, in bins of
// `bin_s` seconds from `origin_ns`, the bins with the largest sum of translational errors first.
struct RelationErrorBin {
  double t1_s = 0.0;  // bin starts, seconds after origin_ns
  double t2_s = 0.0;
  std::size_t relations = 0;
  double translation_sum_m = 0.0;
  double translation_max_m = 0.0;
};
std::vector<RelationErrorBin> relation_errors_by_time(const std::vector<RelationError>& errors,
                                                      std::int64_t origin_ns, double bin_s);

struct AteResult {
  std::size_t matched = 0;
  double rms_m = 0.0;
  double max_m = 0.0;
  Rigid2 T_truth_estimate;  // the alignment
};

AteResult absolute_trajectory_error(const std::vector<StampedPose2>& estimate, const std::vector<StampedPose2>& truth,
                                    std::int64_t tolerance_ns = 1'000'000);

// Index of the pose whose stamp is nearest `t` (poses sorted by stamp), or -1 if none lies within
// the tolerance.
long find_pose(const std::vector<StampedPose2>& poses, std::int64_t t, std::int64_t tolerance_ns);

}  // namespace flydar::eval::slam
