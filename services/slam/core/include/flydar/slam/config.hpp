#pragma once
// The one configuration of the SLAM core, for every dataset and for Flydar flights. Facts of the
// sensor (beam count, angles, maximum range) come from each scan, never from here.
#include <string>

#include "flydar/common/config.hpp"

namespace flydar::slam {

struct SlamConfig {
  // ---- scan preparation
  double hit_range_max_m = 30.0;      // returns farther than this are not used (sensor max comes from the scan)
  double hit_range_min_m = 0.1;       // returns nearer than this are dropped (self hits)
  double free_ray_length_m = 0.0;     // no-return beams mark free space up to this length (0: off)
  double voxel_m = 0.025;             // voxel filter of the inserted points
  // > 0: the submaps also get hits between consecutive returns on one straight surface at most
  // this far apart (fill_surfaces), so that a wall seen at a slant is held as a wall, not as the
  // spots the beams laid (0: off). Without it the rays to the farther spots clear the wall cells
  // between them, the wall ahead of a standing sensor holds only the cells its own beams hit, and a
  // scan taken after driving off matches best where the sensor stood: ACES without odometry stalled
  // at 1151 s for 9 m of corridor. 1.5 m (README round 15): every log in both modes gains or keeps
  // its digits (Intel 0.0402 / 0.0257 -> 0.0288 / 0.0249, ACES 0.571 / 0.0389 -> 0.164 / 0.0372).
  double surface_fill_max_gap_m = 1.5;
  double surface_fill_tolerance_m = 0.05;
  // > 0: local matching leaves out returns that see a straight surface at a steeper angle than
  // this (drop_grazing; 0: off).
  double match_max_incidence_rad = 0.0;
  int match_points_min = 200;         // adaptive voxel filter of the points used for local matching
  double match_voxel_max_m = 0.5;
  int loop_points_min = 100;          // adaptive voxel filter of the points used for loop closure
  double loop_voxel_max_m = 0.9;
  int scan_points_min = 10;           // scans with fewer usable returns are rejected
  double scan_time_offset_max_s = 1.0;  // points timed further from the scan's stamp are dropped

  // ---- submaps
  double resolution_m = 0.05;
  int scans_per_submap = 90;          // each submap receives 2x this many scans
  double hit_probability = 0.55;
  double miss_probability = 0.49;

