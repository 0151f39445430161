#!/usr/bin/env bash
# The main job: sets up, then runs the DOB-DPF paper's circle on a private emulator
# daemon (started and stopped by hilctl) with and without the 2.2 kg payload, and
# prints the contour-error table beside the paper's. Extra arguments go to hilctl
# experiment (e.g. --json, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec build/bin/hilctl experiment circle "$@"
