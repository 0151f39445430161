#!/usr/bin/env bash
# Installs the Debian packages hil-arm needs (when any is missing) and builds it.
#   scripts/setup.sh              everything, in build/
#   scripts/setup.sh --sanitize   everything with ASan + UBSan, in build-asan/
#   scripts/setup.sh --main       only what an experiment runs (scripts/main.sh): the
#                                 three programs, in build/ (kept whole if it already is)
# Idempotent: quick when everything is installed and built.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-all}

# What hil-emulator, hil-controller and hilctl build from, and the experiments' plots.
packages=(build-essential cmake pkg-config
  libbullet-dev libeigen3-dev libzmq3-dev cppzmq-dev libprotobuf-dev protobuf-compiler
  libyaml-cpp-dev liburdfdom-dev liburdfdom-headers-dev libcli11-dev nlohmann-json3-dev
  python3-matplotlib python3-numpy)  # the experiments' plots, on /usr/bin/python3
if [[ $mode != --main ]]; then
  packages+=(libgtest-dev libgmock-dev clang-format universal-ctags  # the tests, the checks
    libcomedi-dev  # hil-bridge's Comedi back end (DAQ boards)
    python3-zmq python3-protobuf      # client/python (hil_arm)
    python3-yaml python3-dask python3-distributed  # hil_arm.campaign (hilctl campaign)
    python3-dev python3-pybind11      # the drive SDK for Python (hil_arm.drive, _hil_arm)
    python3-aiohttp chromium)  # client/web (hil-web; the page's browser tests)
  # node and npm (client/web: the page's bundle, MCAP export, tests): Debian's unless the
  # machine already has a node (another distribution's nodejs package bundles npm).
  command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages (${missing[*]}); run as root to install them" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# client/web's npm packages, pinned by its package-lock.json (the registry only: none of
# them downloads anything at install time; install scripts are not run).
lock=client/web/package-lock.json
if [[ $mode != --main ]] && [[ ! -f client/web/node_modules/.package-lock.json || $lock -nt client/web/node_modules/.package-lock.json ]]; then
  echo "setup: npm ci in client/web" >&2
  (cd client/web && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error >/dev/null)
fi

build=build
options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo)
targets=()
case $mode in
  --sanitize) build=build-asan; options=(-DCMAKE_BUILD_TYPE=Debug -DHIL_SANITIZE=ON) ;;
  # No debug information: a third of the compile time, and the main job does not debug.
  --main) targets=(--target hil-emulator hil-controller hilctl)
          options=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG") ;;
  all) ;;
  *) echo "usage: scripts/setup.sh [--main | --sanitize]" >&2; exit 2 ;;
esac
# A compiler cache, when the machine has one, makes rebuilds in other checkouts cheap.
if command -v ccache >/dev/null; then options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cache="$build/CMakeCache.txt"
if [[ ! -f $cache ]]; then
  [[ $mode == --main ]] && options+=(-DHIL_MINIMAL=ON)
  cmake -S . -B "$build" "${options[@]}" >/dev/null
elif [[ $mode != --main ]] && grep -q "^HIL_MINIMAL:BOOL=ON" "$cache"; then
  echo "setup: build/ had only the main job's programs; configuring everything" >&2
  cmake -S . -B "$build" "${options[@]}" -DHIL_MINIMAL=OFF >/dev/null
fi
log="$build/build.log"
echo "setup: building in $build/ (log in $log)" >&2
if ! cmake --build "$build" -j "$(nproc)" "${targets[@]}" >"$log" 2>&1; then
  grep -E "error|Error" "$log" | head -40 >&2 || tail -40 "$log" >&2
  echo "setup: build failed, full log in $log" >&2
  exit 1
fi
