"""One run of a campaign, on whichever host executes it: the run's files written into
its own folder, then `hilctl experiment NAME` on them, which starts a private lockstep
daemon and the controller and writes result.json; the figures are read from that.

Outcomes: "ok"; "stopped" (hil-controller stopped the arm safely: drives disabled on a
fault word or a supervisor limit; its reason is kept; not a failure); "failed"
(anything else, lost feedback included: the caller retries once, then reports it)."""
import json
import os
import secrets
import shlex
import socket
import subprocess
import time

from hil_arm import BUILD_DIR
from hil_arm.campaign import configs

SAFE_STOP = "hil-controller: drives disabled: "
# The one stop that wall time decides, not the emulation: no feedback for the controller's
# feedback_timeout_s. In lockstep the daemon answers every command, so this means the host
# starved the run (a loaded machine): a failure, retried, never an outcome.
WALL_CLOCK_STOP = "feedback lost"
RUN_TIMEOUT_S = 3600


def hilctl_binary():
    return os.path.join(BUILD_DIR, "bin", "hilctl")


def run_folder(out_dir, run, attempt):
    """Every attempt has a folder of its own: a run redone after its worker died never
    writes over what the dead attempt left."""
    return os.path.join(out_dir, "runs", f"{run['index']:04d}.{attempt}.{secrets.token_hex(3)}")


def figure(result, path):
    """The value at `path` (e.g. cases[0].contour_error_mm.rms) of result.json."""
    node = {"result": result}
    places = configs.lookup(node, "result." + path if not path.startswith("[") else
                            "result" + path)
    container, key = places[0]
    value = container[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise KeyError(f"{path} is not a number")
    return float(value)


def _tail(path, lines=20):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-lines:])
    except OSError:
        return ""


def _stop_reason(folder):
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".log"):
            continue
        with open(os.path.join(folder, name), errors="replace") as f:
            for line in f:
                if line.startswith(SAFE_STOP):
                    return line[len(SAFE_STOP):].strip()
    return None


def _wait(p):
    """hilctl's exit code. Interrupted (Ctrl-C, SIGTERM, a timeout): SIGTERM to hilctl,
    which passes it on to its daemon and controller and waits for them, never SIGKILL."""
    try:
        return p.wait(RUN_TIMEOUT_S)
    except BaseException:
        p.terminate()
        try:
            p.wait(30)
        except subprocess.TimeoutExpired:
            p.kill()
        raise


def run_one(c, run, out_dir, attempt=1):
    """Runs `run` of campaign `c` (spec.load, spec.expand) into a new folder under
    `out_dir`; returns a plain dict (it crosses the Dask wire)."""
    started = time.monotonic()
    folder = run_folder(out_dir, run, attempt)
    exp_file = configs.write_run_files(c, run["params"], folder)
    argv = [hilctl_binary(), "--json", "experiment", c["experiment"], "--file", exp_file,
            "--out", folder, "--no-plot"] + (["--keep"] if c.get("keep_logs") else [])
    out = {"index": run["index"], "key": run["key"], "params": run["params"],
           "attempt": attempt, "folder": folder, "repeat": shlex.join(argv),
           "host": socket.gethostname(), "worker_pid": os.getpid(), "figures": {},
           "reason": "", "stderr": ""}
    with open(os.path.join(folder, "hilctl.out"), "w") as so, \
            open(os.path.join(folder, "hilctl.err"), "w") as se:
        # The run dies with the worker that started it (a killed worker leaves no daemon
        # or controller behind); SIGTERM stops hilctl as Ctrl-C does.
        code = _wait(subprocess.Popen(["setpriv", "--pdeathsig", "TERM"] + argv, stdout=so,
                                      stderr=se, stdin=subprocess.DEVNULL))
    out["exit_code"] = code
    out["wall_s"] = time.monotonic() - started
    if code == 0:
        try:
            with open(os.path.join(folder, "result.json")) as f:
                result = json.load(f)
            out["figures"] = {n: figure(result, f["from"]) for n, f in c["figures"].items()}
            out["status"] = "ok"
        except (OSError, ValueError, KeyError) as e:
            out["status"], out["reason"] = "failed", f"reading result.json: {e}"
        return out
    reason = _stop_reason(folder)
    if code == 1 and reason and not reason.startswith(WALL_CLOCK_STOP):
        out["status"], out["reason"] = "stopped", reason
        return out
    if code == 1 and reason:
        out["status"] = "failed"
        out["reason"] = f"{reason} (in lockstep: the host stalled the run, not the emulated arm)"
        out["stderr"] = _tail(os.path.join(folder, "hilctl.err"))
        return out
    out["status"] = "failed"
    out["stderr"] = _tail(os.path.join(folder, "hilctl.err"))
    out["reason"] = out["stderr"].strip().splitlines()[-1] if out["stderr"].strip() else \
        f"hilctl exited {code}"
    return out
