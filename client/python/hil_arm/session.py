"""The session channel: one typed reply (or a typed error) per request, with timeouts.

A DEALER socket, never REQ: a lost reply cannot wedge the client; on a timeout the
socket is replaced and late replies to earlier requests are recognised by request_id.
"""
import itertools

import zmq

from hil.v3 import session_pb2, telemetry_pb2  # noqa: F401  (telemetry: snapshot replies)

# The first frame of every session message (docs/PROTOCOL.md): the channel and protocol.
HEADER = b"hil.session/3"


class SessionError(RuntimeError):
    """The daemon refused a request; `code` is the hil.v3.ErrorCode name."""

    def __init__(self, code, message):
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message


class SessionTimeout(RuntimeError):
    pass


def read_curve_key_file(path):
    """(public, secret) Z85 keys of a `hilctl keygen` file (secret None for a .pub)."""
    keys = {}
    with open(path) as f:
        for line in f:
            name, _, value = line.strip().partition(":")
            if name in ("public", "secret"):
                keys[name] = value.strip().encode()
    if len(keys.get("public", b"")) != 40:
        raise ValueError(f"{path}: no 40-character Z85 public key")
    return keys["public"], keys.get("secret")


class SessionClient:
    def __init__(self, endpoint="ipc:///tmp/hil-session", timeout_s=5.0, context=None,
                 curve_key_file=None, server_key_file=None):
        """`curve_key_file` (yours, from hilctl keygen) and `server_key_file` (the daemon's
        .pub): CURVE, for a daemon off loopback; a key it does not allow times out."""
        self.endpoint = endpoint
        self.timeout_ms = int(timeout_s * 1000)
        self._curve = None
        if curve_key_file or server_key_file:
            if not (curve_key_file and server_key_file):
                raise ValueError("CURVE needs both curve_key_file and server_key_file")
            public, secret = read_curve_key_file(curve_key_file)
            if secret is None:
                raise ValueError(f"{curve_key_file}: no secret key (a .pub file?)")
            self._curve = (read_curve_key_file(server_key_file)[0], public, secret)
        self._ctx = context or zmq.Context.instance()
        self._ids = itertools.count(1)
        self._socket = None
        self._connect()

    def _connect(self):
        if self._socket is not None:
            self._socket.close(linger=0)
        s = self._ctx.socket(zmq.DEALER)
        s.setsockopt(zmq.LINGER, 0)
        s.setsockopt(zmq.MAXMSGSIZE, 5 << 20)  # as the daemon: its largest reply is ~0.35 MB
        s.setsockopt(zmq.RCVHWM, 100)
        s.setsockopt(zmq.SNDHWM, 100)
        if self._curve:
            s.curve_serverkey, s.curve_publickey, s.curve_secretkey = self._curve
        s.connect(self.endpoint)
        self._socket = s

    def close(self):
        if self._socket is not None:
            self._socket.close(linger=0)
            self._socket = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def call(self, request):
        """Sends a hil.v3.SessionRequest; returns the SessionReply or raises."""
        rid = next(self._ids)
        request.request_id = rid
        try:
            self._socket.send_multipart([HEADER, request.SerializeToString()], zmq.NOBLOCK)
        except zmq.Again:
            self._connect()
            raise SessionTimeout(f"session endpoint {self.endpoint} is not accepting requests")
        poller = zmq.Poller()
        poller.register(self._socket, zmq.POLLIN)
        while True:
            if not poller.poll(self.timeout_ms):
                self._connect()
                raise SessionTimeout(f"no reply from the emulator at {self.endpoint} within "
                                     f"{self.timeout_ms} ms (is hil-emulator running?)")
            frames = self._socket.recv_multipart()
            if len(frames) != 2 or frames[0] != HEADER:
                raise SessionError("ERROR_CODE_WRONG_CHANNEL" if frames[0].startswith(b"hil.drive/")
                                   else "ERROR_CODE_PROTOCOL_VERSION",
                                   f"{self.endpoint} is not a hil-arm session endpoint of protocol "
                                   f"3 (its reply began with {frames[0][:16]!r})")
            reply = session_pb2.SessionReply()
            reply.ParseFromString(frames[1])
            if reply.request_id != rid:
                continue  # a late reply to an earlier, timed-out request
            if reply.HasField("error"):
                from hil.v3 import common_pb2
                raise SessionError(common_pb2.ErrorCode.Name(reply.error.code),
                                   reply.error.message)
            return reply

    # --- the requests, typed ---
    def status(self):
        r = session_pb2.SessionRequest()
        r.status.SetInParent()
        return self.call(r).status

    def reset(self, joint_position_rad=None):
        r = session_pb2.SessionRequest()
        r.reset.SetInParent()
        if joint_position_rad is not None:
            r.reset.joint_position_rad.extend(joint_position_rad)
        return list(self.call(r).reset.joint_position_rad)

    def set_payload(self, mass_kg):
        r = session_pb2.SessionRequest()
        r.set_payload.mass_kg = mass_kg
        return self.call(r).payload.mass_kg

    def set_wrench(self, shape="constant", force_n=(0.0, 0.0, 0.0), frequency_hz=0.0,
                   duration_s=0.0, start_time_ns=0, table=None):
        """A force at the flange. `table`: [(t_s, (fx, fy, fz)), ...] for shape "table"."""
        r = session_pb2.SessionRequest()
        p = r.set_wrench.profile
        p.shape = session_pb2.WrenchProfile.Shape.Value("SHAPE_" + shape.upper())
        for t_s, f in table or []:
            s = p.table.add()
            s.t_s = t_s
            s.force_n.x, s.force_n.y, s.force_n.z = f
        p.force_n.x, p.force_n.y, p.force_n.z = force_n
        p.frequency_hz = frequency_hz
        p.duration_s = duration_s
        p.start_time_ns = start_time_ns
        return self.call(r).wrench.profile

    def load_scenario(self, emulator_config_path):
        """Another emulated unit; refused (SessionError) with the file and key if broken."""
        r = session_pb2.SessionRequest()
        r.load_scenario.emulator_config_path = emulator_config_path
        return self.call(r).scenario

    _FAULT_TIMING = ("kind", "at_s", "at_sequence", "duration_s", "period_s")

    def set_fault_schedule(self, faults=(), seed=1):
        """Arms a fault schedule; an empty one clears it. Each fault is a dict written as
        in the YAML files: {"kind": "channel.loss", "at_s": 1.0, "duration_s": 0.05,
        "probability": 1.0} (or "at_sequence": N; "period_s" repeats it); any other key is
        one of the kind's parameters (hilctl faults --list). The daemon checks everything
        and refuses with a SessionError naming the fault and the key. Returns the number
        of faults scheduled."""
        r = session_pb2.SessionRequest()
        r.set_fault_schedule.seed = seed
        for f in faults:
            spec = r.set_fault_schedule.faults.add()
            spec.kind = f["kind"]
            if "at_s" in f:
                spec.at_time_ns = int(round(f["at_s"] * 1e9))
            spec.at_sequence = int(f.get("at_sequence", 0))
            spec.duration_s = float(f.get("duration_s", 0.0))
            spec.period_s = float(f.get("period_s", 0.0))
            for k, v in f.items():
                if k not in self._FAULT_TIMING:
                    spec.parameters[k] = float(v)
        return self.call(r).fault_schedule.scheduled

    def start_recording(self, path):
        r = session_pb2.SessionRequest()
        r.start_recording.path = path
        return self.call(r).recording

    def stop_recording(self):
        r = session_pb2.SessionRequest()
        r.stop_recording.SetInParent()
        return self.call(r).recording

    def telemetry_snapshot(self):
        r = session_pb2.SessionRequest()
        r.telemetry_snapshot.SetInParent()
        return self.call(r).telemetry_snapshot

    def ground_truth_history(self, from_step=0, max_samples=0):
        """Pages the daemon's ground truth from `from_step` on (at most 2000 samples per
        page, `max_samples` 0 for whole pages); raises if it was lost."""
        samples = []
        step = from_step
        while True:
            r = session_pb2.SessionRequest()
            r.ground_truth.history = True
            r.ground_truth.from_step = step
            r.ground_truth.max_samples = max_samples
            page = self.call(r).ground_truth
            samples.extend(page.samples)
            if not page.more or page.next_step == step:
                return samples
            step = page.next_step
