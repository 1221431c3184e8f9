# flydar-scan-assembler: flydar/laser + flydar/rate -> flydar/scan, one scan per revolution.
# Flags override these keys; every key is optional (defaults shown).
angle_mode: per_sample     # per_sample (heading at each sample's instant) | paper (even spread, eqs. 20-21)
mount_yaw_rad: 0.0         # beam direction from body +x, clockwise seen from above
mount_x_m: 0.0             # laser position from the spin axis: forward (body +x), m
mount_y_m: 0.0             #                                      right (body +y), m
range_min_m: 0.15
range_max_m: 25.0

# Advanced
# rate_wait_s: 0.2          # a laser sample waits this long (laser time) for the rate stream
# max_extrapolation_s: 0.01 # then uses the newest rate sample this far ahead at most
# max_rate_gap_s: 0.05      # larger gaps between rate samples are not interpolated
# rate_history_s: 2.0
# require_tracking: true
# min_rate_hz: 2.0          # slower revolutions are dropped
# max_laser_gap_s: 0.02     # a larger hole in the laser stream drops the revolution
