#!/usr/bin/env bash
# Installs the Debian packages hil-arm needs (when any is missing) and builds it.
#   scripts/setup.sh [--sanitize]   build/ (or build-asan/ with ASan + UBSan)
# Idempotent: quick when everything is installed and built.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config
  libbullet-dev libeigen3-dev libzmq3-dev cppzmq-dev libprotobuf-dev protobuf-compiler
  libyaml-cpp-dev liburdfdom-dev liburdfdom-headers-dev libgtest-dev libgmock-dev libcli11-dev
  nlohmann-json3-dev clang-format universal-ctags
  libcomedi-dev  # hil-bridge's Comedi back end (DAQ boards)
  python3-matplotlib python3-numpy  # the experiments' plots, on /usr/bin/python3
  python3-zmq python3-protobuf      # client/python (hil_arm)
  python3-yaml python3-dask python3-distributed  # hil_arm.campaign (hilctl campaign)
  python3-dev python3-pybind11      # the drive SDK for Python (hil_arm.drive, _hil_arm)
  python3-aiohttp chromium)  # client/web (hil-web; the page's browser tests)
# node and npm (client/web: the page's bundle, MCAP export, tests): Debian's unless the
# machine already has a node (another distribution's nodejs package bundles npm).
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)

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
if [[ ! -f client/web/node_modules/.package-lock.json || $lock -nt client/web/node_modules/.package-lock.json ]]; then
  echo "setup: npm ci in client/web" >&2
  (cd client/web && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error >/dev/null)
fi

build=build
options=(-DCMAKE_BUILD_TYPE=RelWithDebInfo)
if [[ "${1:-}" == "--sanitize" ]]; then
  build=build-asan
  options=(-DCMAKE_BUILD_TYPE=Debug -DHIL_SANITIZE=ON)
fi
# A compiler cache, when the machine has one, makes rebuilds in other checkouts cheap.
if command -v ccache >/dev/null; then options+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S . -B "$build" "${options[@]}" >/dev/null
fi
log="$build/build.log"
if ! cmake --build "$build" -j "$(nproc)" >"$log" 2>&1; then
  grep -E "error|Error" "$log" | head -40 >&2 || tail -40 "$log" >&2
  echo "setup: build failed, full log in $log" >&2
  exit 1
fi
