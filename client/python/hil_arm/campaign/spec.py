"""A campaign file (configs/campaigns/*.yaml): its keys checked as every config of the
project is (an error names the file and the dotted key), and its expansion into runs.

A run is a plain dict of parameter values plus its index; the same file and seed always
give the same runs in the same order."""
import hashlib
import itertools
import json
import os
import random

import yaml

from hil_arm import DATA_DIR
from hil_arm.campaign.configs import Loader

EXPERIMENTS = ("circle", "table1", "tau-sweep", "calibrate", "stiffness", "abdob", "dff-ctc")
DOCUMENTS = ("experiment", "emulator", "controller")
DISTRIBUTIONS = ("uniform", "normal", "integers", "choice")
TOP_KEYS = ("description", "experiment", "file", "controller", "emulator_config", "faults",
            "seed", "draws", "parameters", "figures", "table", "plots")
PARAMETER_KEYS = ("unit", "set", "scale", "values", "range") + DISTRIBUTIONS
FIGURE_KEYS = ("unit", "from")
PLOT_KINDS = {"lines": ("kind", "x", "y", "series"), "histogram": ("kind", "of", "bins")}


def config_search_path():
    """$HIL_ARM_CONFIG_PATH's folders, then the data folder's configs/."""
    env = os.environ.get("HIL_ARM_CONFIG_PATH", "")
    return [d for d in env.split(":") if d] + [os.path.join(DATA_DIR, "configs")]


class CampaignError(ValueError):
    """A campaign file refused: `file`, the dotted `key` and what is wrong."""

    def __init__(self, file, key, what):
        super().__init__(f"{file}: {key}: {what}" if key else f"{file}: {what}")
        self.file, self.key, self.what = file, key, what


class _Reader:
    """A mapping of the file, with the dotted key it sits at."""

    def __init__(self, node, file, key=""):
        self.node, self.file, self.key = node, file, key

    def where(self, key):
        return f"{self.key}.{key}" if self.key else key

    def fail(self, key, what):
        raise CampaignError(self.file, self.where(key), what)

    def only(self, known):
        if not isinstance(self.node, dict):
            raise CampaignError(self.file, self.key, "expected a mapping")
        for k in self.node:
            if k not in known:
                self.fail(k, "unknown key (known: " + ", ".join(known) + ")")

    def has(self, key):
        return self.node.get(key) is not None

    def get(self, key, kind, default=None, required=False):
        if not self.has(key):
            if required:
                self.fail(key, "required key is missing")
            return default
        v = self.node[key]
        ok = isinstance(v, kind) and not (kind in ((int, float), int) and isinstance(v, bool))
        if not ok:
            self.fail(key, f"expected {_kind_name(kind)}, got {v!r}")
        return v

    def path(self, key, required=False):
        """Found as the C++ configs find theirs: beside this file, then in each folder of
        $HIL_ARM_CONFIG_PATH, then in the data folder's configs/ (docs/CONFIG.md)."""
        v = self.get(key, str, required=required)
        if v is None:
            return None
        tried = []
        for d in [os.path.dirname(self.file)] + config_search_path():
            p = os.path.normpath(os.path.join(d, v))
            if os.path.isfile(p):
                return p
            tried.append(p)
        self.fail(key, f"'{v}' not found: tried {', '.join(tried)} (beside the campaign, then "
                       "$HIL_ARM_CONFIG_PATH and the data folder's configs/)")

    def child(self, key):
        return _Reader(self.node[key], self.file, self.where(key))


def _kind_name(kind):
    names = {str: "a text", int: "an integer", (int, float): "a number", list: "a list",
             dict: "a mapping"}
    return names.get(kind, str(kind))


def _numbers(r, key, count=None):
    v = r.get(key, list)
    if count is not None and len(v) != count:
        r.fail(key, f"expected a list of {count} numbers")
    for x in v:
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            r.fail(key, f"expected numbers, got {x!r}")
    return v


def _target(r, key):
    """'DOCUMENT:dotted.key[i]' -> (document, key path)."""
    text = r.get(key, str)
    doc, sep, where = text.partition(":")
    if not sep or doc not in DOCUMENTS or not where:
        r.fail(key, "expected DOCUMENT:KEY with DOCUMENT one of " + ", ".join(DOCUMENTS) +
               f" (e.g. controller:dob.dpf_tau_s), got {text!r}")
    return doc, where


def _parameter(r):
    r.only(PARAMETER_KEYS)
    p = {"unit": r.get("unit", str, required=True)}
    actions = [k for k in ("set", "scale") if r.has(k)]
    if len(actions) != 1:
        r.fail("set", "give exactly one of set (the value replaces the key's) and scale "
               "(the key's numbers are multiplied)")
    p["action"] = actions[0]
    p["document"], p["key"] = _target(r, actions[0])
    sources = [k for k in ("values", "range") + DISTRIBUTIONS if r.has(k)]
    if len(sources) != 1:
        r.fail("values", "give exactly one of values, range (a grid) or " +
               ", ".join(DISTRIBUTIONS) + " (a random draw)")
    source = sources[0]
    if source == "values":
        p["values"] = r.get("values", list)
        if not p["values"]:
            r.fail("values", "an empty list")
    elif source == "range":
        v = _numbers(r, "range")
        if len(v) not in (2, 3) or any(not isinstance(x, int) for x in v):
            r.fail("range", "expected [start, stop] or [start, stop, step], integers")
        p["values"] = list(range(*v))
        if not p["values"]:
            r.fail("range", "an empty range")
    elif source == "choice":
        p["draw"] = ("choice", r.get("choice", list))
        if not p["draw"][1]:
            r.fail("choice", "an empty list")
    else:
        lo, hi = _numbers(r, source, 2)
        if source != "normal" and lo > hi:
            r.fail(source, "the first bound is above the second")
        if source == "integers" and not (isinstance(lo, int) and isinstance(hi, int)):
            r.fail(source, "expected integer bounds")
        p["draw"] = (source, lo, hi)
    numbers = p.get("values") or (p["draw"][1] if p.get("draw", ("",))[0] == "choice" else [])
    if p["action"] == "scale" and any(isinstance(v, bool) or not isinstance(v, (int, float))
                                      for v in numbers):
        r.fail(source, "a scale takes numbers")
    return p


