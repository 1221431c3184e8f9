# The ground computer: SLAM, the ground station and the recorder (and, on links without
# multicast, the Fast DDS discovery server).
#   flydar-launch deploy/sets/ground.yaml [--log-dir DIR]
# Discovery server on this host (every participant of both hosts then uses discovery-client.xml):
#   FLYDAR_DISCOVERY_SERVER=true FLYDAR_DISCOVERY_ADDRESS=10.77.0.2 \
#   FLYDAR_DDS_TEMPLATE=deploy/dds/discovery-client.xml flydar-launch deploy/sets/ground.yaml
# Leave SLAM out when the onboard set runs it: FLYDAR_GROUND_SLAM=false.
name: ground
vars:
  # DDS Security by default (deploy/dds/secure.xml): every service authenticates with its own
  # certificate from FLYDAR_SECURITY_DIR (default /etc/flydar/security; deploy/security/make-security.sh; identities slam, ground, recorder).
  # Without security (a trusted LAN, no certificates yet): FLYDAR_DDS_TEMPLATE=<path>/deploy/dds/lan.xml
  FLYDAR_DDS_TEMPLATE: "${SET_DIR}/../dds/secure.xml"
  FLYDAR_GROUND_SLAM: "true"
  FLYDAR_DISCOVERY_SERVER: "false"
  FLYDAR_DISCOVERY_PORT: "11811"
  FLYDAR_RECORD_DIR: "${LOG_DIR:-.}"
dds:
  profile_template: "${FLYDAR_DDS_TEMPLATE}"
stop_grace_s: 5
services:
  discovery-server:
    executable: fastdds
    args: [discovery, -i, "0", -l, "${FLYDAR_DISCOVERY_ADDRESS}", -p, "${FLYDAR_DISCOVERY_PORT}"]
    enabled: "${FLYDAR_DISCOVERY_SERVER}"
    use_dds_profile: false
    restart: always
    ready_s: 1
  slam:
    executable: flydar-slam
    args: [--map-out, "${LOG_DIR:-.}/map"]
    after: [discovery-server]
    enabled: "${FLYDAR_GROUND_SLAM}"
    restart: always
    max_restarts: 10
    backoff_max_s: 10
  ground:
    executable: flydar-ground
    after: [discovery-server]
    restart: always
    max_restarts: 10
  recorder:
    executable: flydar-record
    identity: recorder
    args: [-o, "${FLYDAR_RECORD_DIR}/flight.mcap"]
    after: [discovery-server]
    restart: on-failure
    max_restarts: 10
