#!/usr/bin/env bash
# Runs every Flydar test on this machine: installs the missing Debian packages, builds with
# warnings as errors, prepares the host (loopback multicast for DDS discovery, stale Fast DDS
# shared-memory files) and runs CTest. Extra arguments go to ctest (e.g. -L unit, -R Slam).
#
# Stages (FLYDAR_TEST_STAGES, comma-separated; default "asan,fuzz", what CI runs):
#   asan      the whole CTest suite on an ASan + UBSan build of everything (build-asan-all/, or
#             FLYDAR_ASAN_ALL_BUILD_DIR; clang, or FLYDAR_ASAN_COMPILER=gcc): warnings as errors,
#             libraries at -O1 with line tables, executables at -O0, the first report fatal, leak
#             checks on; every process a test starts (services, tools, simulator) is sanitized too
#   fuzz      tools/fuzz.sh: every libFuzzer target for FLYDAR_FUZZ_SECONDS (default 15) each
#   main      optional: the optimised GCC -Werror build (build/, what tools/main.sh runs) and the
#             whole CTest suite there, with the real CPU and memory limits of load-soak-short.
#             Not in the default list: with it, CI would need ~40 min on 2 cores.
#   sanitize  optional: an ASan + UBSan build (build-asan/) of the parsers' and cores' test
#             binaries only (FLYDAR_SANITIZE_TESTS; list below), run one after the other
#   tsan      optional (not in the default list: its build alone takes longer than CI allows): a
#             ThreadSanitizer build (build-tsan/) of the multi-threaded tests (FLYDAR_TSAN_TESTS;
#             list below), run one after the other; every process they start is built with TSan
#             too and its reports land in build-tsan/tsan/; any report fails the stage.
#             Suppressions (tools/sanitizer/tsan.supp) cover Fast DDS internals only.
# A failing stage fails the run; the later stages still run and a summary lists them all.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="${FLYDAR_BUILD_DIR:-$here/build}"
stages="${FLYDAR_TEST_STAGES:-asan,fuzz}"
jobs="$(nproc)"
[ "$jobs" -gt 2 ] || jobs=2

# The sanitizer stage: the unit tests of every parser and core (MAVLink, RPLIDAR, CARMEN, MCAP,
# config, clock mapper, rate estimator, scan assembler, launcher, fuzz corpora, clock jumps). Not in
# it, to keep CI within its time: the onboard node tests (test-imu_gateway_node,
# test-laser_gateway_node, test-rate_estimator_node, test-scan_assembler_node: clean when run), the
# SLAM core and the multi-process chains (rate_chain, laser_e2e need the simulator, which doubles
# the build); add them with FLYDAR_SANITIZE_TESTS="... test-rate_chain test-laser_e2e".
sanitize_tests_default="test-common test-mcap test-fuzz-corpus test-imu_gateway_core test-laser_gateway_core
  test-rate_estimator_core test-scan_assembler_core test-slam-carmen test-launch_core test-fault-clock
  test-security-tree"

# The ThreadSanitizer stage: DDS wrappers (listener threads, health publisher), the laser link, the
# launcher's supervisor and the rate chain (flydar-sim -> flydar-imu-gateway -> flydar-rate-estimator
# over DDS, every process TSan-built).
tsan_tests_default="test-dds test-imu_gateway_node test-laser_gateway_node test-launch_supervisor test-rate_chain"

prepare_host() {
  if [ "$(id -u)" -eq 0 ]; then
    ip link set lo multicast on 2>/dev/null || true   # DDS discovery on loopback matches quickly
  fi
  fastdds shm clean >/dev/null 2>&1 || true           # killed processes leave /dev/shm/fastrtps_*
}

# run_binaries DIR TESTS...: each test binary in DIR/bin, from DIR, with a 10 min limit each.
run_binaries() {
  local dir=$1; shift
  local failed=0 t start
  for t in "$@"; do
    start=$(date +%s)
    if (cd "$dir" && timeout 600 "bin/$t" --gtest_brief=1 >"$dir/$t.log" 2>&1); then
      echo "  ok    $t ($(( $(date +%s) - start )) s)"
    else
      echo "  FAIL  $t ($(( $(date +%s) - start )) s): see $dir/$t.log"; tail -20 "$dir/$t.log" | sed 's/^/        /'
      failed=1
    fi
  done
  return $failed
}

