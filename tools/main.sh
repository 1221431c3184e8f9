#!/usr/bin/env bash
# The main job on its built-in default, no hardware, no arguments: installs the missing Debian
# packages, builds, then flies the simulator's `survey` in the lab world through the whole system
# as separate processes over Fast DDS — simulator (MAVLink over UDP, RPLIDAR bytes on a pty) ->
# IMU and laser gateways -> rate estimator -> scan assembler -> SLAM -> ground station and recorder —
# and ends with a summary of the run (rate and heading error, SLAM position error, samples lost),
# the pictures (rate.png, map.png) and the MCAP recording.
#
#   tools/main.sh                 # results in out/main/
#   FLYDAR_OUT=DIR tools/main.sh  # results in DIR
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${FLYDAR_BUILD_DIR:-$here/build}"
out="${FLYDAR_OUT:-$here/out/main}"

"$here/tools/setup.sh" --build-dir "$build_dir"
if [ "$(id -u)" -eq 0 ]; then ip link set lo multicast on 2>/dev/null || true; fi
fastdds shm clean >/dev/null 2>&1 || true   # killed processes leave /dev/shm/fastrtps_*
export PATH="$build_dir/bin:$PATH"

rm -rf "$out"
mkdir -p "$out"
echo "flydar: flying 'survey' in the lab world (about 100 s in real time); logs in $out"
flydar-launch "$here/deploy/sets/sim-all.yaml" --log-dir "$out"
echo
flydar-eval-run --recording "$out/run.mcap" --out "$out" --require-no-loss
echo
echo "recording  $out/run.mcap"
echo "pictures   $out/rate.png $out/map.png"
echo "SLAM map   $out/map.pgm $out/map.yaml (ground snapshots in $out/snapshots)"
