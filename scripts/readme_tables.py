#!/usr/bin/python3
"""Regenerates the README's generated tables from fresh runs, so that they cannot fall
behind the code:

  /usr/bin/python3 scripts/readme_tables.py           rewrite README.md
  /usr/bin/python3 scripts/readme_tables.py --check   exit 1 with a diff if it differs

Each table sits between `<!-- generated: NAME -->` and `<!-- end generated -->`; NAME is
one of TABLES. The runs use this build's hilctl (build/bin, or $HIL_BUILD_DIR/bin) on a
private daemon, with --no-plot in a temporary folder.
"""
import argparse
import datetime
import difflib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
README = os.path.join(SRC, "README.md")
BLOCK = re.compile(r"(<!-- generated: (\S+) -->\n)(.*?)(<!-- end generated -->)", re.S)

# Figures the paper gives in its text only (seeds/000, section 5: the DOB-DPF's unloaded
# RMS), shown where its table has no row.
TEXT_ONLY = {("dob-dpf", 0.0): "0.59 RMS (text)"}
LABELS = {"conventional": "conventional", "dob-dpf": "DOB-DPF"}


def hilctl(verb, *args):
    build = os.environ.get("HIL_BUILD_DIR", os.path.join(SRC, "build"))
    out = tempfile.mkdtemp(prefix="hil-readme-")
    argv = [os.path.join(build, "bin", "hilctl"), "--json", verb, *args, "--no-plot",
            "--out", out]
    print(f"readme_tables: {' '.join(argv[1:])}", file=sys.stderr)
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"readme_tables: hilctl failed ({p.returncode}); its files are in {out}:\n"
                 f"{p.stderr[-2000:]}")
    shutil.rmtree(out, ignore_errors=True)  # the figures are in the JSON
    return json.loads(p.stdout)


def triple(m):
    return f"{m['peak']:.2f} / {m['rms']:.2f} / {m['std']:.2f}"


def table1():
    """Table 1 as the paper measured it (the calibrated tracker), its rows only."""
    r = hilctl("experiment", "table1")
    paper = {(p["controller"], p["payload_kg"]): p["contour_error_mm"] for p in r["paper"]}
    compared = {c for c, _ in paper}
    lines = ["| row | emulator | paper |", "|---|---|---|"]
    for c in r["cases"]:
        key = (c["controller"], c["payload_kg"])
        if c["controller"] not in compared:
            continue  # the reference rows (tracker-fed DPF, fully closed loop)
        role = "calibrated" if c["controller"] == "conventional" else "predicted"
        theirs = triple(paper[key]) if key in paper else TEXT_ONLY.get(key, "-")
        lines.append(f"| {LABELS.get(c['controller'], c['controller'])}, "
                     f"{c['payload_kg']:g} kg ({role}) | "
                     f"{triple(c['tracker_contour_error_mm'])} | {theirs} |")
    return "\n".join(lines) + "\n"


def tau_payload():
    """configs/campaigns/tau-payload.yaml: tracker RMS / peak against tau and payload."""
    r = hilctl("campaign", os.path.join(SRC, "configs", "campaigns", "tau-payload.yaml"))
    cells = {(t["dpf_tau_s"], t["payload_kg"]): t for t in r["table"]}
    taus = sorted({k[0] for k in cells})
    loads = sorted({k[1] for k in cells})
    lines = ["| DPF tau | " + " | ".join(f"{m:g} kg" for m in loads) + " |",
             "|---" * (len(loads) + 1) + "|"]
    effect = []
    for tau in taus:
        row = [cells[(tau, m)] for m in loads]
        lines.append(f"| {tau:g} s | " + " | ".join(
            f"{c['tracker_rms_mm']['mean']:.3f} / {c['tracker_peak_mm']['mean']:.2f}"
            for c in row) + " |")
        rise = row[-1]["tracker_rms_mm"]["mean"] - row[0]["tracker_rms_mm"]["mean"]
        effect.append(f"{rise:.3f} mm at {tau:g} s")
    truth = [c["truth_rms_mm"]["mean"] for c in cells.values()]
    return ("\n".join(lines) + f"\n\nRMS increase with {loads[-1]:g} kg: " + ", ".join(effect)
            + f"; ground truth {min(truth):.2f}-{max(truth):.2f} mm RMS in every run (the "
            "arm's ~3 mm absolute error; the paper's tau is 0.05 s). "
            f"{r['ok']} of {r['runs']} runs ended well.\n")


TABLES = {"table1": table1, "tau-payload": tau_payload}


def regenerate(text):
    def replace(m):
        name = m.group(2)
        if name not in TABLES:
            sys.exit(f"readme_tables: README.md names a table '{name}' this script does not "
                     f"make (it makes {', '.join(TABLES)})")
        return m.group(1) + TABLES[name]() + m.group(4)
    out, n = BLOCK.subn(replace, text)
    if n == 0:
        sys.exit("readme_tables: README.md has no <!-- generated: NAME --> block")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="compare with fresh runs and exit 1 with a diff where they differ")
    a = ap.parse_args()
    with open(README) as f:
        text = f.read()
    new = regenerate(text)
    if a.check:
        if new != text:
            sys.stdout.writelines(difflib.unified_diff(
                text.splitlines(True), new.splitlines(True), "README.md", "fresh runs"))
            print("readme_tables: README.md is behind the code: run "
                  "/usr/bin/python3 scripts/readme_tables.py", file=sys.stderr)
            return 1
        print("readme_tables: README.md matches fresh runs", file=sys.stderr)
        return 0
    with open(README, "w") as f:
        f.write(new)
    print(f"readme_tables: README.md rewritten ({datetime.date.today()})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
