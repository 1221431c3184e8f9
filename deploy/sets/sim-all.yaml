# Everything on one host with the simulator in place of the devices: the main job.
#   flydar-launch deploy/sets/sim-all.yaml --log-dir out/run
# The simulator flies the `survey` scenario in the lab world and exits; the set then stops.
# The simulator serves MAVLink over UDP to the IMU gateway and the laser protocol on a
# pseudo-terminal with a stable link (FLYDAR_SIM_LASER) that the laser gateway opens.
name: sim-all
vars:
  FLYDAR_DDS_TEMPLATE: "${SET_DIR}/../dds/lan.xml"
  FLYDAR_SIM_SCENARIO: survey
  FLYDAR_SIM_MAVLINK_PORT: "14550"
  FLYDAR_SIM_LASER: "${LOG_DIR:-.}/laser.pty"
  FLYDAR_OUT_DIR: "${LOG_DIR:-.}"
dds:
  profile_template: "${FLYDAR_DDS_TEMPLATE}"
stop_grace_s: 5
services:
  recorder:
    executable: flydar-record
    args: [-o, "${FLYDAR_OUT_DIR}/run.mcap"]
    restart: on-failure
    ready_s: 1
  ground:
    executable: flydar-ground
    args: [--snapshot-dir, "${FLYDAR_OUT_DIR}/snapshots"]
    restart: on-failure
    ready_s: 1
  slam:
    executable: flydar-slam
    args: [--map-out, "${FLYDAR_OUT_DIR}/map"]
    restart: on-failure
  scan-assembler:
    executable: flydar-scan-assembler
    restart: on-failure
  rate-estimator:
    executable: flydar-rate-estimator
    args: [--config, "${SET_DIR}/sim/rate_estimator.yaml"]
    restart: on-failure
  imu-gateway:
    executable: flydar-imu-gateway
    args: [--device, "udp://:${FLYDAR_SIM_MAVLINK_PORT}"]
    restart: on-failure
  sim:
    executable: flydar-sim
    args: [--scenario, "${FLYDAR_SIM_SCENARIO}", --mavlink, "udpout://127.0.0.1:${FLYDAR_SIM_MAVLINK_PORT}",
           --laser, pty, --laser-link, "${FLYDAR_SIM_LASER}", --dds, --dds-truth-only, --truth, "${FLYDAR_OUT_DIR}/truth"]
    after: [recorder, ground, slam, scan-assembler, rate-estimator, imu-gateway]
    restart: never
    ready_s: 1
    stop_set_on_exit: true
  laser-gateway:
    executable: flydar-laser-gateway
    args: [--device, "serial://${FLYDAR_SIM_LASER}:256000"]
    after: [sim]
    restart: on-failure
    backoff_initial_s: 0.2
