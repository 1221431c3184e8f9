# flydar-ground: the ground-station subscriber. Every key is optional; flags override them.
best_effort: false          # best-effort readers for the high-rate streams over a lossy radio link
snapshot_dir: snapshots     # map (PGM + YAML, PNG) and trajectory (TUM) snapshots: 's', SIGUSR1, exit
snapshot_at_exit: true
view: auto                  # auto | full | status | none
view_period_s: 0.5          # full-screen redraw period on a terminal
status_period_s: 5.0        # status line period otherwise
stale_after_s: 3.0          # a service without Health for this long is flagged stale

foxglove:
  port: 8765                # Foxglove WebSocket server (foxglove.websocket.v1); 0 = off
  bind_address: 127.0.0.1   # 0.0.0.0 to let other hosts connect
  rate_publish_hz: 50       # the rate plot channel is thinned to this

# Advanced
# duration_s: 0             # > 0: exit after this many seconds
# trajectory_max_poses: 1000000
# link:
#   rate_window_s: 2.0      # arrival rates over this window
#   latency_window: 512     # latency percentiles over the last N samples per topic
#   reorder_window: 64      # seq steps back up to this are late samples, beyond: publisher restart
# foxglove:
#   trajectory_publish_hz: 1
#   max_clients: 16
#   client_queue_max_bytes: 16777216
#   client_queue_max_frames: 1024
#   ping_period_s: 10
#   idle_timeout_s: 30
