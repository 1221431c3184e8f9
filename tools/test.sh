#!/usr/bin/env bash
# Runs every Flydar test on this machine: installs the missing Debian packages, builds with
# warnings as errors, prepares the host (loopback multicast for DDS discovery, stale Fast DDS
# shared-memory files) and runs CTest. Extra arguments go to ctest (e.g. -L unit, -R Slam).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${FLYDAR_BUILD_DIR:-$here/build}"

"$here/tools/setup.sh" --ci --build-dir "$build_dir"

# Host preparation (root only; tests that need more say so and are skipped otherwise).
if [ "$(id -u)" -eq 0 ]; then
  ip link set lo multicast on 2>/dev/null || true   # DDS discovery on loopback matches quickly
fi
fastdds shm clean >/dev/null 2>&1 || true           # killed processes leave /dev/shm/fastrtps_*

cd "$build_dir"
ctest --output-on-failure -j "$(nproc)" --timeout 600 "$@"
