# flydar-laser-gateway: an RPLIDAR (A3 laser module) on a serial port -> flydar/laser.
# Flags override these keys; every key is optional (defaults shown).
device: serial:///dev/ttyUSB0   # or a path; serial:///dev/x:baud overrides baud
baud: 256000
scan_mode: ultra                # ultra (16 kHz capsules) | express (legacy capsules) | standard (5-byte nodes)
sample_rate_hz: 16000           # device samples/s; 0: ask the device (needs query_sample_rate: true)
batch_samples: 400              # samples per RangeBatch (25 ms at 16 kHz)
range_min_m: 0.15               # device limits published with each batch
range_max_m: 25.0

# Advanced
# ultra_working_mode: 2         # EXPRESS_SCAN working mode answered with ultra capsules
# query_sample_rate: false
# data_timeout_s: 0.5           # no valid frame this long: restart the scan
# response_timeout_s: 0.5
# reconnect_interval_s: 0.5
# min_latency_s: -1             # < 0: one frame's transmission time at the baud rate
