# flydar-slam: the one configuration for every dataset and for Flydar flights. Sensor facts (beam
# count, angles, maximum range) come from each scan. Every key is optional; defaults are in
# services/slam/core/include/flydar/slam/config.hpp. The knobs people turn:
resolution_m: 0.05          # submap cell edge
scans_per_submap: 90        # each submap is built from 2x this many nodes
hit_range_max_m: 30.0       # returns farther than this are not used
loop_min_score: 0.55        # branch-and-bound score a loop closure needs
loop_wide_window_m: 30.0    # after 200 nodes without a loop closure (25 with odometry): a verified wide search (0: off)
use_odometry: false         # --odometry turns it on
