#!/usr/bin/env bash
# Builds the libFuzzer target with Debian's clang and runs it on the decode-and-validate
# path. --seconds N (default 60) bounds the run, as CI does; --runs N runs N inputs (the
# benchmark: 1000000). Exits non-zero on any crash, and prints the executions made.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=60
runs=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    *) echo "fuzz.sh: unknown argument $1 (--seconds N | --runs N)" >&2; exit 2 ;;
  esac
done
missing=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "fuzz: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
build=build-fuzz
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S . -B "$build" -DHIL_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ >/dev/null
fi
if ! cmake --build "$build" -j "$(nproc)" >"$build/build.log" 2>&1; then
  grep -E "error" "$build/build.log" | head -40 >&2 || tail -40 "$build/build.log" >&2
  echo "fuzz: build failed, full log in $build/build.log" >&2
  exit 1
fi
corpus="$build/corpus"
rm -rf "$corpus" && mkdir -p "$corpus" "$build/findings"
"$build/bin/hil-fuzz-seeds" "$corpus"
limit=(-max_total_time="$seconds")
[[ "$runs" -gt 0 ]] && limit=(-runs="$runs")
log="$build/fuzz.log"
set +e
"$build/bin/hil-fuzz" "$corpus" "${limit[@]}" -max_len=4096 -print_final_stats=1 \
  -artifact_prefix="$build/findings/" >"$log" 2>&1
rc=$?
set -e
execs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)
echo "fuzz: $execs executions, exit $rc (log $log)"
if [[ $rc -ne 0 ]]; then
  tail -40 "$log" >&2
  echo "fuzz: a finding is in $build/findings/" >&2
  exit 1
fi