def _plot(r):
    kind = r.get("kind", str, required=True)
    if kind not in PLOT_KINDS:
        r.fail("kind", "expected one of " + ", ".join(PLOT_KINDS))
    r.only(PLOT_KINDS[kind])
    out = {k: r.get(k, str) for k in PLOT_KINDS[kind] if k != "bins"}
    out["bins"] = r.get("bins", int, 20)
    return out


def load(path):
    """The campaign at `path`, checked; raises CampaignError."""
    path = os.path.abspath(path)
    try:
        with open(path) as f:
            doc = yaml.load(f, Loader=Loader)
    except OSError as e:
        raise CampaignError(path, "", f"cannot read ({e.strerror})")
    except yaml.YAMLError as e:
        raise CampaignError(path, "", f"not valid YAML: {e}")
    r = _Reader(doc, path)
    r.only(TOP_KEYS)
    c = {"file": path, "description": r.get("description", str, "")}
    c["experiment"] = r.get("experiment", str, required=True)
    if c["experiment"] not in EXPERIMENTS:
        r.fail("experiment", "expected one of " + ", ".join(EXPERIMENTS))
    c["experiment_file"] = r.path("file") or os.path.join(
        DATA_DIR, "configs", "experiments", c["experiment"] + ".yaml")
    c["controller"] = r.path("controller")
    c["emulator_config"] = r.path("emulator_config")
    c["faults"] = r.path("faults")
    c["seed"] = r.get("seed", int, 1)
    c["draws"] = r.get("draws", int, 1)
    if c["draws"] < 1:
        r.fail("draws", "at least 1")
    c["parameters"] = {}
    for name in r.get("parameters", dict, required=True):
        c["parameters"][name] = _parameter(r.child("parameters").child(name))
    c["figures"] = {}
    for name in r.get("figures", dict, required=True):
        fr = r.child("figures").child(name)
        fr.only(FIGURE_KEYS)
        c["figures"][name] = {"unit": fr.get("unit", str, required=True),
                              "from": fr.get("from", str, required=True)}
    clash = set(c["parameters"]) & set(c["figures"])
    if clash:
        r.fail("figures", "named like a parameter: " + ", ".join(sorted(clash)))
    c["table"] = r.get("table", list, list(grid_names(c)))
    for i, name in enumerate(c["table"]):
        if name not in c["parameters"]:
            r.fail(f"table[{i}]", f"not a parameter: {name!r}")
    c["plots"] = [_plot(_Reader(p, path, f"plots[{i}]"))
                  for i, p in enumerate(r.get("plots", list, []))]
    columns = set(c["parameters"]) | set(c["figures"])
    for i, p in enumerate(c["plots"]):
        for k in ("x", "y", "series", "of"):
            if p.get(k) is not None and p[k] not in columns:
                raise CampaignError(path, f"plots[{i}].{k}",
                                    f"not a parameter or figure: {p[k]!r}")
    _check_documents(c, r)
    return c


def _check_documents(c, r):
    """A target must name a document the base experiment has."""
    from hil_arm.campaign import configs  # the base documents, as the runs derive them
    base = configs.base_documents(c)
    for name, p in c["parameters"].items():
        pr = r.child("parameters").child(name)
        if p["document"] not in base:
            pr.fail(p["action"], f"the base experiment has no {p['document']} config")
        try:
            configs.lookup(base[p["document"]][1], p["key"])
        except KeyError as e:
            pr.fail(p["action"], f"no key {p['key']} in {base[p['document']][0]} ({e.args[0]})")


def grid_names(c):
    return [n for n, p in c["parameters"].items() if "values" in p]


def expand(c):
    """The campaign's runs, in order: every grid point times `draws` random draws (one
    random stream from `seed`, drawn in run order)."""
    names = grid_names(c)
    random_names = [n for n, p in c["parameters"].items() if "draw" in p]
    rng = random.Random(c["seed"])
    runs = []
    for point in itertools.product(*(c["parameters"][n]["values"] for n in names)):
        for _ in range(c["draws"] if random_names else 1):
            params = dict(zip(names, point))
            for n in random_names:
                params[n] = _draw(rng, c["parameters"][n]["draw"])
            runs.append({"index": len(runs), "params": params, "key": run_key(params)})
    return runs


def _draw(rng, d):
    kind = d[0]
    if kind == "uniform":
        return rng.uniform(d[1], d[2])
    if kind == "normal":
        return rng.gauss(d[1], d[2])
    if kind == "integers":
        return rng.randint(d[1], d[2])
    return rng.choice(d[1])


def run_key(params):
    """A short digest of a run's parameter values: what --resume matches on."""
    text = json.dumps(params, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]
