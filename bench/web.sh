#!/usr/bin/env bash
# The live view's cost to the lockstep loop (issue 15): hil-web and two page clients
# against the daemon alone, in the same run; appends its section to bench/RESULTS.md.
#   bash bench/web.sh [--rounds N] [--browser]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
out=$(HIL_SOURCE_DIR="$PWD" HIL_BUILD_DIR="$PWD/build" node client/web/bench/loop-ratio.mjs "$@")
printf '\n%s\n' "$out" | tee -a bench/RESULTS.md
