"""The control actions the page may ask for (POST /api/control, JSON), each one session
request; only when hil-web was started with --allow-control."""


class ControlError(Exception):
    """A request that is not a valid control action (HTTP 400)."""


def _floats(value, n, what):
    try:
        out = [float(v) for v in value]
    except (TypeError, ValueError) as e:
        raise ControlError(f"{what}: a list of numbers") from e
    if n and len(out) != n:
        raise ControlError(f"{what}: {n} numbers")
    return out


def _number(body, key):
    try:
        return float(body[key])
    except KeyError as e:
        raise ControlError(f"{key} is missing") from e
    except (TypeError, ValueError) as e:
        raise ControlError(f"{key}: a number") from e


def action(body):
    """(name, fn(SessionClient) -> JSON-able result) for a request body, or ControlError."""
    if not isinstance(body, dict):
        raise ControlError("the body is a JSON object")
    name = body.get("action")
    if name == "reset":
        q = _floats(body["q"], 0, "q") if body.get("q") is not None else None
        return name, lambda s: {"joint_position_rad": s.reset(q)}
    if name == "payload":
        kg = _number(body, "kg")
        return name, lambda s: {"mass_kg": s.set_payload(kg)}
    if name == "wrench":
        shape = str(body.get("shape", "constant"))
        force = _floats(body.get("force_n", [0, 0, 0]), 3, "force_n")
        hz, dur = float(body.get("frequency_hz", 0)), float(body.get("duration_s", 0))

        def wrench(s):
            p = s.set_wrench(shape=shape, force_n=force, frequency_hz=hz, duration_s=dur)
            return {"shape": shape, "force_n": [p.force_n.x, p.force_n.y, p.force_n.z]}
        if shape.upper() not in ("NONE", "CONSTANT", "SINUSOID", "SQUARE"):
            raise ControlError(f"shape {shape!r}: none, constant, sinusoid or square")
        return name, wrench
    if name == "faults":
        faults = body.get("faults", [])
        if not isinstance(faults, list) or not all(isinstance(f, dict) and "kind" in f for f in faults):
            raise ControlError("faults: a list of {kind, at_s, ...} objects")
        seed = int(body.get("seed", 1))
        return name, lambda s: {"scheduled": s.set_fault_schedule(faults, seed)}
    if name == "record_start":
        path = body.get("path")
        if not isinstance(path, str) or not path:
            raise ControlError("path: the recording file on the daemon's machine")
        return name, lambda s: _recording(s.start_recording(path))
    if name == "record_stop":
        return name, lambda s: _recording(s.stop_recording())
    raise ControlError(f"unknown action {name!r}: reset, payload, wrench, faults, "
                       "record_start, record_stop")


def _recording(r):
    return {"recording": r.recording, "path": r.path, "entries": r.entries, "bytes": r.bytes}
