#!/usr/bin/python3
"""hil_arm.campaign against real processes: a small campaign (tests/data/campaign_small.yaml,
4 lockstep runs of the DOB-DPF arm) done one run after another is the reference; the
same campaign on a LocalCluster of 2 workers, and on a dask-scheduler with two
dask-worker processes on loopback that this test starts, gives the same figures bit for
bit; a worker killed in the middle of a run has that run redone elsewhere (and leaves no
daemon behind); --resume after an interrupt does not redo finished runs; a broken
campaign file is refused with its file and key.

  /usr/bin/python3 tests/python/test_campaign.py [TestClass]   (HIL_BUILD_DIR=build)"""
import csv
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PYTHON_DIR = os.path.join(SRC, "client", "python")
sys.path.insert(0, PYTHON_DIR)
from hil_arm import campaign  # noqa: E402
import hil_arm  # noqa: E402
import scratch  # noqa: E402
from scratch import scratch_dir  # noqa: E402

CAMPAIGN = os.path.join(SRC, "tests", "data", "campaign_small.yaml")
FIGURES = ("contour_rms_mm", "contour_peak_mm")
ENV = dict(os.environ, PYTHONPATH=PYTHON_DIR, HIL_BUILD_DIR=hil_arm.BUILD_DIR)
_reference = {}


def figures_of(csv_path):
    """{index: (status, the figures as written)}: text, so equality is bit for bit."""
    with open(csv_path, newline="") as f:
        return {int(r["index"]): (r["status"],) + tuple(r[k] for k in FIGURES)
                for r in csv.DictReader(f)}


def reference():
    """The campaign's runs one after another in this process (computed once)."""
    if not _reference:
        out = scratch_dir("hil-campaign-seq-")
        store = campaign.run(campaign.load(CAMPAIGN), out, sequential=True)
        _reference.update(figures_of(store.csv_path))
    return _reference


def cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "hil_arm.campaign", CAMPAIGN, *args], env=ENV,
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def children(pid):
    """Every descendant of `pid`, from /proc."""
    parents = {}
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            with open(stat) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            parents.setdefault(int(fields[1]), []).append(int(stat.split("/")[2]))
        except (OSError, IndexError, ValueError):
            pass
    out, todo = [], [pid]
    while todo:
        for c in parents.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def command_of(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read().split(b"\0")[0].decode()
    except OSError:
        return ""


class SequentialReference(unittest.TestCase):
    def test_every_run_finishes_with_figures_that_differ_between_runs(self):
        ref = reference()
        self.assertEqual(len(ref), 4)
        self.assertTrue(all(v[0] == "ok" for v in ref.values()), ref)
        self.assertEqual(len({v[1] for v in ref.values()}), 4, "the parameters change nothing")

    def test_a_run_repeated_alone_from_its_recorded_command_gives_the_same_figures(self):
        ref = reference()
        out = scratch_dir("hil-campaign-one-")
        p = cli("--run", "2", "--out", out, "--json", "--no-plot")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(figures_of(os.path.join(out, "results.csv"))[2], ref[2])
        with open(os.path.join(out, "results.csv"), newline="") as f:
            repeat = next(csv.DictReader(f))["repeat"]
        r = subprocess.run(repeat, shell=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
        self.assertEqual(r.returncode, 0)
        result = json.loads(r.stdout)["cases"][0]["contour_error_mm"]
        self.assertEqual(repr(result["rms"]), ref[2][1])


class LocalClusterOfTwo(unittest.TestCase):
    def test_two_workers_give_the_sequential_figures_bit_for_bit(self):
        ref = reference()
        out = scratch_dir("hil-campaign-local-")
        p = cli("--workers", "2", "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("4/4 runs", p.stderr)
        self.assertIn("on 2 Dask workers", p.stderr)
        self.assertEqual(figures_of(os.path.join(out, "results.csv")), ref)
        self.assertIn("dpf_tau_s (s)", p.stdout)  # the table, with units
        self.assertTrue(glob.glob(os.path.join(out, "*.png")))
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        self.assertEqual((s["ok"], s["failed"], s["workers"]), (4, 0, 2))
        self.assertEqual(s["units"]["contour_rms_mm"], "mm")


class SchedulerAndWorkersOnLoopback(unittest.TestCase):
    def setUp(self):
        self.tmp = scratch_dir("hil-campaign-dask-")
        sched_file = os.path.join(self.tmp, "scheduler.json")
        self.procs = []
        self.scheduler = self._start(["dask-scheduler", "--host", "127.0.0.1", "--port", "0",
                                      "--dashboard-address", ":0", "--scheduler-file",
                                      sched_file], "scheduler")
        for _ in range(100):
            if os.path.exists(sched_file):
                break
            time.sleep(0.1)
        with open(sched_file) as f:
            self.address = json.load(f)["address"]
        self.workers = [self._start(["dask-worker", self.address, "--nthreads", "1",
                                     "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"],
                                    f"worker{i}") for i in range(2)]
        from dask.distributed import Client
        with Client(self.address, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)

    def _start(self, argv, name):
        with open(os.path.join(self.tmp, name + ".log"), "w") as log:
            p = subprocess.Popen(argv, env=ENV, stdout=log, stderr=subprocess.STDOUT)
        self.procs.append(p)
        return p

    def tearDown(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()

    def test_the_scheduler_and_two_workers_give_the_sequential_figures(self):
        ref = reference()
        out = os.path.join(self.tmp, "out")
        p = cli("--scheduler", self.address, "--out", out, "--no-plot")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(figures_of(os.path.join(out, "results.csv")), ref)
        with open(os.path.join(out, "results.csv"), newline="") as f:
            pids = {r["folder"].split("/")[-1] for r in csv.DictReader(f)}
        self.assertEqual(len(pids), 4)

    def test_a_killed_workers_run_is_done_again_and_leaves_no_daemon(self):
        ref = reference()
        out = os.path.join(self.tmp, "out")
        run = subprocess.Popen([sys.executable, "-m", "hil_arm.campaign", CAMPAIGN,
                                "--scheduler", self.address, "--out", out, "--no-plot"],
                               env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        victim = self.workers[0]
        orphans = []
        for _ in range(2400):  # a run under way on the first worker: its daemon is up
            orphans = [c for c in children(victim.pid) if "hil-emulator" in command_of(c)]
            if orphans or run.poll() is not None:
                break
            time.sleep(0.05)
        self.assertTrue(orphans, "the first worker never ran a run")
        gone_pids = children(victim.pid)
        victim.kill()
        victim.wait(10)
        stdout, stderr = run.communicate(timeout=600)
        self.assertEqual(run.returncode, 0, stderr)
        self.assertEqual(figures_of(os.path.join(out, "results.csv")), ref)
        # The run the dead worker had begun has a second folder (its redo) beside the first.
        folders = sorted(os.listdir(os.path.join(out, "runs")))
        self.assertGreater(len(folders), 4, folders)
        for _ in range(200):  # SIGTERM reached hilctl, which stops its daemon and controller
            alive = [p for p in gone_pids if command_of(p)]
            if not alive:
                break
            time.sleep(0.1)
        self.assertEqual(alive, [], "processes of the killed worker's run are still running")


class ResumeAfterAnInterrupt(unittest.TestCase):
    def test_resume_does_only_the_runs_that_had_not_finished(self):
        ref = reference()
        out = scratch_dir("hil-campaign-resume-")
        csv_path = os.path.join(out, "results.csv")
        run = subprocess.Popen([sys.executable, "-m", "hil_arm.campaign", CAMPAIGN, "--sequential",
                                "--out", out, "--no-plot"], env=ENV, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
        for _ in range(4800):  # under the sanitizers a run takes several times as long
            if os.path.exists(csv_path) and len(figures_of(csv_path)) >= 2:
                break
            time.sleep(0.05)
        run.send_signal(signal.SIGINT)
        _, stderr = run.communicate(timeout=120)
        self.assertEqual(run.returncode, 130, stderr)
        self.assertIn("--resume", stderr)
        done = figures_of(csv_path)
        self.assertGreaterEqual(len(done), 2)
        self.assertLess(len(done), 4, "the interrupt came too late to test anything")
        before = set(os.listdir(os.path.join(out, "runs")))
        p = cli("--workers", "2", "--out", out, "--resume", "--no-plot")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"{len(done)} of 4 runs already finished", p.stderr)
        self.assertEqual(figures_of(csv_path), ref)
        new = set(os.listdir(os.path.join(out, "runs"))) - before
        self.assertEqual(sorted(int(f.split(".")[0]) for f in new),
                         sorted(set(range(4)) - set(done)), "a finished run was done again")
        # Without --resume a folder with results is refused, not overwritten.
        p = cli("--out", out, "--sequential")
        self.assertEqual(p.returncode, 1)
        self.assertIn("--resume", p.stderr)


class ThroughHilctl(unittest.TestCase):
    """`hilctl campaign` (the C++ verb that hands over to hil_arm.campaign) passes on
    --keep: a run keeps its logs with it and only its results without."""

    def run_one(self, *extra):
        out = scratch_dir("hil-campaign-hilctl-")
        hilctl = os.path.join(hil_arm.BUILD_DIR, "bin", "hilctl")
        p = subprocess.run([hilctl, "campaign", CAMPAIGN, "--run", "0", "--no-plot", "--out", out,
                            *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        files = [f for _, _, fs in os.walk(os.path.join(out, "runs")) for f in fs]
        self.assertIn("result.json", files)
        return p.stderr, [f for f in files if f.endswith(".csv")]

    def test_logs_are_removed_unless_keep(self):
        stderr, csvs = self.run_one()
        self.assertEqual(csvs, [], "a run that ended well kept its logs without --keep")
        self.assertIn("--keep keeps them", stderr)
        stderr, csvs = self.run_one("--keep")
        self.assertTrue(csvs, "--keep did not keep the controller's log")
        self.assertNotIn("--keep keeps them", stderr)


class RefusedCampaigns(unittest.TestCase):
    def write(self, text):
        fd, path = tempfile.mkstemp(suffix=".yaml")
        with os.fdopen(fd, "w") as f:
            f.write(text.replace("../../configs", os.path.join(SRC, "configs")))
        self.addCleanup(os.remove, path)
        return path

    def refused(self, text, key, what):
        with self.assertRaises(campaign.CampaignError) as e:
            campaign.load(self.write(text))
        self.assertEqual(e.exception.key, key, str(e.exception))
        self.assertIn(what, str(e.exception))
        self.assertIn(".yaml", e.exception.file)

    def test_a_typo_a_missing_key_or_a_bad_target_names_file_and_key(self):
        with open(CAMPAIGN) as f:
            good = f.read()
        self.refused(good + "draw: 3\n", "draw", "unknown key")
        self.refused(good.replace("dob.dpf_tau_s", "dob.dpf_tau"), "parameters.dpf_tau_s.set",
                     "no key dob.dpf_tau")
        self.refused(good.replace("controller:dob", "ctl:dob"), "parameters.dpf_tau_s.set",
                     "DOCUMENT:KEY")
        self.refused(good.replace("{unit: kg, ", "{"), "parameters.payload_kg.unit", "required")
        self.refused(good.replace("x: payload_kg", "x: mass"), "plots[0].x", "not a parameter")
        self.refused(good.replace("values: [0.02, 0.1]", "uniform: [0.1, 0.02]"),
                     "parameters.dpf_tau_s.uniform", "above")
        self.refused(good.replace('set: "controller:dob.dpf_tau_s", values: [0.02, 0.1]',
                                  'scale: "controller:dob.dpf_tau_s", values: [2, x]'),
                     "parameters.dpf_tau_s.values", "a scale takes numbers")

    def test_a_copied_campaign_finds_its_files_along_the_search_path_or_names_what_it_tried(self):
        # A shipped campaign copied to a temp folder: its ../experiments/... paths are not
        # beside it any more, but the same files in the search path's terms are found.
        with open(os.path.join(SRC, "configs", "campaigns", "burst-loss.yaml")) as f:
            shipped = f.read()
        copy = self.write(shipped.replace("../", ""))
        c = campaign.load(copy)
        self.assertTrue(c["experiment_file"].endswith("configs/experiments/circle.yaml"))
        self.assertTrue(c["controller"].endswith("configs/controller/dobdpf_dob_dpf.yaml"))
        with self.assertRaises(campaign.CampaignError) as e:
            campaign.load(self.write(shipped))  # ../experiments/circle.yaml beside /tmp
        self.assertEqual(e.exception.key, "file")
        self.assertIn("not found: tried", str(e.exception))
        self.assertIn("HIL_ARM_CONFIG_PATH", str(e.exception))

    def test_a_run_that_fails_is_retried_once_then_reported_with_its_stderr(self):
        with open(CAMPAIGN) as f:
            text = f.read().replace("values: [0.0, 2.2]", "values: [99.0]")  # above 50 kg
        out = scratch_dir("hil-campaign-fail-")
        p = subprocess.run([sys.executable, "-m", "hil_arm.campaign", self.write(text), "--out",
                            out, "--sequential", "--json", "--no-plot"], env=ENV,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(p.returncode, 1, p.stderr)
        s = json.loads(p.stdout)
        self.assertEqual((s["ok"], s["failed"]), (0, 2))
        self.assertEqual(s["failures"][0]["params"]["payload_kg"], 99.0)
        self.assertIn("payload_kg", s["failures"][0]["stderr"])
        self.assertEqual(len(os.listdir(os.path.join(out, "runs"))), 4, "not retried once")
        with open(os.path.join(out, "results.csv"), newline="") as f:
            self.assertEqual([r["attempts"] for r in csv.DictReader(f)], ["2", "2"])


if __name__ == "__main__":
    scratch.main()
