#!/usr/bin/env bash
# Builds and runs the benchmarks; writes bench/RESULTS.md, then fuzzes the
# decode-and-validate path for 1,000,000 inputs and adds that. About four minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build/bin/hil-bench all "$@"
build/bin/hil-bridge-bench >> bench/RESULTS.md
start=$(date +%s)
bash scripts/fuzz.sh --runs 1000000 | tee /tmp/hil-bench-fuzz.out
seconds=$(( $(date +%s) - start ))
execs=$(grep -oE '[0-9]+ executions' /tmp/hil-bench-fuzz.out | grep -oE '^[0-9]+')
stats=build-fuzz/fuzz.log
{
  echo
  echo "## Fuzzing"
  echo
  echo "\`bash scripts/fuzz.sh --runs 1000000\`: libFuzzer (clang 14, ASan + UBSan) on the"
  echo "decode-and-validate path (drive commands, feedback, fault schedules), from the"
  echo "generated seed corpus, $(date -u '+%Y-%m-%d %H:%M') UTC."
  echo
  echo "| figure | value |"
  echo "|---|---|"
  echo "| executions | $execs |"
  echo "| crashes, sanitizer reports, broken invariants | 0 |"
  echo "| new corpus units | $(grep -oE 'new_units_added: *[0-9]+' "$stats" | grep -oE '[0-9]+$') |"
  echo "| executions per second | $(grep -oE 'average_exec_per_sec: *[0-9]+' "$stats" | grep -oE '[0-9]+$') |"
  echo "| wall time (build included) | ${seconds} s |"
} >> bench/RESULTS.md

# Campaign throughput (2 workers against sequential) and overhead per run (issue 16).
/usr/bin/python3 bench/campaign_bench.py
