"""A campaign's results, written as runs finish: results.csv (one row per run, the
columns named with their units as every figure of the project is, and listed with
them in summary.json) and summary.json (rewritten after every run). What --resume
reads back: the rows of finished runs (ok or stopped) whose parameters still match."""
import csv
import json
import math
import os
import statistics
import time

FIXED = ["index", "key", "status"]
TRAILER = ["attempts", "wall_s", "reason", "folder", "repeat", "host"]
FINISHED = ("ok", "stopped")


def columns(c):
    return FIXED + list(c["parameters"]) + list(c["figures"]) + TRAILER


def units(c):
    u = {"index": "1", "key": "-", "status": "-", "attempts": "1", "wall_s": "s",
         "reason": "-", "folder": "-", "repeat": "-", "host": "-"}
    u.update({n: p["unit"] for n, p in c["parameters"].items()})
    u.update({n: f["unit"] for n, f in c["figures"].items()})
    return u


def _cell(v):
    if isinstance(v, float):
        return repr(v)  # round-trips: the figures compare bit for bit after a resume
    return "" if v is None else str(v)


def _number(text):
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


class ResultStore:
    def __init__(self, c, runs, out_dir, resume):
        self.c, self.runs, self.out_dir = c, runs, out_dir
        self.csv_path = os.path.join(out_dir, "results.csv")
        self.summary_path = os.path.join(out_dir, "summary.json")
        self.rows = {}  # index -> row (a dict of the CSV's columns)
        self.failures = {}  # index -> parameters, reason and stderr of a run that failed twice
        self.started = time.time()
        os.makedirs(out_dir, exist_ok=True)
        if os.path.exists(self.csv_path) and not resume:
            raise FileExistsError(f"{self.csv_path} exists: pass --resume to go on with it, "
                                  "or another --out")
        if resume:
            self._read_finished()
        # Rewritten from the rows kept: a resumed campaign redoes what had failed.
        with open(self.csv_path, "w", newline="") as f:
            w = csv.DictWriter(f, columns(c))
            w.writeheader()
            for i in sorted(self.rows):
                w.writerow({k: _cell(v) for k, v in self.rows[i].items()})
        self.resumed = len(self.rows)

    def _read_finished(self):
        if not os.path.exists(self.csv_path):
            return
        keys = {r["index"]: r["key"] for r in self.runs}
        with open(self.csv_path, newline="") as f:
            for row in csv.DictReader(f):
                parsed = {k: (_number(v) if k not in ("key", "status", "reason", "folder",
                                                     "repeat", "host") else v)
                          for k, v in row.items()}
                i = parsed["index"]
                if parsed["status"] in FINISHED and keys.get(i) == parsed["key"]:
                    self.rows[i] = parsed

    def done(self, index):
        return index in self.rows

    def add(self, outcome, attempts):
        row = {"index": outcome["index"], "key": outcome["key"], "status": outcome["status"]}
        row.update(outcome["params"])
        for n in self.c["figures"]:
            row[n] = outcome["figures"].get(n)
        row.update({"attempts": attempts, "wall_s": outcome.get("wall_s"),
                    "reason": outcome.get("reason", ""), "folder": outcome.get("folder", ""),
                    "repeat": outcome.get("repeat", ""), "host": outcome.get("host", "")})
        self.rows[row["index"]] = row
        with open(self.csv_path, "a", newline="") as f:
            csv.DictWriter(f, columns(self.c)).writerow({k: _cell(v) for k, v in row.items()})
            f.flush()
            os.fsync(f.fileno())
        if outcome["status"] == "failed":
            self.failures[row["index"]] = {
                "index": row["index"], "params": outcome["params"], "reason": row["reason"],
                "stderr": outcome.get("stderr", ""), "repeat": row["repeat"]}
        self.write_summary()

    def counts(self):
        n = {"ok": 0, "stopped": 0, "failed": 0}
        for r in self.rows.values():
            n[r["status"]] += 1
        return n

    def summary(self, extra=None):
        figures = {}
        for name in self.c["figures"]:
            v = [r[name] for r in self.rows.values()
                 if r["status"] == "ok" and isinstance(r.get(name), float)]
            figures[name] = _stats(v)
        n = self.counts()
        finished = n["ok"] + n["stopped"]
        s = {"campaign": self.c["file"], "runs": len(self.runs), "finished": finished,
             "ok": n["ok"], "stopped": n["stopped"], "failed": n["failed"],
             "safe_stop_rate": n["stopped"] / finished if finished else None,
             "figures": figures, "units": units(self.c), "results_csv": self.csv_path,
             "failures": [self.failures[i] for i in sorted(self.failures)],
             "resumed_runs": self.resumed,
             "started_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(self.started))}
        s.update(extra or {})
        return s

    def write_summary(self, extra=None):
        tmp = self.summary_path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(self.summary(extra), f, indent=1)
        os.replace(tmp, self.summary_path)


def _stats(v):
    if not v:
        return {"n": 0}
    return {"n": len(v), "mean": statistics.fmean(v),
            "std": statistics.stdev(v) if len(v) > 1 else 0.0, "min": min(v), "max": max(v),
            "rms": math.sqrt(statistics.fmean([x * x for x in v]))}
