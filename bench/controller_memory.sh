#!/bin/bash
# hil-controller's memory and start-up against the lockstep emulator (bench/RESULTS.md,
# "Controller memory and start-up"): peak RSS (GNU time's maximum resident set) for a
# hold program, and the seconds from its start to the "program of N cycles" line it
# prints after the check, right before the drives enable.
#   bash bench/controller_memory.sh rss BIN_DIR PROGRAM [controller args...]
#   bash bench/controller_memory.sh enable BIN_DIR PROGRAM
# BIN_DIR: build/bin, or another build's (main's, for a before/after figure).
set -eu
mode=$1 bin=$2 prog=$3
shift 3
ep=ipc:///tmp/hil-bench-memory-$$
"$bin/hil-emulator" --drive "$ep-drive" --session "$ep-session" --telemetry '' \
  >"/tmp/hil-bench-memory-$$.emulator.log" 2>&1 &
emulator=$!
trap 'kill $emulator 2>/dev/null; wait $emulator 2>/dev/null || true' EXIT
sleep 1.5
if [ "$mode" = rss ]; then
  err=/tmp/hil-bench-memory-$$.controller.log
  start=$(date +%s.%N)
  /usr/bin/time -v "$bin/hil-controller" --drive "$ep-drive" --program "$prog" "$@" 2>"$err" \
    || echo "hil-controller failed: $(head -n 3 "$err")"
  end=$(date +%s.%N)
  grep -h "program of\|cycles,\|Maximum resident" "$err"
  echo "wall $(echo "$end - $start" | bc) s"
else
  python3 - "$bin/hil-controller" "$ep-drive" "$prog" <<'PY'
import subprocess, sys, time
controller, drive, program = sys.argv[1:4]
t0 = time.monotonic()
p = subprocess.Popen([controller, "--drive", drive, "--program", program],
                     stderr=subprocess.PIPE, text=True)
for line in p.stderr:
    if "program of" in line:
        print(f"{time.monotonic() - t0:.3f} s to '{line.strip()}'")
        break
p.send_signal(2)  # SIGINT: drives disabled, lease released
p.wait()
PY
fi
