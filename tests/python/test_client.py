#!/usr/bin/python3
"""The Python client end to end against a real daemon it starts as a process: typed
errors, telemetry, and the circle example (CSV, PNG, recordings that replay bit for bit).
Run by ctest with HIL_BUILD_DIR set."""
import json
import os
import subprocess
import sys
import time
import unittest

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "client", "python"))
import hil_arm  # noqa: E402
import scratch  # noqa: E402
from scratch import scratch_dir  # noqa: E402

BIN = os.path.join(hil_arm.BUILD_DIR, "bin")


class Daemon:
    def __init__(self, tmp):
        base = f"ipc://{tmp}/hil"
        self.session, self.drive, self.telemetry = base + "-session", base + "-drive", base + "-tel"
        self.log = open(os.path.join(tmp, "emulator.log"), "w")
        self.p = subprocess.Popen([os.path.join(BIN, "hil-emulator"), "--session", self.session,
                                   "--drive", self.drive, "--telemetry", self.telemetry],
                                  stdout=self.log, stderr=subprocess.STDOUT)
        c = hil_arm.SessionClient(self.session, timeout_s=0.2)
        for _ in range(100):
            try:
                c.status()
                return
            except hil_arm.SessionTimeout:
                if self.p.poll() is not None:
                    raise RuntimeError("hil-emulator exited at start-up")
        raise RuntimeError("hil-emulator did not answer")

    def stop(self):
        self.p.terminate()
        code = self.p.wait(10)
        self.log.close()
        return code


class ClientTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = scratch_dir("hil-py-")
        cls.daemon = Daemon(cls.tmp)
        cls.session = hil_arm.SessionClient(cls.daemon.session)

    @classmethod
    def tearDownClass(cls):
        cls.session.close()
        assert cls.daemon.stop() == 0

    def test_typed_errors_and_the_daemon_keeps_serving(self):
        with self.assertRaises(hil_arm.SessionError) as e:
            self.session.set_payload(-1.0)
        self.assertEqual(e.exception.code, "ERROR_CODE_OUT_OF_RANGE")
        with self.assertRaises(hil_arm.SessionError):
            self.session.set_wrench("sinusoid", (0, 0, -20), frequency_hz=0.0)
        self.assertEqual(self.session.set_payload(0.0), 0.0)
        self.assertEqual(self.session.status().joint_count, 5)

    def test_every_fault_category_can_be_scheduled_from_python(self):
        kinds = ["channel.loss", "channel.burst_loss", "channel.delay", "channel.jitter",
                 "channel.reorder", "channel.duplicate", "channel.feedback_delay",
                 "encoder.stuck", "encoder.jump", "encoder.missed_counts",
                 "tracker.occlusion", "tracker.noise", "tracker.stale", "tracker.offset",
                 "drive.fault", "drive.voltage_offset", "drive.stuck_output", "drive.estop",
                 "plant.payload_drop", "emulator.restart"]
        # Far in the future, so that the other tests' runs are not disturbed.
        faults = [{"kind": k, "at_s": 1e5, "duration_s": 0.01} for k in kinds]
        faults.append({"kind": "encoder.jump", "at_sequence": 10**9, "joint": 5, "counts": -7})
        faults.append({"kind": "channel.loss", "at_s": 1e5, "duration_s": 0.01,
                       "period_s": 0.1, "probability": 0.25})
        try:
            self.assertEqual(self.session.set_fault_schedule(faults, seed=11), len(faults))
            self.assertEqual(self.session.status().faults_scheduled, len(faults))
            with self.assertRaises(hil_arm.SessionError) as e:
                self.session.set_fault_schedule([{"kind": "encoder.stuck", "joint": 6}])
            self.assertEqual(e.exception.code, "ERROR_CODE_OUT_OF_RANGE")
            self.assertIn("joint", str(e.exception))
            with self.assertRaises(hil_arm.SessionError) as e:
                self.session.set_fault_schedule([{"kind": "drive.melt"}])
            self.assertEqual(e.exception.code, "ERROR_CODE_UNIMPLEMENTED")
            # A refused schedule leaves the one before it armed.
            self.assertEqual(self.session.status().faults_scheduled, len(faults))
        finally:
            self.assertEqual(self.session.set_fault_schedule([]), 0)

    def test_no_daemon_is_a_timeout_not_a_hang(self):
        c = hil_arm.SessionClient(f"ipc://{self.tmp}/nobody", timeout_s=0.3)
        t0 = time.monotonic()
        with self.assertRaises(hil_arm.SessionTimeout):
            c.status()
        self.assertLess(time.monotonic() - t0, 5.0)

    def test_circle_example_writes_csv_png_and_replayable_recordings(self):
        out = os.path.join(self.tmp, "circle")
        with hil_arm.TelemetrySubscriber(self.daemon.telemetry) as sub:
            time.sleep(0.2)
            p = subprocess.run([sys.executable, os.path.join(SRC, "client/python/examples/circle.py"),
                                "--emulator", self.daemon.session, "--out", out],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               timeout=900)
            self.assertEqual(p.returncode, 0, p.stderr[-2000:])
            got = 0
            while sub.receive(timeout_s=0.2) is not None:
                got += 1
        result = json.loads(p.stdout.strip().splitlines()[-1])
        cases = result["cases"]
        self.assertEqual([c["payload_kg"] for c in cases], [0.0, 2.2])
        # DOB-DPF: the weight adds little (the paper: +0.12 mm RMS).
        self.assertLess(cases[1]["rms_mm"] - cases[0]["rms_mm"], 0.3)
        for c in cases:
            self.assertGreater(c["samples"], 10000)
            self.assertGreater(os.path.getsize(c["csv"]), 100000)
        self.assertGreater(os.path.getsize(result["png"]), 10000)
        self.assertGreater(got, 1000)  # the observer saw the runs go by
        r = subprocess.run([os.path.join(BIN, "hilctl"), "--json", "replay",
                            cases[1]["recording"], "--out", os.path.join(self.tmp, "replay")],
                           stdout=subprocess.PIPE, text=True, timeout=900)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertTrue(json.loads(r.stdout)["bit_identical"])


if __name__ == "__main__":
    scratch.main()
