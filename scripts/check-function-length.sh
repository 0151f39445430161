#!/usr/bin/env bash
# Fails if a function in any folder with C++ (emulator/, controller/, common/, sdk/, examples/,
# client/, bridge/, bench/, tests/) is longer than 60 lines (DESIGN.md Style 1: a cycle or a
# handler fits on a screen). Only files git tracks are read (not build trees or node_modules).
# Lengths from universal-ctags (Debian's universal-ctags, which setup.sh installs): from the
# line of the name to the closing brace.
set -euo pipefail
cd "$(dirname "$0")/.."
limit=${1:-60}
git ls-files -- emulator controller common sdk examples client bridge bench tests |
  ctags -L - --languages=C++ --kinds-C++=f --fields=+ne --output-format=json -o - |
  /usr/bin/python3 -c '
import json, sys
limit = int(sys.argv[1])
long = []
for line in sys.stdin:
    d = json.loads(line)
    if "end" not in d:
        continue
    n = d["end"] - d["line"] + 1
    if n > limit:
        long.append((n, d["path"], d["line"], d["name"]))
for n, path, line, name in sorted(long, reverse=True):
    print("%4d lines  %s:%d  %s" % (n, path, line, name))
if long:
    print("%d functions over %d lines: split them by job" % (len(long), limit))
    sys.exit(1)
print("function length: none over %d lines" % limit)
' "$limit"
