#!/usr/bin/env bash
# The main job on its built-in default, no hardware, no arguments: installs the missing Debian
# packages, builds, then runs a live demonstration over Fast DDS — every contract type published
# by one process and checked field by field in another. (Replaced by the full simulated flight
# once the services exist: see README.)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${FLYDAR_BUILD_DIR:-$here/build}"

"$here/tools/setup.sh" --build-dir "$build_dir"
if [ "$(id -u)" -eq 0 ]; then ip link set lo multicast on 2>/dev/null || true; fi
exec "$build_dir/bin/flydar-contract" demo --count 5 "$@"
