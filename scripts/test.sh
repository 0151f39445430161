#!/usr/bin/env bash
# Sets up and runs the whole test suite (unit and integration, real processes over real
# sockets). --sanitize: the same suite in a separate build with ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh "$@"
build=build
[[ "${1:-}" == "--sanitize" ]] && build=build-asan
bash scripts/check-format.sh
cd "$build"
ctest --output-on-failure -j 2 --timeout 900
