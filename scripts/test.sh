#!/usr/bin/env bash
# Sets up and runs the whole test suite (unit and integration, real processes over real
# sockets), then the fuzzer for 30 s; before them the format and the function-length
# checks. --sanitize: the same suite in a separate build with ASan + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh "$@"
build=build
[[ "${1:-}" == "--sanitize" ]] && build=build-asan
bash scripts/check-format.sh
bash scripts/check-function-length.sh
# Under the sanitizers the tests labelled `orchestration` (Python or node driving many whole
# experiments: campaigns, the live view) are left out: they run no C++ path the other
# tests do not, at many times their cost.
exclude=()
[[ "$build" == build-asan ]] && exclude=(-LE orchestration)
(cd "$build" && ctest --output-on-failure -j 2 --timeout 900 "${exclude[@]}")
# The libFuzzer target on the decode-and-validate path, for a bounded time (the
# benchmark runs it for 1,000,000 inputs: bash scripts/fuzz.sh --runs 1000000).
if [[ "${1:-}" != "--sanitize" ]]; then
  bash scripts/fuzz.sh --seconds 30
fi
