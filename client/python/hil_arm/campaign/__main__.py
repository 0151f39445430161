"""hilctl campaign FILE: a campaign (configs/campaigns/*.yaml) on Dask.

Each run is a private lockstep hil-emulator and hil-controller (`hilctl experiment`),
on a Dask worker: a LocalCluster of one worker per core by default, or the workers of
the scheduler at --scheduler. Progress on stderr; results.csv and summary.json in --out
as runs finish (--resume goes on with them); then the table on stdout (--json: the
summary) and the plots.

Exit codes: 0 every run finished (ok or stopped safely by the controller); 1 a run
failed twice, or the campaign was refused (file and key); 2 the command line;
130/143 SIGINT/SIGTERM (the runs under way are stopped, finished ones kept)."""
import argparse
import json
import os
import signal
import sys
import tempfile

from hil_arm import campaign
from hil_arm.campaign import report


def _arguments(argv):
    ap = argparse.ArgumentParser(prog="hilctl campaign", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file", help="campaign YAML (configs/campaigns/)")
    ap.add_argument("--out", help="results folder (default: a new temp folder)")
    ap.add_argument("--scheduler", help="a Dask scheduler's address (tcp://HOST:8786) or "
                    "the JSON file of its --scheduler-file; default: a LocalCluster here")
    ap.add_argument("--workers", type=int, help="LocalCluster workers (default: the cores)")
    ap.add_argument("--sequential", action="store_true",
                    help="no Dask: the runs one after another in this process")
    ap.add_argument("--resume", action="store_true",
                    help="go on with --out's results: finished runs are not done again")
    ap.add_argument("--run", type=int, action="append", metavar="INDEX",
                    help="only this run (repeatable): repeats a run alone")
    ap.add_argument("--list", action="store_true", help="print the runs and their parameters")
    ap.add_argument("--no-plot", action="store_true", help="no PNG plots")
    ap.add_argument("--keep", action="store_true",
                    help="keep each run's logs (controller CSVs, ground truth: ~20 MB a run); "
                    "without it a run that ended well keeps its result.json and configs only")
    ap.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    return ap.parse_args(argv)


def _size(folder):
    total = sum(os.path.getsize(os.path.join(d, f)) for d, _, files in os.walk(folder)
                for f in files if os.path.isfile(os.path.join(d, f)))
    return f"{total / 1e6:.1f} MB" if total >= 1e6 else f"{total / 1e3:.0f} kB"


def _stop(signum, frame):
    raise KeyboardInterrupt(signum)


def main(argv=None):
    a = _arguments(argv)
    signal.signal(signal.SIGTERM, _stop)
    try:
        c = campaign.load(a.file)
        runs = campaign.expand(c)
    except campaign.CampaignError as e:
        return _fail(a, "refused", str(e))
    if a.list:
        for r in runs:
            print(json.dumps({"index": r["index"], "key": r["key"], **r["params"]}))
        return 0
    out = a.out or tempfile.mkdtemp(prefix="hil-campaign-")
    c["keep_logs"] = a.keep
    try:
        store = campaign.run(c, out, a.scheduler, a.workers, a.resume,
                             a.sequential or bool(a.run), quiet=False, only=a.run)
    except KeyboardInterrupt as e:
        signum = e.args[0] if e.args else signal.SIGINT
        print(f"hilctl campaign: interrupted; finished runs are in {out}/results.csv "
              "(--resume goes on)", file=sys.stderr)
        return 128 + int(signum)
    except (FileExistsError, OSError) as e:
        return _fail(a, "refused", str(e))
    summary = store.summary(getattr(store, "engine", {}))
    rows = list(store.rows.values())
    if not a.no_plot:
        summary["plots"] = report.plot(c, rows, out)
    summary["table"] = report.table_rows(c, rows)
    store.write_summary({k: summary[k] for k in ("plots", "table") if k in summary}
                        | getattr(store, "engine", {}))
    if a.json:
        print(json.dumps(summary))
    else:
        sys.stdout.write(report.format_table(c, rows, summary))
        for p in summary.get("plots", []):
            print(f"plot: {p}")
    note = "" if a.keep else " (the runs' logs removed: --keep keeps them)"
    print(f"hilctl campaign: output {out}, {_size(out)} kept{note}", file=sys.stderr)
    return 1 if summary["failed"] else 0


def _fail(a, code, message):
    if a.json:
        print(json.dumps({"error": {"code": code, "message": message}}), file=sys.stderr)
    else:
        print(f"hilctl campaign: {message}", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