  // ---- local matching
  double motion_max_time_s = 5.0;     // motion filter: a scan becomes a node after this long,
  double motion_max_distance_m = 0.2; // or this much motion,
  double motion_max_angle_rad = 0.0174533;  // or this much rotation
  // The local search window grows with the time since the previous scan:
  //   window = min(base + rate * dt, max), for translation and rotation.
  // Without odometry the prediction is the last pose plus the mean motion per scan over the last
  // `velocity_scans` scans (0: the last pose), unless the data has a gap over `velocity_max_gap_s`
  // (per scan, not per second: Intel stamps come in bursts; its scans do not).
  int velocity_scans = 3;
  double velocity_max_gap_s = 1.0;
  // Per elapsed time instead of per scan when the stamps are regular: no interval among the last
  // scans and the current one below `velocity_burst_s` (Intel's bursts are ~1 ms apart; ACES's
  // real, irregular intervals 0.08-0.24 s). The ratio of the current interval to the mean one is
  // clamped to [1 / velocity_time_ratio_max, velocity_time_ratio_max].
  bool velocity_per_time = false;
  double velocity_burst_s = 0.02;
  double velocity_time_ratio_max = 3.0;
  double velocity_gain = 1.0;  // the extrapolated motion is scaled by this (< 1 damps a runaway)
  // > 0: for scans without per-point times (the public logs), the extrapolated motion per scan is
  // the component-wise median of the last this many scan-to-scan motions (each in the frame of its
  // first pose) instead of the mean over `velocity_scans`: a scan logged out of order (Intel: 0.7 m
  // ahead, then back) or one wrong match does not set the motion predicted for the next scans.
  // Scans with point times (Flydar's, assembled in order) keep the mean, the velocity their
  // de-skew uses: the median lags a turn by half its window, and a prediction that disagrees with
  // the de-skew velocity stalled the moving-room test (README, round 6). 0: the mean for all.
  int velocity_median_scans = 7;
  // > 0: the median's count for scans without odometry (their prediction is the extrapolation
  // alone; with odometry the extrapolation only decides whether the odometry is trusted). 0: the
  // same count for every scan. Round 19, with local_information_floor 0.1, ACES without odometry
  // over counts 7 / 8 / 9 / 10: 0.0400 / 0.0425 / 0.0379 / 0.0490 m, and at 9 Intel without
  // odometry goes over Cartographer's number in two of four perturbations: a jagged optimum, off.
  int velocity_median_scans_without_odometry = 0;
  // Scans with per-point times (Flydar: one revolution, ~0.17 s) are de-skewed to the sensor frame
  // at their stamp with the constant velocity of the last `velocity_scans` matched poses
  // (deskew.hpp); then, `deskew_refinements` times, again with the velocity from the previous pose
  // to the matched one, followed by another refinement. Scans without times: no effect.
  bool deskew = true;
  int deskew_refinements = 0;  // 1 measured worse on the simulated flights (README)
  // Branch and bound, so wide windows are cheap: they absorb scans logged out of order (Intel) and
  // large motions between scans (MIT CSAIL, Freiburg hospital).
  double correlative_linear_window_m = 0.5;
  double correlative_linear_rate_m_s = 1.0;
  double correlative_linear_window_max_m = 2.0;
  double correlative_angular_window_rad = 0.35;        // 20 deg
  double correlative_angular_rate_rad_s = 0.8;
  double correlative_angular_window_max_rad = 0.7;     // 40 deg
  double correlative_min_angular_step_rad = 0.0044;  // 0.25 deg: the refinement does the rest
  double correlative_translation_cost = 1.0;  // score *= exp(-(cost_t * |dt| + cost_r * |dtheta|)^2)
  double correlative_rotation_cost = 1.0;
  // After a gap in the data (over velocity_max_gap_s, no extrapolation) without odometry, the
  // sensor may have turned any amount. The scan is also searched over the full circle, without the
  // prior's costs (the prediction is only the last pose), and that match is taken when it scores at
  // least gap_search_margin more than the one around the last pose (negative: off). ACES without
  // odometry turns -70 deg in a 3 s gap at 613 s; the search around the last pose (at most 40 deg,
  // its cost already 0.2 at 70 deg) matched it at +1.6 deg and the log diverged (README round 15).
  double gap_search_margin = 0.05;
  // A scan matched far worse than the scans before it (score under node_min_score_ratio x the
  // median of the last node_score_window scores, once at least half that many are known) keeps its
  // pose in the trajectory but does not become a node: it is not inserted into the submaps and not
  // searched for loops, so one poor match (a burst of scans logged out of order, a scan taken
  // mid-turn) does not smear the map the next scans match against. 0: off. Round 16: Intel
  // 0.0288 / 0.0249 -> 0.0280 / 0.0237 m (without / with odometry), the other logs the same
  // digits; 0.5 also gained on Intel but diverged the hospital under one of its perturbations.
  double node_min_score_ratio = 0.4;
  int node_score_window = 20;
  int local_branch_depth = 5;          // branch-and-bound grids of the local search
  int local_matcher_rebuild_nodes = 4;  // rebuilt after this many insertions into the target
  // The local search scores max(p - floor, 0) per point (0.1 = kMinProbability: the mean probability,
  // as loop closure; 0.5: occupied evidence only, which fixed the start of Freiburg hospital but
  // lost MIT CSAIL).
  double local_score_floor = 0.1;
  // What never-observed cells count as in local matching (search and refinement). 0.1
  // (kMinProbability) penalises points that fall into space the submap has not seen yet, which
  // drags scans back into the seen part along corridors and in motion-filtered logs; 0.5 is neutral.
  double local_unknown_probability = 0.1;
  // While the matching target holds fewer scans than this, its never-observed cells count as 0.5
  // instead (neutral): a log's first submap is its first scan alone, and at 0.1 everything beyond
  // that one view pulls the next scans back into it (Freiburg hospital: the robot drives 0.2 m a
  // scan and the match stays put for 80 s; its first 400 s 0.574 -> 0.021 m with 10). Only the
  // start of a log has such a target: the target is the older of two active submaps, which has
  // scans_per_submap scans once the second one starts. The hospital's whole log is sensitive to
  // the count (5 / 10: 0.138 / 0.145 m; 20 / 30: 7.95 / 1.65, its large loop lost; README round 13).
  // Round 16, with the closures' drop (loop_prune_residual_m): 10 -> 15. Intel without odometry
  // 0.0242 -> 0.0204 m (under Cartographer's 0.0229; 5: 0.0308), ACES without 0.175 -> 0.158, the
  // hospital with odometry 0.1333 -> 0.1267 (20: 0.1302, no longer diverging); with odometry Intel
  // 0.0198 -> 0.0218, MIT CSAIL 0.0275 -> 0.0290, ACES 0.0369 -> 0.0372, all still under
  // Cartographer's; under perturbations (README round 16) every one stays.
  int local_unknown_young_scans = 15;
  double refine_occupied_weight = 1.0;
  double refine_translation_weight = 1.0;   // pull towards the predicted translation
  double refine_rotation_weight = 1.0;      // pull towards the correlative angle
  int refine_max_iterations = 20;
  // On: local matching scores each point that lies inside a line of its scan (a wall, not near its
  // end) only by its motion across that line (refine_matcher.hpp): normals from the
  // `normal_neighbours` nearest returns within `normal_radius_m`, a line where the spread across is
  // at most `normal_max_flatness` of the spread along (covariance eigenvalues). With it, the
  // refinement's prior can hold the translation along nearly free directions
  // (`refine_free_direction_floor`, RefineOptions::free_direction_floor; off since round 17), and
  // the points are weighted by their normals (`refine_normal_balance_max`, below).
  // Both act only on scans without odometry, unless `surface_normals_with_odometry` (then: not
  // while the odometry is proven). Round 11: on since the graph's Huber losses; without odometry
  // Intel 0.0506 -> 0.0412 m, MIT CSAIL 0.0333 -> 0.0271; on scans with odometry too (or on those
  // without trusted odometry) they break the Freiburg hospital's large loop (0.31 -> 2.9 / 4.6 m).
  bool refine_surface_normals = true;
  bool surface_normals_with_odometry = false;
  int normal_neighbours = 7;
  double normal_radius_m = 1.0;
  double normal_max_flatness = 0.05;
  // Round 17: the points facing a corridor's weak direction (its end wall) weighted up instead
  // (`refine_normal_balance_max`, RefineOptions::normal_balance_max), the floor off. Without
  // odometry ACES 0.158 -> 0.0419 m (a stall after a stop no longer drifts 7 m and its loop closes),
  // Intel 0.0204 -> 0.0226, MIT CSAIL 0.0264 -> 0.0270, fr079 0.0422 -> 0.0420; with odometry
  // nothing changes (no normals). Balance 5 with the floor 0.1: ACES 0.0428, Intel 0.0235. Scans
  // with point times (Flydar's) are not balanced (local_tracker.cpp).
  double refine_free_direction_floor = 0.0;
  double refine_normal_balance_max = 5.0;
  // With odometry the prediction is the odometry delta (same window and priors as without). Odometry
  // that disagrees with the constant-velocity extrapolation by more than this (a jump of the
  // odometry, MIT CSAIL: 0.85 m in one 0.2 s step) is not trusted for this scan: the search is
  // centred on the extrapolation, in a window widened to reach the odometry's prediction, and the
  // pose graph gets no odometry constraint across it.
  double odometry_max_disagreement_m = 0.3;
  double odometry_max_disagreement_rad = 0.35;
  double odometry_disagreement_prior_scale = 1.0;  // the priors then (0: none, either may be right)
  // Then also match from the odometry's pose, and take that match (and the odometry, into the
  // graph) if it scores higher: a turn that ends between two scans leaves the extrapolation
  // turning (Freiburg hospital at 2226 s: extrapolated -16 deg, odometry +15 deg, truth with the odometry).
  bool odometry_disagreement_match_both = true;
  // Odometry proven good: while the median, over the last odometry_trust_scans scans, of the
  // disagreement between the odometry's rotation and the matched rotation per scan is below
  // odometry_trust_rotation_rad, the translation priors towards trusted odometry are scaled by
  // odometry_trust_scale (0: off). Scan matching constrains the rotation even where a corridor
  // leaves the translation free.
  double odometry_trust_rotation_rad = 0.0052;  // 0.3 deg
  int odometry_trust_scans = 101;
  double odometry_trust_scale = 100.0;
  // Proven odometry also bounds the correlative search's rotation to this (0: off). Where few
  // returns are in range (the hospital's halls: 60 within 30 m, 3 within 10 m) the match's
  // rotation jitters by 5-20 deg a scan while the proven odometry turns smoothly; those slips, not
  // the translation, broke the hospital's loops. Round 13 (with 10 young scans): the hospital with
  // odometry 0.2734 -> 0.1450 m (0.035 / 0.05 / 0.07 rad: 0.1541 / 0.1439 / 0.1495); MIT CSAIL
  // 0.0289 at 0.1, but 0.0329 / 0.0302 at 0.05 / 0.07. The refinement still adjusts the angle.
  double odometry_proven_angular_window_rad = 0.1;  // 5.7 deg
  double max_speed_m_s = 10.0;        // a match implying more is a "huge jump": rejected and counted
  double max_turn_rate_rad_s = 20.0;
  // An odometry step is a jump (ignored, counted in odometry_ignored) when it implies more than
  // max_speed_m_s / max_turn_rate_rad_s over the scans' stamps, and is at least this long: a log's
  // stamps can be wrong where its odometry is not. Intel logs bursts of scans stamped within 0.1 s
  // that were taken over seconds, out of order (2651 s: the odometry steps 0.86 m back in 18 ms);
  // the odometry's pose is where they were taken. Round 16: Intel with odometry 0.0237 -> 0.0230 m,
  // the other logs the same digits (1.0 and 2.0 m: the same digits). 0: the speed alone decides.
  double odometry_jump_min_m = 1.0;

