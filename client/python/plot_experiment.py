#!/usr/bin/python3
"""Plots of hilctl's experiments, from the result.json it writes beside its logs.

Usage: plot_experiment.py NAME RESULT_JSON OUT_PNG   (NAME: circle, table1, tau-sweep,
stiffness, abdob, dff-ctc). Runs on Debian's python3 with python3-matplotlib and python3-numpy.
"""
import csv
import json
import sys

import matplotlib

matplotlib.use("Agg")  # no display on a build machine
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"plot_experiment: {path} has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def label(case):
    return f"{case['controller']}, {case['payload_kg']:.1f} kg"


def plot_circle(result, out, every_case=False):
    """Like the DOB-DPF paper's Fig. 9: 3-D path, XZ path, contour error against time, for
    the controllers the paper compares (its Fig. 9: the conventional and the DOB-DPF).

    The contour error as the paper measured it (the calibrated tracker, solid) when the
    result has it, ground truth (which also holds the arm's absolute error) dotted.
    every_case (Table 1): a fourth panel with every case's RMS beside the paper's, the
    reference rows (tracker-fed DPF, fully closed loop) apart on the right."""
    panels = 4 if every_case else 3
    fig = plt.figure(figsize=(5 * panels, 4.8))
    ax3 = fig.add_subplot(1, panels, 1, projection="3d")
    axz = fig.add_subplot(1, panels, 2)
    axe = fig.add_subplot(1, panels, 3)
    compared = {p["controller"] for p in result.get("paper", [])}
    cases = [c for c in result["cases"] if not compared or c["controller"] in compared]
    tracked = any("tracker_contour_error_mm" in c for c in cases)
    for case in cases:
        truth = read_csv(case["files"] + "-contour.csv")
        lab = label(case)
        line = ax3.plot(truth["x_mm"], truth["y_mm"], truth["z_mm"], lw=0.8, label=lab)[0]
        axz.plot(truth["x_mm"], truth["z_mm"], lw=0.8, color=line.get_color(), label=lab)
        t0 = truth["time_s"][0]
        if "tracker_contour_error_mm" in case:
            trk = read_csv(case["files"] + "-tracker-contour.csv")
            axe.plot([t - t0 for t in trk["time_s"]], trk["contour_error_mm"], lw=0.9,
                     color=line.get_color(), label=lab)
        axe.plot([t - t0 for t in truth["time_s"]], truth["contour_error_mm"],
                 lw=0.5 if tracked else 0.9, ls=":" if tracked else "-",
                 color=line.get_color(), label=None if tracked else lab)
    ax3.set_xlabel("x (mm)")
    ax3.set_ylabel("y (mm)")
    ax3.set_zlabel("z (mm)")
    ax3.set_title("flange path (ground truth)")
    axz.set_xlabel("x (mm)")
    axz.set_ylabel("z (mm)")
    axz.set_title("XZ path: the sag under the weight")
    axz.grid(True)
    axe.set_xlabel("time on the circle (s)")
    axe.set_ylabel("contour error (mm)")
    axe.set_title("contour error: tracker (solid), ground truth with the arm's error (dotted)"
                  if tracked else "contour error (ground truth)", fontsize=9)
    axe.grid(True)
    axe.legend(fontsize=7)
    if every_case:
        _rms_bars(fig.add_subplot(1, panels, 4), result, compared)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def _rms_bars(ax, result, compared):
    """Every case's RMS as the paper measured it, the paper's beside it; the reference rows
    (controllers the paper's table does not compare) apart, on the right."""
    order = sorted(result["cases"], key=lambda c: c["controller"] not in compared)
    paper = {(p["controller"], p["payload_kg"]): p["contour_error_mm"]["rms"]
             for p in result.get("paper", [])}
    for i, c in enumerate(order):
        m = c.get("tracker_contour_error_mm", c["contour_error_mm"])
        ax.bar(i, m["rms"], 0.6, color="tab:blue" if c["controller"] in compared else "tab:gray")
        if (c["controller"], c["payload_kg"]) in paper:
            ax.plot(i, paper[(c["controller"], c["payload_kg"])], "k_", ms=18, mew=2)
    split = sum(1 for c in order if c["controller"] in compared)
    if 0 < split < len(order):
        ax.axvline(split - 0.5, color="k", lw=0.8, ls="--")
    ax.set_xticks(range(len(order)))
    ax.set_xticklabels([f"{c['controller']}\n{c['payload_kg']:.1f} kg" for c in order],
                       fontsize=7, rotation=45, ha="right")
    ax.set_yscale("log")
    ax.set_ylabel("RMS contour error (mm, log)")
    ax.set_title("every case (grey: reference rows); black: the paper", fontsize=9)
    ax.grid(True, axis="y", which="both")


