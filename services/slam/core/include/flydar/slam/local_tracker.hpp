#pragma once
// Local SLAM (Hess et al., ICRA 2016, sections IV-V): predicts the pose of each scan (odometry if
// given and consistent with the constant-velocity extrapolation, else that extrapolation; odometry
// whose rotation has agreed with the matches lately gets a stronger translation prior), de-skews
// scans with per-point times with that constant velocity (deskew.hpp), matches the scan against the older active submap
// (branch-and-bound correlative search in a window around the prediction with a prior on the offset,
// then continuous refinement), and, when the motion filter lets it through, inserts it into
// the active submaps and hands it on as a node of the pose graph. Poses are in the local frame,
// which drifts; the pose graph corrects it.
#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "flydar/slam/config.hpp"
#include "flydar/slam/deskew.hpp"
#include "flydar/slam/submaps.hpp"

namespace flydar::slam {

struct NodeInfo {
  Rigid2 local_pose;                               // T_local_sensor
  // The match's information on the translation (local frame; xx, xy, yy), when it was matched
  // with surface normals and has no point times (the public logs without odometry); zeros
  // otherwise. The pose graph weights the node's local constraints by it (local_information_floor,
  // config.hpp).
  std::array<double, 3> translation_information{};
  PointCloud returns;                              // sensor frame (for the map)
  PointCloud misses;
  PointCloud loop_points;                          // sensor frame, reduced for loop closure
  std::vector<std::shared_ptr<Submap>> submaps;    // the submaps it was inserted into
  std::shared_ptr<Submap> finished;                // a submap finished by this insertion
};

struct LocalResult {
  bool ok = false;
  std::string reject_reason;  // when !ok: "huge_jump", "too_few_points"
  bool odometry_distrusted = false;  // the odometry disagreed with the motion so far: not used
  // It disagreed, but the match from the odometry's pose scored higher than the one from the
  // extrapolation (odometry_disagreement_match_both): the odometry's match is taken and used.
  bool odometry_vindicated = false;
  bool odometry_proven = false;      // predicted from odometry proven good (odometry_trust_*)
  bool gap_turn = false;  // after a gap in the data: the full-circle match was taken (gap_search_margin)
  bool low_score = false;  // matched far worse than the scans before it: no node (node_min_score_ratio)
  Rigid2 local_pose;
  double score = 0.0;         // mean probability of the matched points (0 before the first submap)
  // For per-scan traces: the predicted pose (local frame), the search's linear window, and whether
  // the prediction was the odometry's.
  Rigid2 prediction;
  double linear_window_m = 0.0;
  bool odometry_trusted = false;
  std::optional<NodeInfo> node;
};

// Component-wise median of the motions between consecutive poses, each in the frame of its first
// pose (x, y, theta separately; even counts: the mean of the middle two). Identity for < 2 poses.
Rigid2 median_motion(const std::vector<Rigid2>& poses);

class LocalTracker {
 public:
  explicit LocalTracker(const SlamConfig& config);
  // `data` in the sensor frame; `odometry` the scan's odometry pose if it is to be used.
  LocalResult add(std::int64_t stamp_ns, const RangeData& data, const std::optional<Rigid2>& odometry);

 private:
  // The prediction and how far the search may stray from it.
  struct Prediction {
    Rigid2 pose;
    FastMatchOptions search;
    double refine_translation_weight = 0.0;
    double refine_rotation_weight = 0.0;
    bool trusted_odometry = false;
    bool odometry_distrusted = false;
    bool odometry_proven = false;
    bool after_gap = false;  // no extrapolation across a gap in the data, and no odometry to trust
    Rigid2 odometry_pose;  // when odometry_distrusted: the pose the odometry predicts
  };
  // `timed_scan`: the scan has per-point times (velocity_median_scans applies only to scans without).
  Prediction predict(std::int64_t stamp_ns, const std::optional<Rigid2>& odometry, bool timed_scan) const;
  // Constant-velocity extrapolation; nullopt when there is none (too few scans, a gap in the data).
  // `with_odometry`: the scan has odometry (which median count applies, config.hpp).
  std::optional<Rigid2> extrapolate(std::int64_t stamp_ns, bool timed_scan, bool with_odometry) const;
  // How many scan-to-scan motions the median extrapolation spans for such a scan.
  int median_scans(bool with_odometry) const;
  // The same constant velocity per second, for the de-skew (nullopt in the same cases).
  std::optional<Twist2> velocity(std::int64_t stamp_ns) const;
  // Poses of the history used for the velocity: the first index, nullopt when there is none.
  // `scans`: how many scan-to-scan motions the window spans at most.
  std::optional<std::size_t> velocity_window(std::int64_t stamp_ns, int scans) const;
  // The match scored under node_min_score_ratio x the median of recent_scores_ (config.hpp).
  bool score_is_poor(double score) const;
  bool motion_filter_passes(std::int64_t stamp_ns, const Rigid2& pose) const;
  // The odometry's rotation has agreed with the matches lately (odometry_trust_*, config.hpp).
  bool odometry_proven() const;
  // What never-observed cells of `target` count as in local matching (local_unknown_young_scans).
  double unknown_for(const Submap& target) const;
  const FastMatcher& target_matcher(const Submap& target);

  SlamConfig config_;
  ActiveSubmaps submaps_;
  bool have_pose_ = false;
  std::int64_t last_stamp_ns_ = 0;
  Rigid2 last_pose_;
  std::optional<Rigid2> last_odometry_;
  std::deque<double> recent_scores_;  // the last node_score_window match scores
  std::deque<double> odometry_rotation_errors_;  // |odometry rotation - matched rotation| per scan
  std::deque<std::pair<std::int64_t, Rigid2>> history_;  // last max(velocity_scans, both median counts) + 1 poses
  bool have_node_ = false;
  std::int64_t node_stamp_ns_ = 0;
  Rigid2 node_pose_;
  std::unique_ptr<FastMatcher> matcher_;  // branch-and-bound grids of the matching target
  const Submap* matcher_target_ = nullptr;
  int matcher_scans_ = 0;
};

}  // namespace flydar::slam
