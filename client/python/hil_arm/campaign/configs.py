"""The files of one run: the base experiment, its emulator config and its controller
config, each with its `based_on` files merged (as the C++ loaders merge them), its
relative paths made absolute, the run's parameters applied, and written into the run's
folder. `hilctl experiment NAME --file RUN/experiment.yaml` then repeats the run alone.

A parameter's target is DOCUMENT:KEY, KEY dotted with list indices: `dob.dpf_tau_s`,
`cases[0].payload_kg`, `joints[*].stiffness_nm_per_rad` (every element), `faults.seed`."""
import copy
import os
import re

import yaml

_STEP = re.compile(r"([^.\[\]]+)|\[(\*|\d+)\]")


class Loader(yaml.SafeLoader):
    """YAML as yaml-cpp reads the configs: only true/false are booleans (PyYAML's YAML 1.1
    would turn the key `on:` of a tracker into True)."""


Loader.yaml_implicit_resolvers = {
    k: [(tag, regexp) for tag, regexp in v if tag != "tag:yaml.org,2002:bool"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
Loader.add_implicit_resolver("tag:yaml.org,2002:bool",
                             re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))


def _read(path):
    with open(path) as f:
        return yaml.load(f, Loader=Loader)


def _merged(base, over):
    """`over` onto `base`: mappings key by key, anything else replaced (yaml_reader.cpp)."""
    if not isinstance(base, dict) or not isinstance(over, dict):
        return copy.deepcopy(over)
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if k in out else copy.deepcopy(v)
    return out


def resolved(path, depth=0):
    """The document at `path` with its based_on files (same folder) merged in."""
    doc = _read(path)
    if not isinstance(doc, dict) or "based_on" not in doc:
        return doc
    if depth > 8:
        raise ValueError(f"{path}: based_on: more than 8 levels (a cycle?)")
    bases = doc.pop("based_on")
    out = {}
    for b in [bases] if isinstance(bases, str) else bases:
        out = _merged(out, resolved(os.path.join(os.path.dirname(path), b), depth + 1))
    return _merged(out, doc)


def _absolute(node, folder):
    """Relative file names in `node` (those that name an existing file next to it) made
    absolute, so that the document means the same from the run's folder."""
    if isinstance(node, dict):
        return {k: _absolute(v, folder) for k, v in node.items()}
    if isinstance(node, list):
        return [_absolute(v, folder) for v in node]
    if isinstance(node, str) and "://" not in node and not os.path.isabs(node) and (
            "/" in node or os.path.splitext(node)[1]):
        p = os.path.normpath(os.path.join(folder, node))
        if os.path.isfile(p):
            return p
    return node


def load_document(path):
    return _absolute(resolved(path), os.path.dirname(os.path.abspath(path)))


def _controller_name(path):
    return os.path.splitext(os.path.basename(path))[0]


def base_documents(c):
    """{document: (the file it came from, its merged data)} of campaign `c`, before any
    parameter: `controller` (the campaign's, else the experiment's only one) and
    `emulator` (the campaign's emulator_config, else the experiment's; with the campaign's
    fault schedule as its `faults`)."""
    exp_file = c["experiment_file"]
    exp = load_document(exp_file)
    docs = {"experiment": (exp_file, exp)}
    if c["controller"]:
        name = _controller_name(c["controller"])
        cases = exp.get("cases") or [{}]
        exp["controllers"] = {name: c["controller"]}
        exp["cases"] = [{"controller": name, "payload_kg": cases[0].get("payload_kg", 0.0)}]
    ctl = exp.get("controller")
    if ctl is None and isinstance(exp.get("controllers"), dict) and len(exp["controllers"]) == 1:
        ctl = next(iter(exp["controllers"].values()))
    if ctl:
        docs["controller"] = (ctl, load_document(ctl))
    emu = c["emulator_config"] or exp.get("emulator_config")
    if emu:
        data = load_document(emu)
        if c["faults"]:
            data["faults"] = load_document(c["faults"])
        docs["emulator"] = (emu, data)
    return docs


def lookup(data, key):
    """The places KEY names in `data`: a list of (container, index or name). KeyError
    names the first step that is missing."""
    places = [(None, None, data)]
    done = ""
    for m in _STEP.finditer(key):
        name, index = m.group(1), m.group(2)
        nxt = []
        for _, _, node in places:
            if name is not None:
                if not isinstance(node, dict) or name not in node:
                    raise KeyError(f"{done + '.' if done else ''}{name} is missing")
                nxt.append((node, name, node[name]))
            elif not isinstance(node, list):
                raise KeyError(f"{done} is not a list")
            elif index == "*":
                nxt += [(node, i, v) for i, v in enumerate(node)]
            elif int(index) >= len(node):
                raise KeyError(f"{done} has {len(node)} elements")
            else:
                nxt.append((node, int(index), node[int(index)]))
        places = nxt
        done = key[:m.end()]
    if done != key:
        raise KeyError(f"cannot read the key {key!r}")
    return [(container, k) for container, k, _ in places]


def _scaled(v, factor, where):
    if isinstance(v, bool):
        raise ValueError(f"{where}: cannot scale {v!r}")
    if isinstance(v, (int, float)):
        return v * factor
    if isinstance(v, list):
        return [_scaled(x, factor, where) for x in v]
    raise ValueError(f"{where}: cannot scale {v!r}")


def apply(data, action, key, value):
    for container, k in lookup(data, key):
        container[k] = value if action == "set" else _scaled(container[k], value, key)


def write_run_files(c, params, folder):
    """The run's experiment.yaml (+ emulator.yaml, controller.yaml) in `folder`; returns
    the experiment file's path."""
    docs = {name: copy.deepcopy(data) for name, (_, data) in base_documents(c).items()}
    for name, value in params.items():
        p = c["parameters"][name]
        apply(docs[p["document"]], p["action"], p["key"], value)
    os.makedirs(folder, exist_ok=True)
    exp = docs["experiment"]
    for name in ("emulator", "controller"):
        if name not in docs:
            continue
        path = os.path.join(folder, name + ".yaml")
        _write(path, docs[name])
        if name == "emulator":
            exp["emulator_config"] = path
        elif "controller" in exp:
            exp["controller"] = path
        else:
            exp["controllers"] = {k: path for k in exp["controllers"]}
    path = os.path.join(folder, "experiment.yaml")
    _write(path, exp)
    return path


def _write(path, data):
    with open(path, "w") as f:
        f.write("# written by hil_arm.campaign for one run\n")
        yaml.safe_dump(data, f, sort_keys=False, default_flow_style=None, width=100)
