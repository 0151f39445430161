"""hil-mcap-export RECORDING OUT: a hil-arm recording as MCAP, with the channels and
protobuf schemas of hil-web's live stream (hil_web.channels), written by @mcap/core
(client/web/mcap-writer.mjs, on node). `hilctl record export FILE --mcap OUT` runs it.

Message times: the recording's start (wall clock) plus one control period per period
recorded, so that they increase through resets; events take the time of the period
before them. /tf is written every TF_PERIOD_S of emulated periods. Each sensor also gets
/hil/sensors/NAME (JSON), one message per new sample, its values named as in the CSV
export (t1_valid, t1_time_ns, t1_x_m), so that Foxglove or PlotJuggler plots them by
name rather than as feedback.sensors[i].values[j].
Prints one JSON object on stdout; exit 1 with a line on stderr when it fails.
"""
import argparse
import base64
import json
import os
import struct
import subprocess
import sys

from google.protobuf.message import DecodeError

import hil_web
from hil.v3 import telemetry_pb2
from hil_web import channels
from hil_web.scenario import Scenario, ScenarioError

MAGIC = b"HILREC1\n"
TF_PERIOD_S = 0.01
NODE = os.environ.get("HIL_NODE", "node")


class ExportError(RuntimeError):
    pass


def entries(data, path, state):
    """Every whole RecordingEntry; a partial last one ends it (state["truncated"]).
    """
    if not data.startswith(MAGIC):
        raise ExportError(f"{path}: not a hil-arm recording (no HILREC1 header)")
    pos = len(MAGIC)
    while pos < len(data):
        size, shift, start = 0, 0, pos
        while pos < len(data):
            b = data[pos]
            pos += 1
            size |= (b & 0x7F) << shift
            shift += 7
            if not b & 0x80:
                break
        else:
            state["truncated"] = True
            return
        if pos + size > len(data):
            state["truncated"] = True
            return
        entry = telemetry_pb2.RecordingEntry()
        try:
            entry.ParseFromString(data[pos:pos + size])
        except DecodeError as e:
            raise ExportError(f"{path}: entry at byte {start} does not parse: {e}") from e
        pos += size
        yield entry


def unit_suffix(unit):
    """The CSV export's column suffix (common/hil/log/controller_log_columns.h):
    "m/s^2" -> "_m_s2", "N m" -> "_nm", "1" -> ""."""
    s = "".join("_" if c == "/" else c.lower() for c in unit if c == "/" or c.isalnum())
    return "" if s in ("", "1") else "_" + s


class SensorChannel:
    """/hil/sensors/NAME: a sensor's samples as JSON with named fields."""

    def __init__(self, cid, info):
        self.id = cid
        self.index = None
        self.topic = f"/hil/sensors/{info.name}"
        self.schema_name = f"hil.sensors.{info.name}"
        units = list(info.units) + [""] * (len(info.channels) - len(info.units))
        self.names = [f"{info.name}_{c}{unit_suffix(u)}" for c, u in zip(info.channels, units)]
        self.valid, self.time = f"{info.name}_valid", f"{info.name}_time_ns"
        props = {self.valid: {"type": "boolean"}, self.time: {"type": "integer"},
                 **{n: {"type": "number"} for n in self.names}}
        self.schema = json.dumps({"type": "object", "title": self.schema_name,
                                  "properties": props}).encode()
        self.last_time = None

    def header(self):
        return {"id": self.id, "topic": self.topic, "messageEncoding": "json",
                "schemaName": self.schema_name, "schemaEncoding": "jsonschema",
                "schema": base64.b64encode(self.schema).decode()}

    def message(self, sample):
        """The sample as JSON, or None when it is the one written last."""
        if sample.sample_time_ns == self.last_time:
            return None
        self.last_time = sample.sample_time_ns
        m = {self.valid: sample.valid, self.time: sample.sample_time_ns}
        m.update(zip(self.names, sample.values))
        return json.dumps(m).encode()


