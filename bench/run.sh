#!/usr/bin/env bash
# Builds and runs the benchmarks; writes bench/RESULTS.md. Takes about two minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build/bin/hil-bench all "$@"
