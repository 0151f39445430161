"""A campaign's table (one row per value of the `table` parameters: runs, safe stops and
each figure's mean, with its spread over the runs of the row) and its plots."""
import math
import os
import statistics
import textwrap


def _fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def groups(c, rows):
    """{tuple of the table parameters' values: [rows]} in run order."""
    out = {}
    for r in sorted(rows, key=lambda r: r["index"]):
        out.setdefault(tuple(r.get(n) for n in c["table"]), []).append(r)
    return out


def table_rows(c, rows):
    """Plain rows of the table: the grouping values, counts and per figure mean/std/max."""
    out = []
    for values, members in groups(c, rows).items():
        row = dict(zip(c["table"], values))
        ok = [m for m in members if m["status"] == "ok"]
        row.update({"runs": len(members), "stopped": sum(m["status"] == "stopped" for m in members),
                    "failed": sum(m["status"] == "failed" for m in members)})
        for f in c["figures"]:
            v = [m[f] for m in ok if isinstance(m.get(f), float)]
            row[f] = {"mean": statistics.fmean(v) if v else None,
                      "std": statistics.stdev(v) if len(v) > 1 else None,
                      "max": max(v) if v else None}
        out.append(row)
    return out


def format_table(c, rows, summary):
    units = summary["units"]
    spread = any(len(g) > 1 for g in groups(c, rows).values())
    head = [f"{n} ({units[n]})" for n in c["table"]] + ["runs", "stopped"]
    for f in c["figures"]:
        head.append(f"{f} mean ({units[f]})")
        if spread:
            head += ["std", "max"]
    body = []
    for r in table_rows(c, rows):
        line = [_fmt(r[n]) for n in c["table"]] + [str(r["runs"]), str(r["stopped"])]
        for f in c["figures"]:
            line.append(_fmt(r[f]["mean"]))
            if spread:
                line += [_fmt(r[f]["std"]), _fmt(r[f]["max"])]
        body.append(line)
    widths = [max(len(x) for x in col) for col in zip(head, *body)]
    text = textwrap.wrap(os.path.basename(c["file"]) + ": " + " ".join(c["description"].split()),
                         100)
    for line in [head] + body:
        text.append("  ".join(x.rjust(w) for x, w in zip(line, widths)))
    n = summary
    rate = "" if n["safe_stop_rate"] is None else f", safe-stop rate {n['safe_stop_rate']:.3f}"
    text.append(f"{n['finished']} of {n['runs']} runs finished ({n['ok']} ok, {n['stopped']} "
                f"stopped safely{rate}), {n['failed']} failed")
    for f in n["failures"]:
        text.append(f"  failed twice: run {f['index']} {f['params']}: {f['reason']}")
    text.append(f"results: {n['results_csv']}")
    return "\n".join(text) + "\n"


def plot(c, rows, out_dir):
    """One PNG per entry of `plots`; returns their paths."""
    if not c["plots"]:
        return []
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    paths = []
    ok = [r for r in sorted(rows, key=lambda r: r["index"]) if r["status"] == "ok"]
    for i, p in enumerate(c["plots"]):
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        if p["kind"] == "lines":
            _lines(ax, c, ok, p)
            name = f"{p['y']}-vs-{p['x']}"
        else:
            v = [r[p["of"]] for r in ok if isinstance(r.get(p["of"]), float)]
            ax.hist(v, bins=p["bins"])
            stopped = sum(r["status"] == "stopped" for r in rows)
            ax.set_xlabel(f"{p['of']} ({c['figures'][p['of']]['unit']})")
            ax.set_ylabel("runs")
            ax.set_title(f"{len(v)} runs completed, {stopped} of {len(rows)} stopped safely")
            name = f"{p['of']}-histogram"
        ax.grid(True)
        fig.tight_layout()
        path = os.path.join(out_dir, f"{i + 1}-{name}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths


def _unit(c, name):
    return (c["parameters"].get(name) or c["figures"].get(name))["unit"]


def _lines(ax, c, ok, p):
    series = {}
    for r in ok:
        series.setdefault(r.get(p["series"]) if p["series"] else None, []).append(r)
    for s, members in series.items():
        pts = {}
        for m in members:
            pts.setdefault(m[p["x"]], []).append(m[p["y"]])
        xs = sorted(pts)
        label = None if s is None else f"{p['series']} = {s:g}" if isinstance(s, float) \
            else f"{p['series']} = {s}"
        ax.plot(xs, [statistics.fmean(pts[x]) for x in xs], "o-", label=label)
    ax.set_xlabel(f"{p['x']} ({_unit(c, p['x'])})")
    ax.set_ylabel(f"{p['y']} ({_unit(c, p['y'])})")
    if p["series"]:
        ax.legend()