class Writer:
    """The framed stream mcap-writer.mjs reads: a JSON line, then per message
    channel id (u16), log time (u64), size (u32) and the bytes."""

    def __init__(self, out_path, chans, metadata, attachments):
        script = os.path.join(hil_web.WEB_SCRIPT_DIR, "mcap-writer.mjs")
        self.proc = subprocess.Popen([NODE, script, out_path], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        head = {"channels": [c.header() if isinstance(c, SensorChannel) else
                             {"id": c.id, "topic": c.topic, "messageEncoding": "protobuf",
                              "schemaName": c.schema_name, "schemaEncoding": "protobuf",
                              "schema": base64.b64encode(c.schema).decode()} for c in chans],
                "metadata": metadata, "attachments": attachments}
        self.proc.stdin.write(json.dumps(head).encode() + b"\n")
        self.count = {c.topic: 0 for c in chans}
        self._topics = {c.id: c.topic for c in chans}

    def write(self, channel, stamp_ns, payload):
        self.proc.stdin.write(struct.pack("<HQI", channel.id, stamp_ns, len(payload)) + payload)
        self.count[channel.topic] += 1

    def close(self):
        self.proc.stdin.close()
        out, err = self.proc.stdout.read(), self.proc.stderr.read()
        if self.proc.wait() != 0:
            raise ExportError(f"mcap-writer: {err.decode().strip() or 'failed'}")
        return json.loads(out or b"{}")


def _scenario(header):
    try:
        return Scenario(header.emulator_config_path, header.emulator_config_yaml)
    except (ScenarioError, ValueError) as e:
        print(f"hil-mcap-export: no /tf and /robot_description: {e}", file=sys.stderr)
        return None


def export(recording, out_path):
    with open(recording, "rb") as f:
        data = f.read()
    state = {"truncated": False}
    it = entries(data, recording, state)
    first = next(it, None)
    if first is None or first.WhichOneof("entry") != "header":
        raise ExportError(f"{recording}: no header entry")
    h = first.header
    scenario = _scenario(h)
    period_ns = h.control_period_ns or 1_000_000
    tf_every = max(1, round(TF_PERIOD_S * 1e9 / period_ns))
    chans = [c for c in channels.RECORDED if scenario or c not in (channels.TF, channels.ROBOT)]
    first_id = max(c.id for c in channels.RECORDED) + 100
    sensor_chans = [SensorChannel(first_id + i, info) for i, info in enumerate(h.sensors)]
    chans += sensor_chans
    metadata = {"emulator_config_path": h.emulator_config_path,
                "timing_mode": str(h.timing_mode), "control_period_ns": str(period_ns),
                "started_unix_ns": str(h.started_unix_ns), "payload_kg": repr(h.payload_kg)}
    attachments = [{"name": os.path.basename(h.emulator_config_path) or "emulator.yaml",
                    "mediaType": "application/yaml", "data": h.emulator_config_yaml}]
    w = Writer(out_path, chans, metadata, attachments)
    stamp = h.started_unix_ns
    if scenario:
        sensors = [{"name": s.name, "kind": s.kind} for s in h.sensors]
        w.write(channels.ROBOT, stamp, channels.robot_description(scenario, sensors))
    n = 0
    for e in it:
        kind = e.WhichOneof("entry")
        if kind == "period":
            stamp = h.started_unix_ns + n * period_ns
            w.write(channels.PERIOD, stamp, e.period.SerializeToString())
            for sc, sample in zip(sensor_chans, e.period.feedback.sensors):
                m = sc.message(sample)
                if m is not None:
                    w.write(sc, stamp, m)
            if scenario and n % tf_every == 0:
                w.write(channels.TF, stamp, channels.frame_transforms(scenario, e.period, stamp))
            n += 1
        elif kind == "drive":
            w.write(channels.DRIVE_EVENT, stamp, e.drive.SerializeToString())
        elif kind == "session":
            w.write(channels.SESSION_EVENT, stamp, e.session.SerializeToString())
    summary = w.close()
    return {"periods": n, "messages": w.count, "truncated": state["truncated"], "mcap": out_path,
            **summary}


def main(argv=None):
    p = argparse.ArgumentParser(prog="hil-mcap-export", description=__doc__.split("\n\n")[0])
    p.add_argument("recording")
    p.add_argument("out", help="the MCAP file to write")
    a = p.parse_args(argv)
    try:
        result = export(a.recording, a.out)
    except (OSError, ExportError) as e:
        print(f"hil-mcap-export: {e}", file=sys.stderr)
        return 1
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