# sanitized_build DIR SANITIZERS TESTS...: configure, build the tests (and, through their
# dependencies, the executables they start), run them.
sanitized_build() {
  local dir=$1 sanitizers=$2; shift 2
  # Warnings are the other stages' job (this subset build has no -Werror).
  # -O1 with line tables: the usual sanitizer build (full stack traces, a third faster to compile).
  # (`|| return`: errexit does not apply inside a function called from `if`.)
  cmake -S "$here" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLYDAR_WERROR=OFF \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DFLYDAR_SANITIZE="$sanitizers" -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all" >/dev/null || return 1
  ninja -C "$dir" -j "$jobs" "$@" || return 1
  prepare_host
  run_binaries "$dir" "$@"
}

# Sanitizer settings for every sanitized process (tests and the services they start).
sanitizer_env() {
  # new_delete_type_mismatch=0: libfastrtps 2.9.1 deletes its statistics readers through a base
  # of another size (StatisticsReaderImpl, on every DataReader deletion); ASan cannot suppress a
  # report by library, so the check is off for every process. Our own code is covered by
  # -Wnon-virtual-dtor (-Werror), which rejects the usual cause, a polymorphic base without a
  # virtual destructor.
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0:${ASAN_OPTIONS:-}"
  export LSAN_OPTIONS="suppressions=$here/tools/sanitizer/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
}

stage_main() {
  "$here/tools/setup.sh" --ci --build-dir "$build_dir" || return 1
  prepare_host
  (cd "$build_dir" && ctest --output-on-failure -j "$(nproc)" --timeout 600 "$@")
}
stage_sanitize() {
  "$here/tools/setup.sh" --no-build >/dev/null || return 1
  sanitizer_env
  sanitized_build "${FLYDAR_ASAN_BUILD_DIR:-$here/build-asan}" address,undefined \
      ${FLYDAR_SANITIZE_TESTS:-$sanitize_tests_default}
}
stage_asan() {
  local dir="${FLYDAR_ASAN_ALL_BUILD_DIR:-$here/build-asan-all}"
  "$here/tools/setup.sh" --ci --sanitize address,undefined --compiler "${FLYDAR_ASAN_COMPILER:-clang}" \
    --build-dir "$dir" || return 1
  sanitizer_env
  prepare_host
  (cd "$dir" && ctest --output-on-failure -j "$(nproc)" --timeout 1800 "$@")
}
stage_tsan() {
  "$here/tools/setup.sh" --no-build >/dev/null || return 1
  local dir="${FLYDAR_TSAN_BUILD_DIR:-$here/build-tsan}"
  rm -rf "$dir/tsan" && mkdir -p "$dir/tsan"
  # log_path: each process (children too) writes tsan/report.<pid> only when it finds something.
  TSAN_OPTIONS="suppressions=$here/tools/sanitizer/tsan.supp:log_path=$dir/tsan/report:second_deadlock_stack=1:${TSAN_OPTIONS:-}" \
    sanitized_build "$dir" thread ${FLYDAR_TSAN_TESTS:-$tsan_tests_default} || return 1
  if compgen -G "$dir/tsan/report*" >/dev/null; then
    echo "  FAIL  ThreadSanitizer reports:"; ls "$dir"/tsan/report* | sed 's/^/        /'
    head -40 "$dir"/tsan/report* | sed 's/^/        /'
    return 1
  fi
}
stage_fuzz() {
  "$here/tools/setup.sh" --no-build >/dev/null || return 1
  "$here/tools/fuzz.sh" --seconds "${FLYDAR_FUZZ_SECONDS:-15}" --jobs "$jobs"
}

summary=()
status=0
IFS=',' read -r -a stage_list <<<"$stages"
for s in "${stage_list[@]}"; do
  case "$s" in
    main|sanitize|fuzz|asan|tsan) ;;
    *) echo "test.sh: unknown stage '$s' (main, sanitize, fuzz, asan, tsan)" >&2; exit 2 ;;
  esac
  echo "==== stage $s ===="
  start=$(date +%s)
  # A subshell each: a stage's environment (sanitizer options) stays out of the next one.
  if ("stage_$s" "$@"); then r=ok; else r=FAILED; status=1; fi
  summary+=("$(printf '%-9s %-6s %5d s' "$s" "$r" $(( $(date +%s) - start )))")
done
echo "==== summary ===="
printf '%s\n' "${summary[@]}"
exit $status
