# System-test stand-in for the onboard set: flydar-contract publishes every contract type (pose and
# map included) until the real services are on main. Optionally runs the discovery server here.
name: contract-onboard
vars:
  FLYDAR_DDS_TEMPLATE: "${SET_DIR}/../../../deploy/dds/lan.xml"
  FLYDAR_CONTRACT_COUNT: "8"
  FLYDAR_CONTRACT_WAIT_S: "30"
  FLYDAR_CONTRACT_PERIOD_MS: "5"
  FLYDAR_DISCOVERY_SERVER: "false"
  FLYDAR_DISCOVERY_PORT: "11811"
dds:
  profile_template: "${FLYDAR_DDS_TEMPLATE}"
stop_grace_s: 3
services:
  discovery-server:
    executable: fastdds
    args: [discovery, -i, "0", -l, "${FLYDAR_DISCOVERY_ADDRESS}", -p, "${FLYDAR_DISCOVERY_PORT}"]
    enabled: "${FLYDAR_DISCOVERY_SERVER}"
    use_dds_profile: false
    restart: on-failure
    ready_s: 1
  contract-publisher:
    executable: flydar-contract
    args: [publish, --count, "${FLYDAR_CONTRACT_COUNT}", --period-ms, "${FLYDAR_CONTRACT_PERIOD_MS}", --wait-s, "${FLYDAR_CONTRACT_WAIT_S}"]
    after: [discovery-server]
    restart: never
    stop_set_on_exit: true
