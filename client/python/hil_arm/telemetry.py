"""The telemetry stream: a SUB socket on the daemon's PUB endpoint.

The daemon sends TelemetryBatch messages (the periods since the last one, 50 by default).
PUB never waits for an observer: one that falls behind loses batches, and sees the gap
in PeriodRecord.sequence (counted in `lost`).
"""
import collections
import zmq

from hil.v3 import telemetry_pb2
from hil_arm.session import read_curve_key_file


class TelemetrySubscriber:
    def __init__(self, endpoint="ipc:///tmp/hil-telemetry", context=None,
                 curve_key_file=None, server_key_file=None):
        """The key files as for SessionClient, for a daemon that runs CURVE."""
        self._ctx = context or zmq.Context.instance()
        self._socket = self._ctx.socket(zmq.SUB)
        if curve_key_file or server_key_file:
            if not (curve_key_file and server_key_file):
                raise ValueError("CURVE needs both curve_key_file and server_key_file")
            public, secret = read_curve_key_file(curve_key_file)
            self._socket.curve_serverkey = read_curve_key_file(server_key_file)[0]
            self._socket.curve_publickey = public
            self._socket.curve_secretkey = secret
        self._socket.setsockopt(zmq.LINGER, 0)
        self._socket.setsockopt(zmq.MAXMSGSIZE, 1 << 20)  # as the daemon's PUB (telemetryLimits)
        self._socket.setsockopt(zmq.RCVHWM, 10000)
        self._socket.setsockopt(zmq.SUBSCRIBE, b"")
        self._socket.connect(endpoint)
        self.last_sequence = 0
        self.received = 0
        self.lost = 0
        self._pending = collections.deque()

    def close(self):
        self._socket.close(linger=0)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def receive(self, timeout_s=1.0):
        """The next PeriodRecord, or None after `timeout_s` without one."""
        if not self._pending:
            if not self._socket.poll(int(timeout_s * 1000)):
                return None
            batch = telemetry_pb2.TelemetryBatch()
            batch.ParseFromString(self._socket.recv())
            self._pending.extend(batch.records)
            if not self._pending:
                return None
        record = self._pending.popleft()
        if self.last_sequence and record.sequence > self.last_sequence + 1:
            self.lost += record.sequence - self.last_sequence - 1
        self.last_sequence = record.sequence
        self.received += 1
        return record
