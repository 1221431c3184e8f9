#!/usr/bin/env bash
# Set up a Debian 12 machine for Flydar and build it: installs the Debian packages that are missing
# (apt-get, as root or through sudo), configures with Ninja and builds everything into build/.
#
#   tools/setup.sh [--build-dir DIR] [--ci] [--sanitize address,undefined] [--compiler gcc|clang]
#                  [--no-build] [--jobs N]
#
# --ci turns compiler warnings into errors and builds optimised without debug information
# (Release at -O2: a third less compile time than RelWithDebInfo on CI's 2 cores; the default
# build keeps -O2 -g for debugging). --sanitize builds every target with those sanitizers, the
# usual way: -O1 with line tables, the first report fatal (tools/test.sh's asan stage); the
# executables at -O0 (FLYDAR_SANITIZE_EXE_O0, cmake/Flydar.cmake). --compiler picks the C/C++
# compiler of a build directory (default gcc, Debian's c++; clang compiles a sanitized build of
# this tree in ~2/3 of GCC's time, which is why the asan stage uses it).
# Safe to rerun: it only installs what is missing and rebuilds what changed.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$here/build"
werror=OFF
sanitize=""
do_build=1
jobs=$(nproc)
build_type=RelWithDebInfo
flag_args=()
compiler=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --ci) werror=ON; build_type=Release
          flag_args=(-DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -DCMAKE_C_FLAGS_RELEASE="-O2 -DNDEBUG"); shift ;;
    --sanitize) sanitize=$2; shift 2 ;;
    --compiler) compiler=$2; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --debug) build_type=Debug; shift ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

# Everything the build, the tests and the tools use; all from Debian 12.
packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  default-jre-headless fastddsgen libfastrtps-dev libfastcdr-dev fastdds-tools
  libeigen3-dev libpcl-dev libceres-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev
  libzstd-dev zlib1g-dev libpng-dev libssl-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  cyclonedds-dev cyclonedds-tools
  clang libclang-rt-14-dev
  iproute2 nftables openssl procps socat systemd
)
# Node.js + npm (independent MCAP/Foxglove readers in tests): some machines carry a nodejs build
# that bundles npm and conflicts with Debian's npm package, so only ask for them when absent.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  # --no-install-recommends: libpcl-dev's recommends pull in desktop services (ModemManager, avahi).
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ -n "$sanitize" ]; then
  build_type=RelWithDebInfo
  flag_args=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
             -DCMAKE_CXX_FLAGS="-fno-sanitize-recover=all")
fi
case "$compiler" in
  "") ;;
  gcc) flag_args+=(-DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++) ;;
  clang) flag_args+=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++) ;;
  *) echo "setup.sh: --compiler must be gcc or clang, not '$compiler'" >&2; exit 2 ;;
esac
if [ ! -f "$build_dir/build.ninja" ] || [ "$werror" = ON ] || [ -n "$sanitize" ] || [ -n "$compiler" ]; then
  cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
        -DFLYDAR_WERROR="$werror" -DFLYDAR_SANITIZE="$sanitize" "${flag_args[@]}"
fi
if [ "$do_build" = 1 ]; then
  cmake --build "$build_dir" -j "$jobs"
fi
