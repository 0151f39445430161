"""What hil-web needs of the emulated unit: its URDF and, per joint, the encoder
resolution and gear ratio (q = counts / CPR * 2 pi / N, as hil-controller computes it),
read from the emulator config the daemon reports in its status."""
import math
import os

import yaml

from hil_web.urdf import Robot


class ScenarioError(RuntimeError):
    pass


def _merge(base, over):
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def load_config(path, text=None):
    """The emulator config as the daemon reads it: `based_on` files merged key by key
    (`text`: the file's content, as a recording holds it)."""
    try:
        if text is None:
            with open(path) as f:
                text = f.read()
        doc = yaml.safe_load(text) or {}
    except OSError as e:
        raise ScenarioError(f"{path}: {e.strerror}") from e
    except yaml.YAMLError as e:
        raise ScenarioError(f"{path}: {e}") from e
    bases = doc.pop("based_on", [])
    merged = {}
    for b in [bases] if isinstance(bases, str) else bases:
        merged = _merge(merged, load_config(os.path.join(os.path.dirname(path), b)))
    return _merge(merged, doc)


class Scenario:
    def __init__(self, config_path, config_text=None):
        self.config_path = config_path
        cfg = load_config(config_path, config_text)
        urdf = (cfg.get("robot") or {}).get("urdf")
        if not urdf:
            raise ScenarioError(f"{config_path}: no robot.urdf")
        self.urdf_path = os.path.normpath(os.path.join(os.path.dirname(config_path), urdf))
        try:
            with open(self.urdf_path) as f:
                self.urdf_text = f.read()
        except OSError as e:
            raise ScenarioError(f"{self.urdf_path}: {e.strerror}") from e
        self.robot = Robot(self.urdf_text)
        joints = cfg.get("joints") or []
        self.rad_per_count = []
        for i, j in enumerate(joints):
            try:
                cpr, gear = float(j["encoder_counts_per_rev"]), float(j["gear_ratio"])
            except KeyError as e:
                raise ScenarioError(f"{config_path}: joints[{i}] has no {e.args[0]}") from e
            self.rad_per_count.append(2.0 * math.pi / cpr / gear)
        self.sensors = cfg.get("sensors") or []

    def encoder_angles(self, counts):
        """The link angles a semi-closed-loop controller believes from the encoders."""
        return [c * k for c, k in zip(counts, self.rad_per_count)]
