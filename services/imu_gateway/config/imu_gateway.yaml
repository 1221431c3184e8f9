# flydar-imu-gateway configuration (every key optional; flags override).
device: udp://:14550        # udp://[host]:port | udpout://host:port | serial:///dev/ttyACM0:921600 | FILE.tlog
baud: 921600                # serial, when the URL has none
replay: realtime            # files: realtime (original timing) | fast
read_period_ms: 5           # live streams: drain the queued datagrams once per period (0: wake per datagram)
publish: samples            # samples: flydar/imu (one DDS sample per measurement) | batches: flydar/imu_batch
                            # (one ImuBatch per read: far less DDS work at 1 kHz) | both

gateway:
  gyro_range_dps: 2000      # the IMU's full scale (PX4 configures +-2000 deg/s)
  clip_margin: 0.01         # |gyro| >= range * (1 - margin) is flagged as clipping
  imu_id: 0                 # HIGHRES_IMU/RAW_IMU instance (0 = IMU1); -1 any
  sysid: 0                  # MAVLink system id to accept; 0 any
  source: auto              # auto (HIGHRES_IMU if present) | highres | scaled | raw
