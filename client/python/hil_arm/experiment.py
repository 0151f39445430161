"""Runs hil-controller against a daemon's drive endpoint, as a separate process."""
import os
import subprocess

from hil_arm import BIN_DIR


class ControllerFailed(RuntimeError):
    pass


def run_controller(drive_endpoint, config, program, log_csv=None, name=None,
                   extra_args=(), timeout_s=600, binary=None, curve_key_file=None,
                   server_key_file=None):
    """Blocks until the controller is done; raises ControllerFailed with its last words.
    The key files (as for SessionClient) go to hil-controller for a CURVE daemon. Without
    a name the controller calls itself hil-controller@HOST:PID (unique per run)."""
    binary = binary or os.path.join(BIN_DIR, "hil-controller")
    argv = [binary, "--drive", drive_endpoint, "--config", config, "--program", program]
    if name:
        argv += ["--name", name]
    if curve_key_file or server_key_file:
        argv += ["--curve-key", curve_key_file, "--server-key", server_key_file]
    if log_csv:
        argv += ["--log", log_csv]
    argv += list(extra_args)
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout_s)
    if p.returncode != 0:
        last = p.stdout.strip().splitlines()[-1:] or ["(no output)"]
        raise ControllerFailed(f"hil-controller exited {p.returncode}: {last[0]}")
    return p.stdout