def plot_tau_sweep(result, out):
    """Like the paper's Figs. 6c and 7c: peak error and peak acceleration against tau."""
    series = result["series"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    for s in series:
        taus = [p["tau_s"] for p in s["points"]]
        line = axes[0].semilogx(taus, [p["peak_error_mm"] for p in s["points"]], "o-",
                                label=s["disturbance"])[0]
        # axhline does not take the next colour of the cycle: each reference its series'.
        axes[0].axhline(s["reference"]["peak_error_mm"], ls=":", lw=0.8, color=line.get_color(),
                        label=f"{s['disturbance']}, semi-closed loop")
        axes[1].semilogx(taus, [p["peak_accel_band_m_s2"] for p in s["points"]], "o-",
                         label=f"{s['disturbance']}, below {result['accel_band_hz']:.0f} Hz")
    axes[0].set_xlabel("DPF time constant tau (s)")
    axes[0].set_ylabel("peak position error (mm)")
    axes[0].set_title("peak error (dotted: semi-closed loop)")
    axes[1].set_xlabel("DPF time constant tau (s)")
    axes[1].set_ylabel("peak end-effector acceleration (m/s^2)")
    axes[1].set_title("peak acceleration of the compensating motion")
    for a in axes:
        a.grid(True, which="both")
        a.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def plot_stiffness(result, out):
    joints = sorted(result["joints"], key=lambda j: j["joint"])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    x = range(len(joints))
    ax.bar([i - 0.2 for i in x], [j["identified_nm_per_rad"] for j in joints], 0.4,
           yerr=[j["std_nm_per_rad"] for j in joints], label="identified (mean, std)")
    ax.bar([i + 0.2 for i in x], [j["as_built_nm_per_rad"] for j in joints], 0.4,
           label="emulator, as built")
    ax.set_xticks(list(x))
    ax.set_xticklabels([f"joint {j['joint']}" for j in joints])
    ax.set_ylabel("stiffness (N m/rad)")
    ax.set_title("joint stiffness, section 3.3: loads "
                 f"{result['loads_kg'][0]:.0f}-{result['loads_kg'][-1]:.0f} kg")
    ax.legend()
    ax.grid(True, axis="y")
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def plot_abdob(result, out):
    """Like the ABDOB paper's Figs. 6-9, one column per plane: desired and actual y (the
    base z), the x and y errors (from the encoders), the observer's estimate."""
    planes = sorted({c["plane"] for c in result["cases"]}, reverse=True)
    fig, axes = plt.subplots(3, len(planes), figsize=(6.5 * len(planes), 10), squeeze=False)
    for col, plane in enumerate(planes):
        ax_y, ax_e, ax_d = axes[:, col]
        for case in [c for c in result["cases"] if c["plane"] == plane]:
            e = read_csv(case["files"] + "-errors.csv")
            t = [v - e["time_s"][0] for v in e["time_s"]]
            name = case["controller"]
            if name == "pd":
                ax_y.plot(t, e["y_ref_mm"], "k--", lw=1, label="desired y")
            ax_y.plot(t, e["y_mm"], lw=1, label=f"{name}: y")
            ax_e.plot(t, e["error_x_mm"], lw=1, label=f"{name}: x error")
            ax_e.plot(t, e["error_y_mm"], lw=1, label=f"{name}: y error")
            for j in (1, 2):  # only the ABDOB law has an observer
                key = f"d_hat{j}_nm"
                if key in e:
                    ax_d.plot(t, e[key], lw=1, label=f"{name}: D_hat joint {j}")
        ax_y.set_title(f"{plane} plane: y (the base z) against time")
        ax_y.set_ylabel("y (mm)")
        ax_e.set_ylabel("error (mm), encoders' FK")
        ax_d.set_ylabel("observer estimate (N m)")
        ax_d.set_xlabel("time on the path (s)")
        for ax in (ax_y, ax_e, ax_d):
            ax.grid(True)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_dff_ctc(result, out):
    """Like the DFF paper's Figs. 10-12, one column per load at the first case's plant and period:
    the path error along x, y, z (CTC solid, DFF dashed), the joint errors, the torques."""
    first = result["cases"][0]
    period, plant = first["period"], first.get("plant", "real")
    # The paper's two laws; the variants (dff-m, ctc-late) are in the table only.
    cases = [c for c in result["cases"]
             if c["period"] == period and c.get("plant", "real") == plant
             and c["controller"] in ("ctc", "dff")]
    loads = sorted({c["payload_kg"] for c in cases})
    fig, axes = plt.subplots(3, len(loads), figsize=(6.5 * len(loads), 10), squeeze=False)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for col, load in enumerate(loads):
        ax_p, ax_j, ax_t = axes[:, col]
        for case in [c for c in cases if c["payload_kg"] == load]:
            e = read_csv(case["files"] + "-errors.csv")
            t = [v - e["time_s"][0] for v in e["time_s"]]
            style = "-" if case["controller"] == "ctc" else "--"
            for k, axis in enumerate("xyz"):
                ax_p.plot(t, e[f"error_{axis}_um"], style, color=colours[k], lw=1,
                          label=f"{case['controller']} {axis}")
            joints = sum(1 for k in e if k.startswith("joint_error"))
            for j in range(1, joints + 1):
                ax_j.plot(t, e[f"joint_error{j}_urad"], style, color=colours[j - 1], lw=1,
                          label=f"{case['controller']} J{j}")
                ax_t.plot(t, e[f"tau_cmd{j}_nm"], style, color=colours[j - 1], lw=1,
                          label=f"{case['controller']} J{j}")
        ax_p.set_title(f"{plant} plant, {load:.1f} kg, {period}: path error (ground truth)")
        ax_p.set_ylabel("path error (um)")
        ax_j.set_ylabel("joint error (urad)")
        ax_t.set_ylabel("torque command (N m)")
        ax_t.set_xlabel("time from the start of the line (s)")
        for ax in (ax_p, ax_j, ax_t):
            ax.grid(True)
            ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


PLOTS = {"circle": plot_circle,
         "table1": lambda r, o: plot_circle(r, o, every_case=True),
         "tau-sweep": plot_tau_sweep, "stiffness": plot_stiffness, "abdob": plot_abdob,
         "dff-ctc": plot_dff_ctc}


def main(argv):
    if len(argv) != 4:
        raise SystemExit(__doc__)
    name, result_path, out = argv[1:]
    with open(result_path) as f:
        result = json.load(f)
    if name not in PLOTS:
        raise SystemExit(f"plot_experiment: no plot for '{name}'")
    PLOTS[name](result, out)


if __name__ == "__main__":
    main(sys.argv)
