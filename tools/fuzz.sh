#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, coverage-instrumented libraries) in
# build-fuzz/ and runs each for a bounded time from its seed corpus (tests/fuzz/corpus/<target>).
#
#   tools/fuzz.sh [--seconds N] [--jobs J] [target ...]     (default: 30 s each, all targets)
#
# New inputs go to build-fuzz/corpus/<target>/ (the committed seeds are only read); crashes to
# build-fuzz/crashes/<target>/. Prints one line per target (executions, corpus size, crashes) and
# exits 1 if any target crashed: copy the crash file into tests/fuzz/regressions/<target>/, fix
# the bug, and test-fuzz-corpus replays it from then on.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${FLYDAR_FUZZ_BUILD_DIR:-$here/build-fuzz}"
seconds="${FLYDAR_FUZZ_SECONDS:-30}"
jobs=2
all_targets=(mavlink_parser rplidar_parser carmen_reader mcap_reader config_loader)
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [ -d "$here/tests/fuzz/corpus/$t" ] || { echo "fuzz.sh: unknown target $t (no tests/fuzz/corpus/$t)" >&2; exit 2; }
done
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (Debian package clang)" >&2; exit 2; }

# Only the fuzz targets are built here (tests and benchmarks are merely configured).
if [ ! -f "$build_dir/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DFLYDAR_FUZZ=ON \
    -DFLYDAR_SANITIZE=fuzzer-no-link,address,undefined \
    -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all" -DCMAKE_C_FLAGS="-fno-sanitize-recover=all" >/dev/null
fi
exes=()
for t in "${targets[@]}"; do exes+=("fuzz-${t//_/-}"); done
ninja -C "$build_dir" -j "$jobs" "${exes[@]}"

status=0
printf '%-16s %10s %8s %8s %s\n' target executions exec/s corpus crashes
for t in "${targets[@]}"; do
  exe="$build_dir/bin/fuzz-${t//_/-}"
  work="$build_dir/corpus/$t"; crashes="$build_dir/crashes/$t"
  mkdir -p "$work" "$crashes"
  log="$build_dir/fuzz-$t.log"
  set +e
  "$exe" "$work" "$here/tests/fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -artifact_prefix="$crashes/" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  size=$(find "$work" -type f | wc -l)
  found=$(find "$crashes" -type f | wc -l)
  printf '%-16s %10s %8s %8s %s\n' "$t" "${runs:-?}" "${rate:-?}" "$size" "$found"
  if [ "$rc" -ne 0 ]; then
    status=1
    echo "  fuzz-${t//_/-} failed (exit $rc); see $log:" >&2
    grep -m3 -E 'ERROR|SUMMARY|runtime error' "$log" >&2 || tail -5 "$log" >&2
  fi
done
exit "$status"