  // ---- loop closure
  int branch_depth = 7;
  double loop_max_distance_m = 15.0;  // submaps farther than this from a node are not searched
  double loop_linear_window_m = 5.0;
  // Loop closure across a long loop, whose drift is beyond loop_linear_window_m (Freiburg hospital:
  // 26 m after 840 m). Once loop_wide_open_nodes nodes have passed without any loop closure, every
  // loop_wide_every_n_nodes-th node is searched for in the loop_wide_submaps finished submaps
  // nearest to it that end at least loop_wide_min_path_m back along the path, within
  // loop_max_distance_m + loop_wide_window_m, in a window of loop_wide_window_m (0: off). At that
  // range true and false matches score alike (0.42-0.46 on the hospital), so a match scoring at
  // least loop_wide_min_score is only a candidate: the loop closes when loop_wide_agree candidates
  // of different nodes against the same submap agree on the correction (match times estimate^-1,
  // in the submap's frame) within loop_wide_agree_m and loop_wide_agree_rad. Candidates are
  // forgotten after loop_wide_memory_nodes nodes, and when the graph is optimised (the estimates
  // they were relative to moved). With loop_wide_from_odometry, a node with odometry is looked for
  // where the odometry since the submap's last node puts it (wide_search_estimate, pose_graph.hpp):
  // over the hospital's large loop the odometry's heading drifts 0.5-8.5 deg, the scan matching's
  // up to 30 deg. Round 12: that and the score 0.42 -> 0.38 (the correct matches score 0.38-0.46)
  // took the hospital with odometry from 0.3138 to 0.2734 m; no other log opened the wide search
  // then (since round 18 the other logs with odometry open it, loop_wide_open_nodes_odometry, and
  // close nothing).
  double loop_wide_window_m = 30.0;
  bool loop_wide_from_odometry = true;
  double loop_wide_min_score = 0.38;
  double loop_wide_min_path_m = 200.0;
  int loop_wide_open_nodes = 200;
  // For a node with odometry (and loop_wide_from_odometry) the wide search opens after this many
  // nodes without a closure instead. The hospital's log ends where it began (4600-4820 s): with 200
  // its closures at 4650-4667 s (against 1427-1535 s) kept the search shut to the end, and the
  // relations between the log's start and its end stayed 0.4-1.1 m off. Round 18, with
  // loop_wide_huber_scale 0: the hospital with odometry 0.1117 -> 0.1049 m (10 / 25 / 40 / 50 / 75 /
  // 100: 0.158 / 0.1049 / 0.1068 / 0.1077 / 0.1113 / 0.1121), the other logs with odometry the same
  // digits (they search, 38-190 times, and close none: Intel with odometry about 10% and MIT CSAIL
  // about 35% more CPU). Without odometry the search stays at loop_wide_open_nodes: at 25
  // Intel, ACES and fr079 closed 6, 12 and 6 wide loops, wrongly (Intel 0.0226 -> 0.0397 m), and
  // at 40 Intel 3.
  int loop_wide_open_nodes_odometry = 25;
  int loop_wide_every_n_nodes = 10;
  int loop_wide_submaps = 8;
  int loop_wide_agree = 3;
  double loop_wide_agree_m = 0.5;
  double loop_wide_agree_rad = 0.035;
  int loop_wide_memory_nodes = 200;
  double loop_min_angular_step_rad = 0.0035;  // floor on the branch-and-bound angular step
  double loop_angular_window_rad = 0.35;
  double loop_min_score = 0.55;
  double loop_sampling_ratio = 0.1;   // fraction of (node, submap) pairs searched
  double loop_translation_weight = 200.0;
  double loop_rotation_weight = 800.0;
  // Huber loss on loop closures (weighted residual units; 0: none). 10 with the translation weight
  // 200: quadratic up to 5 cm off, linear beyond, so that the many loop closures a few cm off (and the
  // rare wrong one) pull with a bounded force and do not bend the trajectory between them (round 11:
  // Intel with odometry 0.0489 -> 0.0323 m; 50, the scale before, was quadratic up to 25 cm).
  double loop_huber_scale = 10.0;
  // The same for the closures of the wide search (loop_wide_*; 0: none, quadratic however far).
  // Several agreeing matches confirmed each of them, and they close a long loop against the many
  // stiff constraints along it: under the bounded force of loop_huber_scale the hospital's last
  // closures (4390-4408 s and 4703-4716 s, three each) stayed 0.58-0.88 m from the graph, and the
  // relations between the log's start and its end 0.9-1.5 m off. Round 18: the hospital with
  // odometry 0.1267 -> 0.1117 m (50: the same digits, no closure ends beyond it); no other log
  // closes a wide loop.
  double loop_wide_huber_scale = 0.0;
  // After the final optimisation (Slam::finish), the loop closures whose residual (where the closure
  // puts its node, against the node's estimate; PoseGraph::loop_residual) exceeds this are dropped
  // and the graph is solved again (0: keep every closure). The Huber loss bounds a wrong closure's
  // pull but keeps it, and Intel's wrong closures come in clusters: at 1692 s three of them,
  // 1.2-3.0 m off, bent a turn whose scan-to-scan matches were right. Closures of the wide search
  // stay: several agreeing matches confirmed them, and after a long loop the graph can still be
  // metres from them (dropping them too diverged the hospital with local_unknown_young_scans 15:
  // 0.127 -> 4.09 m). Round 16: Intel 0.0280 / 0.0230 -> 0.0242 / 0.0198 m (without / with
  // odometry), fr079 0.0425 / 0.0432 -> 0.0421 / 0.0427, ACES 0.164 / 0.0372 -> 0.175 / 0.0369,
  // MIT CSAIL and the hospital with odometry the same; 1.0 m nearly the same digits, 0.3 m Intel
  // without odometry 0.0250. Only the final trajectory and map gain: the poses published while
  // running come from the graph before.
  double loop_prune_residual_m = 0.5;
  // Finished submaps keep their grids compressed. A loop-closure search decompresses the grid
  // (2 bytes a cell) and builds its branch-and-bound grids (7 levels of one byte a cell); both are
  // kept in a cache of at most this size, the least recently used dropped first. 100 MB holds as
  // many submaps as the 80 MB of branch-and-bound grids alone did before the grids were compressed.
  double loop_matcher_cache_mb = 100.0;

