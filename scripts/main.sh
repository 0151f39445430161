#!/usr/bin/env bash
# The main job: sets up, then runs the DOB-DPF paper's Table 1 on a private emulator
# daemon (started and stopped by hilctl): the tracker calibrated first (section 4.2),
# then the conventional and the DOB-DPF controller without and with the 2.2 kg weight
# (and, for reference, the tracker-fed DPF and the fully closed loop). It prints the
# contour error from ground truth and from the tracker beside the paper's figures and
# writes the logs and a Fig. 9-like plot. Extra arguments go to hilctl experiment
# (e.g. --json, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --main  # the three programs it runs; the tests build the rest
exec build/bin/hilctl experiment table1 "$@"
