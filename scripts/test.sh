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
# The suite writes in a TMPDIR of its own. A passing test removes what it wrote, so what a
# green suite leaves there is a test that would fill the disk run after run: a failure.
# After a red suite the folder is kept for reading.
scratch=$(mktemp -d /tmp/hil-suite-XXXXXX)
if ! (cd "$build" && TMPDIR="$scratch" ctest --output-on-failure -j 2 --timeout 900 "${exclude[@]}"); then
  echo "test: the suite failed; its scratch files are in $scratch" >&2
  exit 1
fi
# Third parties' own caches (Dask's worker space, Chromium's profile) are not ours to judge.
left=$(find "$scratch" -mindepth 1 -maxdepth 1 ! -name 'dask-*' ! -name '.org.chromium.*' \
  -printf '%f\n' | sort)
rm -rf "$scratch"
if [[ -n "$left" ]]; then
  echo "test: the suite passed but left files behind in TMPDIR (a passing test removes its own):" >&2
  echo "$left" | head -40 >&2
  exit 1
fi
# The libFuzzer target on the decode-and-validate path, for a bounded time (the
# benchmark runs it for 1,000,000 inputs: bash scripts/fuzz.sh --runs 1000000).
if [[ "${1:-}" != "--sanitize" ]]; then
  bash scripts/fuzz.sh --seconds 30
fi
