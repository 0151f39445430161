#!/usr/bin/python3
"""Campaign throughput and overhead (issue 16), in one run on this machine:

  1. bare: hil-controller alone against a daemon started beforehand (no hilctl, no
     Dask), the 20 s-emulated DOB-DPF circle of bench/campaign_circle20.yaml, 3 times;
  2. sequential: the campaign's N runs one after another (hilctl campaign --sequential);
  3. dask-1: the same on a LocalCluster of 1 worker (cluster start not counted);
  4. dask-2: the same on a LocalCluster of 2 workers.

Throughput ratio = rate(dask-2) / rate(sequential). Overhead per run = wall per run of
dask-1 minus the bare controller run: the daemon's start and stop, hilctl's ground-truth
paging and evaluation, scheduling and result transfer. Writes the "Campaigns" section of
bench/RESULTS.md (replacing an older one).

  /usr/bin/python3 bench/campaign_bench.py [--runs N]"""
import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
sys.path.insert(0, os.path.join(SRC, "client", "python"))
import hil_arm  # noqa: E402
from hil_arm import campaign  # noqa: E402
from hil_arm.campaign import engine, results  # noqa: E402

CAMPAIGN = os.path.join(SRC, "bench", "campaign_circle20.yaml")
BIN = os.path.join(hil_arm.BUILD_DIR, "bin")


def bare_runs(c, repeats):
    """hil-controller against a running private daemon: the run's own cost."""
    from hil_arm.campaign import configs
    tmp = tempfile.mkdtemp(prefix="hil-bench-bare-")
    exp = configs.write_run_files(c, campaign.expand(c)[0]["params"], tmp)
    base = f"ipc://{tmp}/d"
    daemon = subprocess.Popen([os.path.join(BIN, "hil-emulator"), "--config",
                               os.path.join(tmp, "emulator.yaml"), "--drive", base + "-drive",
                               "--session", base + "-session", "--telemetry", base + "-tel"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    session = hil_arm.SessionClient(base + "-session", timeout_s=0.2)
    for _ in range(100):
        try:
            session.status()
            break
        except hil_arm.SessionTimeout:
            pass
    session = hil_arm.SessionClient(base + "-session", timeout_s=10)
    walls, seconds = [], None
    try:
        for i in range(repeats):
            session.reset()
            t = time.monotonic()
            out = hil_arm.run_controller(base + "-drive", os.path.join(tmp, "controller.yaml"),
                                         exp, log_csv=os.path.join(tmp, f"bare{i}.csv"))
            walls.append(time.monotonic() - t)
            for line in out.splitlines():
                if "program of" in line:
                    seconds = float(line.split("(")[1].split(" s")[0])
    finally:
        daemon.terminate()
        daemon.wait(10)
    return walls, seconds


def timed(c, runs, **kw):
    """(wall s, store) of one campaign run into a new folder; a LocalCluster's start is
    not counted (the wall is from the first submission, engine's own clock)."""
    out = tempfile.mkdtemp(prefix="hil-bench-campaign-")
    store = engine.run_campaign(c, runs, out, quiet=True, **kw)
    bad = [r for r in store.rows.values() if r["status"] != "ok"]
    if bad:
        raise SystemExit(f"bench: runs did not finish: {bad}")
    return store.engine["wall_s"], store


def dask_wall(c, runs, workers):
    """Wall of the runs on a LocalCluster started beforehand (its start is set-up)."""
    client, cluster = engine.connect(None, workers)
    try:
        client.wait_for_workers(workers)
        out = tempfile.mkdtemp(prefix="hil-bench-dask-")
        store = results.ResultStore(c, runs, out, False)
        t = time.monotonic()
        engine.run_dask(c, runs, out, store, engine.Progress(len(runs), 0, quiet=True), client)
        wall = time.monotonic() - t
    finally:
        client.close()
        cluster.close()
    bad = [r for r in store.rows.values() if r["status"] != "ok"]
    if bad:
        raise SystemExit(f"bench: runs did not finish: {bad}")
    return wall, store


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--results", default=os.path.join(SRC, "bench", "RESULTS.md"))
    a = ap.parse_args()
    c = campaign.load(CAMPAIGN)
    runs = campaign.expand(c)[:a.runs]
    started = time.strftime("%Y-%m-%d %H:%M", time.gmtime())
    load_before = os.getloadavg()[0]
    bare, emulated_s = bare_runs(c, 3)
    seq_wall, seq = timed(c, runs, sequential=True)
    d1_wall, d1 = dask_wall(c, runs, 1)
    d2_wall, d2 = dask_wall(c, runs, 2)
    same = all(seq.rows[i][f] == d2.rows[i][f] == d1.rows[i][f]
               for i in seq.rows for f in c["figures"])
    n = len(runs)
    bare_s = statistics.median(bare)
    per_run_d1 = d1_wall / n
    overhead = per_run_d1 - bare_s
    ratio = (n / d2_wall) / (n / seq_wall)
    rows = [("bare hil-controller, daemon already up (median of 3)", f"{bare_s:.2f} s per run"),
            ("sequential (no Dask)", f"{seq_wall:.1f} s, {n / seq_wall:.3f} runs/s"),
            ("LocalCluster, 1 worker", f"{d1_wall:.1f} s, {n / d1_wall:.3f} runs/s, "
             f"{per_run_d1:.2f} s per run"),
            ("LocalCluster, 2 workers", f"{d2_wall:.1f} s, {n / d2_wall:.3f} runs/s"),
            ("throughput, 2 workers / sequential", f"{ratio:.2f}x (target >= 1.7x)"),
            ("overhead per run (1 worker minus bare)",
             f"{overhead:.3f} s = {100 * overhead / bare_s:.1f} % of the run (target < 5 %)"),
            ("figures identical in the three ways", "yes" if same else "NO")]
    text = [
        "## Campaigns", "",
        f"`/usr/bin/python3 bench/campaign_bench.py --runs {n}`, {started} UTC, "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Linux "
        f"{platform.release()}; load average {load_before:.2f} at the start (other work "
        "shares this machine). Each run is the DOB-DPF circle of "
        f"`bench/campaign_circle20.yaml`, {emulated_s:.1f} s of emulated time in lockstep "
        "(`hilctl experiment circle` with its private daemon: start, the controller, ground "
        "truth paged out, contour error), the runs differing in payload.", "",
        "| measurement | result |", "|---|---|"]
    text += [f"| {k} | {v} |" for k, v in rows]
    text.append("")
    section = "\n".join(text) + "\n"
    old = open(a.results).read() if os.path.exists(a.results) else ""
    start = old.find("## Campaigns")
    if start >= 0:
        end = old.find("\n## ", start + 1)
        old = old[:start] + (old[end + 1:] if end >= 0 else "")
    with open(a.results, "w") as f:
        f.write(old.rstrip("\n") + "\n\n" + section)
    sys.stdout.write(section)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
