#!/usr/bin/env bash
# Restarts hil-controller N times against one daemon under a CPU load, as a lab's test
# loop does, and counts the runs refused LEASE_HELD (each new controller's Hello may
# overtake its predecessor's Goodbye on another connection; the client retries within its
# handshake timeout, so none should be). Prints one summary line.
#   bash bench/lease_churn.sh [--restarts 2000] [--load 5] [--drive ipc|shm]
set -euo pipefail
cd "$(dirname "$0")/.."
restarts=2000 load=5 drive=ipc
while (($#)); do
  case "$1" in
    --restarts) restarts=$2; shift 2 ;;
    --load) load=$2; shift 2 ;;
    --drive) drive=$2; shift 2 ;;
    *) echo "usage: $0 [--restarts N] [--load N] [--drive ipc|shm]" >&2; exit 2 ;;
  esac
done
bin=build/bin
dir=$(mktemp -d /tmp/hil-churn-XXXXXX)
if [[ $drive == shm ]]; then ep=shm://hil-churn-$$; else ep=ipc://$dir/drive; fi
printf 'program:\n  tool_direction: [0, 0, -1]\n  segments:\n    - {type: dwell, duration_s: 0.02}\n' >"$dir/short.yaml"
"$bin/hil-emulator" --drive "$ep" --session "ipc://$dir/session" --telemetry "" 2>"$dir/emulator.log" &
daemon=$!
hogs=()
cleanup() {
  kill "${hogs[@]}" 2>/dev/null || true
  kill -TERM "$daemon" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
for _ in $(seq "$load"); do (while :; do :; done) & hogs+=($!); done
until "$bin/hilctl" --emulator "ipc://$dir/session" status >/dev/null 2>&1; do sleep 0.1; done
held=0 failed=0 SECONDS=0
for k in $(seq "$restarts"); do
  if ! "$bin/hil-controller" --drive "$ep" --program "$dir/short.yaml" --name "churn-$k" \
      >"$dir/run.out" 2>&1; then
    failed=$((failed + 1))
    grep -q "lease-held" "$dir/run.out" && held=$((held + 1))
    tail -1 "$dir/run.out" >&2
  fi
done
echo "lease churn: $restarts restarts over $drive with a load of $load busy loops on $(nproc) cores," \
  "$failed failed, $held refused lease-held, $SECONDS s"
