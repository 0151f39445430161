#!/usr/bin/python3
"""The DOB-DPF circle against a running hil-emulator daemon (one this script did not
start): without and with the 2.2 kg weight, each run recorded on the daemon's side,
the contour error from the daemon's ground truth written as CSV and plotted as PNG.

  /usr/bin/python3 client/python/examples/circle.py --emulator ipc:///tmp/hil-session --out DIR
"""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import hil_arm  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def contour_window(summary_path):
    with open(summary_path) as f:
        summary = json.load(f)
    for w in summary["windows"]:
        if w["tag"] == "contour":
            return w
    raise SystemExit(f"{summary_path}: no segment tagged 'contour'")


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--emulator", default="ipc:///tmp/hil-session", help="session endpoint")
    ap.add_argument("--out", required=True, help="folder for CSV, PNG and recordings")
    ap.add_argument("--controller", default=os.path.join(
        hil_arm.DATA_DIR, "configs/controller/dobdpf_dob_dpf.yaml"))
    ap.add_argument("--program", default=os.path.join(
        hil_arm.DATA_DIR, "configs/experiments/circle.yaml"))
    ap.add_argument("--payloads", default="0,2.2", help="kg, comma separated")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    session = hil_arm.SessionClient(args.emulator, timeout_s=10.0)
    drive = session.status().drive_endpoint
    results = []
    fig, (ax_path, ax_err) = plt.subplots(1, 2, figsize=(12, 4.5))
    for payload in [float(p) for p in args.payloads.split(",")]:
        stem = os.path.join(args.out, f"circle-{payload:.1f}kg")
        # Recording from before the reset: a replay starts from the state a reset defines.
        session.start_recording(os.path.abspath(stem + ".hilrec"))
        session.set_payload(payload)
        session.reset()
        hil_arm.run_controller(drive, args.controller, args.program, log_csv=stem + "-log.csv",
                               name="hil_arm-circle",
                               extra_args=["--summary", stem + "-summary.json"])
        session.stop_recording()
        truth = session.ground_truth_history(0)
        w = contour_window(stem + "-summary.json")
        cx, cy, cz = w["center_m"]
        r = w["radius_m"]
        rows = []
        for s in truth:
            if not (w["t_start_ns"] <= s.time_ns <= w["t_end_ns"]):
                continue
            p = s.flange_position_m
            e = math.hypot(math.hypot(p.x - cx, p.y - cy) - r, p.z - cz) * 1e3
            rows.append((s.time_ns * 1e-9, p.x * 1e3, p.y * 1e3, p.z * 1e3, e))
        if not rows:
            raise SystemExit("no ground truth inside the contour window")
        with open(stem + ".csv", "w", newline="") as f:
            out = csv.writer(f)
            out.writerow(["time_s", "x_mm", "y_mm", "z_mm", "contour_error_mm"])
            out.writerows(rows)
        errs = [row[4] for row in rows]
        rms = math.sqrt(sum(e * e for e in errs) / len(errs))
        results.append({"payload_kg": payload, "rms_mm": rms, "peak_mm": max(errs),
                        "samples": len(errs), "csv": stem + ".csv",
                        "recording": stem + ".hilrec"})
        label = f"{payload:.1f} kg: RMS {rms:.3f} mm"
        ax_path.plot([row[1] for row in rows], [row[2] for row in rows], lw=0.8, label=label)
        ax_err.plot([row[0] - rows[0][0] for row in rows], errs, lw=0.8, label=label)
    ax_path.set_aspect("equal")
    ax_path.set_xlabel("x (mm)")
    ax_path.set_ylabel("y (mm)")
    ax_path.set_title("flange path (ground truth)")
    ax_err.set_xlabel("time on the circle (s)")
    ax_err.set_ylabel("contour error (mm)")
    ax_err.set_title(os.path.basename(args.controller))
    for a in (ax_path, ax_err):
        a.grid(True)
        a.legend()
    fig.tight_layout()
    png = os.path.join(args.out, "circle.png")
    fig.savefig(png, dpi=110)
    print(json.dumps({"cases": results, "png": png}))


if __name__ == "__main__":
    main()