  // ---- pose graph
  int optimize_every_n_nodes = 90;
  int optimizer_max_iterations = 50;
  double intra_translation_weight = 50.0;   // node in the submaps it was inserted into
  double intra_rotation_weight = 200.0;
  // Huber loss on the node-in-submap constraints (weighted residual units; 0: none). 10 with their
  // weight 50: quadratic up to 20 cm, so that a scan matched far off in its submap (Intel's
  // out-of-order scans) can be moved by the loop closures (round 11: Intel 0.0560 -> 0.0506 m
  // without odometry).
  double intra_huber_scale = 10.0;
  // Consecutive nodes, from local matching (round 11: 333 / 1000 before; with the loop closures'
  // smaller Huber scale, twice as stiff measured better in 7 of the 10 runs, worse in 2).
  double local_translation_weight = 666.0;
  double local_rotation_weight = 2000.0;
  // > 0: a node matched with surface normals (no odometry, no point times) weights its local
  // constraints (in its submaps, and to the node before it) by the match's own information on the
  // translation, normalised to its largest eigenvalue and floored at this: along a corridor, where
  // only an end wall says where the scan is, the constraint pulls sqrt(floor) as hard as across it,
  // so the loop closures can stretch a stretch the matching left short (a stall). 0: isotropic.
  // Round 19 (without odometry): ACES 0.0419 -> 0.0400 m (floors 0.02 / 0.05 / 0.3: 0.0408 /
  // 0.0404 / 0.0410), Intel 0.0226 -> 0.0225, MIT CSAIL and fr079 the same digits; scans with
  // odometry are not touched. On the simulated office flights it measured 0.001-0.002 m worse over
  // three seeds, so Flydar scans (with point times) stay isotropic.
  double local_information_floor = 0.1;
  double odometry_translation_weight = 50.0;  // consecutive nodes, from odometry (when used)
  double odometry_rotation_weight = 100.0;

  // ---- output
  // The final map (Slam::map) holds at most this many cells (16 M: 200 m x 200 m at 5 cm); a larger
  // extent is drawn at the smallest multiple of the resolution that fits (3 bytes a cell while it is
  // built: a diverged run of the Freiburg hospital spanned 437 m x 375 m, 197 MB at 5 cm).
  double map_max_cells = 16e6;

  // ---- input
  bool use_odometry = false;          // use the scans' odometry (prediction and graph constraints)
};

// Reads the keys of `map` into `config` (unknown keys are left for map.finish() to reject).
void load_slam_config(ConfigMap& map, SlamConfig& config);
// Loads a YAML file (ConfigError naming file and key on any problem).
SlamConfig load_slam_config_file(const std::string& path);

}  // namespace flydar::slam
