#!/usr/bin/python3
"""Campaign throughput and overhead (issue 16), in one run on this machine, on the
20 s-emulated DOB-DPF circle of bench/campaign_circle20.yaml:

  throughput: the campaign's N runs one after another (--sequential, no Dask), on a
  LocalCluster of 1 worker and of 2 (cluster start not counted), in --rounds rounds, the
  order reversed every other round; ratio = rate(2 workers) / rate(sequential);
  overhead: per run, hil-controller alone against a daemon started beforehand (bare)
  and the same run submitted to a 1-worker LocalCluster, one after the other (the order
  alternating, so the machine's other load falls on both alike); overhead = the median
  of the differences: the daemon's start and stop, hilctl's ground-truth paging and
  evaluation, scheduling and result transfer.

Writes the "Campaigns" section of bench/RESULTS.md (replacing an older one).

  /usr/bin/python3 bench/campaign_bench.py [--runs N] [--rounds K]"""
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
from hil_arm.campaign import engine, results, runner  # noqa: E402

CAMPAIGN = os.path.join(SRC, "bench", "campaign_circle20.yaml")
BIN = os.path.join(hil_arm.BUILD_DIR, "bin")


class BareDaemon:
    """hil-controller against a private daemon started beforehand: a run's own cost."""

    def __init__(self, c):
        from hil_arm.campaign import configs
        self.tmp = tempfile.mkdtemp(prefix="hil-bench-bare-")
        self.exp = configs.write_run_files(c, campaign.expand(c)[0]["params"], self.tmp)
        self.base = f"ipc://{self.tmp}/d"
        self.daemon = subprocess.Popen(
            [os.path.join(BIN, "hil-emulator"), "--config", os.path.join(self.tmp, "emulator.yaml"),
             "--drive", self.base + "-drive", "--session", self.base + "-session", "--telemetry",
             self.base + "-tel"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        probe = hil_arm.SessionClient(self.base + "-session", timeout_s=0.2)
        for _ in range(100):
            try:
                probe.status()
                break
            except hil_arm.SessionTimeout:
                pass
        self.session = hil_arm.SessionClient(self.base + "-session", timeout_s=10)
        self.emulated_s = None
        self.count = 0

    def run(self, payload_kg):
        self.session.set_payload(payload_kg)
        self.session.reset()
        self.count += 1
        t = time.monotonic()
        out = hil_arm.run_controller(self.base + "-drive", os.path.join(self.tmp, "controller.yaml"),
                                     self.exp, log_csv=os.path.join(self.tmp, f"{self.count}.csv"))
        wall = time.monotonic() - t
        for line in out.splitlines():
            if "program of" in line:
                self.emulated_s = float(line.split("(")[1].split(" s")[0])
        return wall

    def close(self):
        self.daemon.terminate()
        self.daemon.wait(10)


def paired_overhead(c, runs):
    """Per run, a bare controller run and the same run through a 1-worker LocalCluster
    (submission to result: daemon start and stop, hilctl, scheduling, transfer), one
    after the other, the order alternating: [(bare s, campaign s)]."""
    bare = BareDaemon(c)
    client, cluster = engine.connect(None, 1)
    out = tempfile.mkdtemp(prefix="hil-bench-pairs-")
    pairs = []
    try:
        client.wait_for_workers(1)
        for k, r in enumerate(runs):
            def through_dask():
                t = time.monotonic()
                o = client.submit(runner.run_one, c, r, out, 1, pure=False).result()
                if o["status"] != "ok":
                    raise SystemExit(f"bench: run {r['index']} did not finish: {o}")
                return time.monotonic() - t
            if k % 2 == 0:
                b = bare.run(r["params"]["payload_kg"])
                pairs.append((b, through_dask()))
            else:
                d = through_dask()
                pairs.append((bare.run(r["params"]["payload_kg"]), d))
    finally:
        client.close()
        cluster.close()
        bare.close()
    return pairs, bare.emulated_s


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
    ap.add_argument("--rounds", type=int, default=2, help="each way this many times")
    ap.add_argument("--results", default=os.path.join(SRC, "bench", "RESULTS.md"))
    a = ap.parse_args()
    c = campaign.load(CAMPAIGN)
    runs = campaign.expand(c)[:a.runs]
    started = time.strftime("%Y-%m-%d %H:%M", time.gmtime())
    load_before = os.getloadavg()[0]
    # Rounds in alternating order, so that a change in the machine's other load between
    # the measurements falls on each of them alike.
    walls = {"seq": 0.0, "d1": 0.0, "d2": 0.0}
    stores = {}
    for k in range(a.rounds):
        for mode in ("seq", "d1", "d2") if k % 2 == 0 else ("d2", "d1", "seq"):
            if mode == "seq":
                wall, stores[mode] = timed(c, runs, sequential=True)
            else:
                wall, stores[mode] = dask_wall(c, runs, int(mode[1]))
            walls[mode] += wall
    pairs, emulated_s = paired_overhead(c, runs)
    load_after = os.getloadavg()[0]
    seq, d1, d2 = stores["seq"], stores["d1"], stores["d2"]
    seq_wall, d1_wall, d2_wall = walls["seq"], walls["d1"], walls["d2"]
    same = all(seq.rows[i][f] == d2.rows[i][f] == d1.rows[i][f]
               for i in seq.rows for f in c["figures"])
    n = len(runs) * a.rounds
    bare_s = statistics.median(b for b, _ in pairs)
    overhead = statistics.median(d - b for b, d in pairs)
    ratio = (n / d2_wall) / (n / seq_wall)
    rows = [("sequential (no Dask)", f"{seq_wall:.1f} s, {n / seq_wall:.3f} runs/s"),
            ("LocalCluster, 1 worker", f"{d1_wall:.1f} s, {n / d1_wall:.3f} runs/s"),
            ("LocalCluster, 2 workers", f"{d2_wall:.1f} s, {n / d2_wall:.3f} runs/s"),
            ("throughput, 2 workers / 1 worker", f"{d1_wall / d2_wall:.2f}x"),
            ("throughput, 2 workers / sequential", f"{ratio:.2f}x (target >= 1.7x)"),
            (f"bare hil-controller, daemon already up (median of {len(pairs)})",
             f"{bare_s:.2f} s per run"),
            ("overhead per run: through a 1-worker LocalCluster minus bare, paired (median)",
             f"{overhead:.3f} s = {100 * overhead / bare_s:.1f} % of the run (target < 5 %); "
             "pairs: " + ", ".join(f"{d - b:+.2f}" for b, d in pairs) + " s"),
            ("figures identical in the three ways", "yes" if same else "NO")]
    text = [
        "## Campaigns", "",
        f"`/usr/bin/python3 bench/campaign_bench.py --runs {len(runs)} --rounds {a.rounds}` "
        f"({n} runs each way, the ways alternating), {started} UTC, "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Linux "
        f"{platform.release()}; load average {load_before:.2f} at the start, {load_after:.2f} "
        "at the end (other work shares this machine). Each run is the DOB-DPF circle of "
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
