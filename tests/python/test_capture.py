#!/usr/bin/python3
"""Telemetry captures in bounded memory: every record goes to the file, the ring keeps
the newest; a capture ten times longer holds no more memory (a publisher in the test over
a real socket, 20000 records of a 5-joint arm's size); and a capture of a controller's
run on a real daemon has every period, in order. Run by ctest with HIL_BUILD_DIR set."""
import os
import subprocess
import sys
import threading
import time
import tracemalloc
import unittest

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "client", "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hil_arm  # noqa: E402
import zmq  # noqa: E402
from hil.v3 import telemetry_pb2  # noqa: E402
from test_client import Daemon, BIN  # noqa: E402
import scratch  # noqa: E402
from scratch import scratch_dir  # noqa: E402


def publish(endpoint, count, batch=50):
    """A PUB socket that sends `count` records in batches once a subscriber is there."""
    ctx = zmq.Context.instance()
    pub = ctx.socket(zmq.PUB)
    pub.setsockopt(zmq.SNDHWM, 0)  # the test's publisher waits for nobody but loses nothing
    pub.bind(endpoint)
    time.sleep(0.3)  # the subscriber connects
    seq = 0
    while seq < count:
        b = telemetry_pb2.TelemetryBatch()
        for _ in range(min(batch, count - seq)):
            seq += 1
            r = b.records.add()
            r.sequence = seq
            r.step = seq
            r.link_position_rad.extend([0.1 * seq] * 5)
            r.motor_position_rad.extend([0.2 * seq] * 5)
            r.feedback.encoder_counts.extend([seq] * 5)
        pub.send(b.SerializeToString())
        if seq % 2000 == 0:
            time.sleep(0.01)  # let the subscriber keep up
    time.sleep(0.2)
    pub.close(linger=1000)


def capture(tmp, name, count, keep_last):
    endpoint = f"ipc://{tmp}/{name}"
    path = os.path.join(tmp, name + ".hiltel")
    with hil_arm.TelemetrySubscriber(endpoint) as sub:
        t = threading.Thread(target=publish, args=(endpoint, count))
        t.start()
        tracemalloc.start()
        with hil_arm.TelemetryCapture(sub, path, keep_last=keep_last) as cap:
            cap.run(periods=count, idle_timeout_s=5.0)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        t.join()
        return cap, path, peak, sub.lost


class CaptureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = scratch_dir("hil-py-capture-")

    def test_a_long_capture_holds_the_ring_not_the_run(self):
        short, _, short_peak, _ = capture(self.tmp, "short", 2000, keep_last=100)
        cap, path, peak, lost = capture(self.tmp, "long", 20000, keep_last=100)
        self.assertEqual(lost, 0)
        self.assertEqual(cap.captured, 20000)
        self.assertEqual(len(cap.recent), 100)
        self.assertEqual([r.sequence for r in cap.recent], list(range(19901, 20001)))
        seqs = [r.sequence for r in hil_arm.read_capture(path)]
        self.assertEqual(seqs, list(range(1, 20001)))
        self.assertGreater(os.path.getsize(path), 20000 * 50)
        # Ten times the records, the same memory (the ring and a batch): well under what
        # keeping them would take (20000 parsed records: tens of MB).
        self.assertLess(peak, 2 * short_peak + 256 * 1024, (peak, short_peak))

    def test_a_cut_capture_reads_up_to_its_last_whole_record(self):
        _, path, _, _ = capture(self.tmp, "cut", 500, keep_last=0)
        with open(path, "rb") as f:
            data = f.read()
        cut = os.path.join(self.tmp, "cut-short.hiltel")
        with open(cut, "wb") as f:
            f.write(data[:-7])
        self.assertEqual(len(list(hil_arm.read_capture(cut))), 499)

    def test_a_controller_run_on_the_daemon_is_captured_whole(self):
        daemon = Daemon(self.tmp)
        try:
            session = hil_arm.SessionClient(daemon.session)
            session.reset()
            path = os.path.join(self.tmp, "run.hiltel")
            with hil_arm.TelemetrySubscriber(daemon.telemetry) as sub:
                time.sleep(0.2)
                done = threading.Event()
                with hil_arm.TelemetryCapture(sub, path, keep_last=10) as cap:
                    t = threading.Thread(target=lambda: cap.run(stop=done.is_set,
                                                                idle_timeout_s=3.0))
                    t.start()
                    subprocess.run([os.path.join(BIN, "hil-controller"), "--drive", daemon.drive,
                                    "--program", os.path.join(SRC, "tests/data/short_move.yaml")],
                                   check=True, stdout=subprocess.DEVNULL, timeout=300)
                    t.join(timeout=60)
            applied = session.status().commands_applied
            session.close()
            seqs = [r.sequence for r in hil_arm.read_capture(path)]
            self.assertEqual(sub.lost, 0)
            self.assertEqual(len(seqs), applied)
            self.assertEqual(seqs, list(range(seqs[0], seqs[0] + len(seqs))))
            self.assertEqual(len(cap.recent), 10)
        finally:
            self.assertEqual(daemon.stop(), 0)


if __name__ == "__main__":
    scratch.main()
