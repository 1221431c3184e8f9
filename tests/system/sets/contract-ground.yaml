# System-test stand-in for the ground set: flydar-contract receives and checks every contract type.
name: contract-ground
vars:
  FLYDAR_DDS_TEMPLATE: "${SET_DIR}/../../../deploy/dds/lan.xml"
  FLYDAR_CONTRACT_COUNT: "8"
  FLYDAR_CONTRACT_TIMEOUT_S: "40"
dds:
  profile_template: "${FLYDAR_DDS_TEMPLATE}"
stop_grace_s: 3
services:
  contract-subscriber:
    executable: flydar-contract
    args: [subscribe, --count, "${FLYDAR_CONTRACT_COUNT}", --timeout-s, "${FLYDAR_CONTRACT_TIMEOUT_S}"]
    restart: never
    stop_set_on_exit: true
