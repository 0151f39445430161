"""Running a campaign's runs: on Dask (a LocalCluster sized to the cores, or the
scheduler at an address), or one after another in this process (`sequential`). A run
that fails is retried once, then reported; results are stored as each run finishes."""
import logging
import os
import sys
import time
import traceback

from hil_arm.campaign import results, runner

_PYTHON_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class Progress:
    """One stderr line per finished run: count, outcomes, rate and time left."""

    def __init__(self, total, already, stream=sys.stderr, quiet=False):
        self.total, self.already, self.stream, self.quiet = total, already, stream, quiet
        self.start = time.monotonic()
        self.finished = 0

    def update(self, store, outcome):
        self.finished += 1
        if self.quiet:
            return
        elapsed = time.monotonic() - self.start
        rate = self.finished / elapsed if elapsed > 0 else 0.0
        left = self.total - self.already - self.finished
        eta = f", about {left / rate:.0f} s left" if rate > 0 and left > 0 else ""
        n = store.counts()
        reason = outcome["reason"].split(":")[0][:80]  # its first clause; all of it in the CSV
        what = outcome["status"] + (f" ({reason})" if reason else "")
        print(f"campaign: {self.already + self.finished}/{self.total} runs ({n['ok']} ok, "
              f"{n['stopped']} stopped, {n['failed']} failed), {rate:.2f} runs/s{eta}; "
              f"run {outcome['index']} {what}", file=self.stream, flush=True)


def _failure(run, attempt, error):
    return {"index": run["index"], "key": run["key"], "params": run["params"],
            "attempt": attempt, "status": "failed", "figures": {},
            "reason": f"{type(error).__name__}: {error}",
            "stderr": "".join(traceback.format_exception(error))[-4000:], "folder": "",
            "repeat": "", "host": ""}


def run_sequential(c, todo, out_dir, store, progress):
    for r in todo:
        for attempt in (1, 2):
            try:
                outcome = runner.run_one(c, r, out_dir, attempt)
            except Exception as e:  # noqa: BLE001 - reported with the run, as on a worker
                outcome = _failure(r, attempt, e)
            if outcome["status"] != "failed" or attempt == 2:
                break
        store.add(outcome, attempt)
        progress.update(store, outcome)


def worker_environment():
    """What a worker process needs to import hil_arm: set before a LocalCluster starts."""
    paths = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if _PYTHON_DIR not in paths:
        os.environ["PYTHONPATH"] = os.pathsep.join([_PYTHON_DIR] + paths)
    from hil_arm import BUILD_DIR
    os.environ["HIL_BUILD_DIR"] = BUILD_DIR


def connect(scheduler=None, workers=None):
    """A Dask client: to `scheduler` (an address, or the file dask-scheduler's
    --scheduler-file wrote), or to a new LocalCluster of `workers` processes
    (default: the cores), one thread each (a run is a daemon and a controller: two busy
    processes that take turns in lockstep, about one core)."""
    from dask.distributed import Client, LocalCluster
    if scheduler and os.path.isfile(scheduler):  # a --scheduler-file of dask-scheduler
        return Client(scheduler_file=scheduler, timeout=30), None
    if scheduler:
        return Client(scheduler, timeout=30), None
    worker_environment()
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                           processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def run_dask(c, todo, out_dir, store, progress, client):
    from dask.distributed import as_completed
    futures = {}

    def submit(r, attempt):
        f = client.submit(runner.run_one, c, r, out_dir, attempt, pure=False,
                          key=f"hil-run-{r['index']}-{attempt}-{time.monotonic_ns()}")
        futures[f.key] = (r, attempt)
        return f

    pending = as_completed([submit(r, 1) for r in todo])
    try:
        for f in pending:
            r, attempt = futures.pop(f.key)
            try:
                outcome = f.result()
            except Exception as e:  # noqa: BLE001 - a KilledWorker, an error on the worker
                outcome = _failure(r, attempt, e)
            if outcome["status"] == "failed" and attempt == 1:
                pending.add(submit(r, 2))
                continue
            store.add(outcome, attempt)
            progress.update(store, outcome)
    finally:
        for key in list(futures):
            client.cancel(key)


def run_campaign(c, runs, out_dir, scheduler=None, workers=None, resume=False,
                 sequential=False, quiet=False):
    """Runs what is not finished yet of `runs` (spec.expand) into `out_dir`; returns the
    ResultStore."""
    store = results.ResultStore(c, runs, out_dir, resume)
    todo = [r for r in runs if not store.done(r["index"])]
    if not quiet and store.resumed:
        print(f"campaign: {store.resumed} of {len(runs)} runs already finished in "
              f"{store.csv_path}; {len(todo)} to run", file=sys.stderr, flush=True)
    progress = Progress(len(runs), store.resumed, quiet=quiet)
    started = time.monotonic()
    engine = {"engine": "sequential"}
    if todo and sequential:
        run_sequential(c, todo, out_dir, store, progress)
    elif todo:
        client, cluster = connect(scheduler, workers)
        try:
            engine = {"engine": "dask", "scheduler": client.scheduler.address,
                      "workers": len(client.scheduler_info()["workers"])}
            if not quiet:
                print(f"campaign: {len(todo)} runs on {engine['workers']} Dask workers at "
                      f"{engine['scheduler']}", file=sys.stderr, flush=True)
            run_dask(c, todo, out_dir, store, progress, client)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    wall = time.monotonic() - started
    engine.update({"wall_s": wall, "runs_this_session": len(todo),
                   "runs_per_s": len(todo) / wall if todo and wall > 0 else None})
    store.engine = engine
    store.write_summary(engine)
    return store
