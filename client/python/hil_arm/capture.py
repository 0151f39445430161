"""Telemetry captures of any length in bounded memory.

A TelemetryCapture takes records from a TelemetrySubscriber and writes every one to a
file as it comes (b"HILTEL1\\n", then length-delimited PeriodRecords, as protobuf's
delimited streams: read it back with read_capture), keeping only the newest `keep_last`
in memory. The file is flushed every `flush_every` records, so a capture that is killed
loses at most those; the memory held is the ring and one telemetry batch, whatever the
capture's length.
"""
import collections

from hil.v3 import telemetry_pb2

MAGIC = b"HILTEL1\n"


def _varint(n):
    out = bytearray()
    while True:
        byte = n & 0x7F
        n >>= 7
        out.append(byte | (0x80 if n else 0))
        if not n:
            return bytes(out)


def _read_varint(f):
    shift, value = 0, 0
    while True:
        b = f.read(1)
        if not b:
            return None if shift == 0 else -1  # -1: cut inside a length prefix
        value |= (b[0] & 0x7F) << shift
        if not b[0] & 0x80:
            return value
        shift += 7


class TelemetryCapture:
    def __init__(self, subscriber, path=None, keep_last=1000, flush_every=1000):
        """`path` None: no file, the ring only. `keep_last` 0: no ring."""
        self.subscriber = subscriber
        self.recent = collections.deque(maxlen=keep_last) if keep_last else None
        self.path = path
        self._file = open(path, "wb") if path else None
        if self._file:
            self._file.write(MAGIC)
        self._flush_every = max(1, flush_every)
        self.captured = 0

    def close(self):
        if self._file:
            self._file.close()
            self._file = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def lost(self):
        """Frames the subscriber saw missing in the sequence (it fell behind)."""
        return self.subscriber.lost

    def run(self, periods=None, idle_timeout_s=1.0, stop=None):
        """Captures until `periods` records, `idle_timeout_s` without one, or `stop()`
        returns true. Returns the records captured in this call."""
        n = 0
        while periods is None or n < periods:
            if stop is not None and stop():
                break
            record = self.subscriber.receive(timeout_s=idle_timeout_s)
            if record is None:
                break
            self.add(record)
            n += 1
        if self._file:
            self._file.flush()
        return n

    def add(self, record):
        if self._file:
            data = record.SerializeToString()
            self._file.write(_varint(len(data)))
            self._file.write(data)
        if self.recent is not None:
            self.recent.append(record)
        self.captured += 1
        if self._file and self.captured % self._flush_every == 0:
            self._file.flush()


def read_capture(path):
    """The PeriodRecords of a capture file, one at a time (a cut tail is left out)."""
    with open(path, "rb") as f:
        if f.read(len(MAGIC)) != MAGIC:
            raise ValueError(f"{path} is not a telemetry capture (no HILTEL1 magic)")
        while True:
            size = _read_varint(f)
            if size is None or size < 0:
                return
            data = f.read(size)
            if len(data) != size:
                return
            record = telemetry_pb2.PeriodRecord()
            record.ParseFromString(data)
            yield record
