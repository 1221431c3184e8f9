# The onboard computer: device gateways, rate estimator, scan assembler (SLAM optional).
#   flydar-launch deploy/sets/onboard.yaml [--log-dir /var/log/flydar]
# Change devices and the DDS profile with environment variables (or edit vars below):
#   FLYDAR_IMU_DEVICE=udp://:14540 FLYDAR_ONBOARD_SLAM=true flydar-launch deploy/sets/onboard.yaml
#   FLYDAR_SECURITY_DIR=/srv/flydar/security ...   (DDS Security is the default; see vars)
# Command lines follow DESIGN.md ("Command line"); each node documents its flags (--help).
name: onboard
vars:
  # DDS Security by default (deploy/dds/secure.xml): every service authenticates with its own
  # certificate from FLYDAR_SECURITY_DIR (default /etc/flydar/security; deploy/security/make-security.sh; identities imu-gateway, rate-estimator, laser-gateway, scan-assembler (+ slam)).
  # Without security (a trusted LAN, no certificates yet): FLYDAR_DDS_TEMPLATE=<path>/deploy/dds/lan.xml
  FLYDAR_DDS_TEMPLATE: "${SET_DIR}/../dds/secure.xml"
  FLYDAR_IMU_DEVICE: "serial:///dev/ttyACM0:921600"
  FLYDAR_LASER_DEVICE: "serial:///dev/ttyUSB0:256000"
  FLYDAR_RATE_METHOD: own
  # IMU to the rate estimator as one flydar/imu_batch message per gateway read, a read every 20 ms:
  # at 1 kHz that is 50 DDS samples/s instead of 1,000 (the onboard set's CPU budget, tests/load).
  # FLYDAR_IMU_PUBLISH=both adds the per-sample flydar/imu for other consumers (more CPU);
  # samples = flydar/imu only. A 20 ms read adds at most 20 ms of rate latency (the assembler waits 200 ms).
  FLYDAR_IMU_PUBLISH: batches
  FLYDAR_IMU_READ_PERIOD_MS: "20"
  FLYDAR_ONBOARD_SLAM: "false"
dds:
  profile_template: "${FLYDAR_DDS_TEMPLATE}"
stop_grace_s: 5
services:
  imu-gateway:
    executable: flydar-imu-gateway
    args: [--device, "${FLYDAR_IMU_DEVICE}", --publish, "${FLYDAR_IMU_PUBLISH}",
           --read-period-ms, "${FLYDAR_IMU_READ_PERIOD_MS}"]
    restart: always
    max_restarts: 10
    backoff_initial_s: 0.2
    backoff_max_s: 5
  rate-estimator:
    executable: flydar-rate-estimator
    args: [--method, "${FLYDAR_RATE_METHOD}"]
    after: [imu-gateway]
    restart: always
    max_restarts: 10
    backoff_initial_s: 0.2
    backoff_max_s: 5
  laser-gateway:
    executable: flydar-laser-gateway
    args: [--device, "${FLYDAR_LASER_DEVICE}"]
    restart: always
    max_restarts: 10
    backoff_initial_s: 0.2
    backoff_max_s: 5
  scan-assembler:
    executable: flydar-scan-assembler
    after: [rate-estimator, laser-gateway]
    restart: always
    max_restarts: 10
    backoff_initial_s: 0.2
    backoff_max_s: 5
  slam:
    executable: flydar-slam
    after: [scan-assembler]
    enabled: "${FLYDAR_ONBOARD_SLAM}"
    restart: always
    max_restarts: 10
    backoff_initial_s: 0.5
    backoff_max_s: 10
