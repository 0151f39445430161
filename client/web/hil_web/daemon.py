"""hil-web's side of the daemon: the telemetry SUB socket (asyncio) and a session client
(hil_arm's, in a worker thread) for status and the control actions."""
import asyncio
import concurrent.futures
import sys
import time

import zmq
import zmq.asyncio
from zmq.utils.monitor import parse_monitor_message

import hil_web  # noqa: F401  (sys.path)
from hil.v3 import telemetry_pb2
from hil_arm.session import SessionClient, SessionError, SessionTimeout, read_curve_key_file
from hil_web import channels
from hil_web.scenario import Scenario, ScenarioError

STATUS_PERIOD_S = 0.5
TF_MAX_RATE_HZ = 30.0  # /tf is computed at most this often (its clients decimate further)


class Curve:
    def __init__(self, key_file=None, server_key_file=None):
        if bool(key_file) != bool(server_key_file):
            raise ValueError("CURVE needs both --curve-key and --server-key")
        self.key_file, self.server_key_file = key_file, server_key_file

    def apply(self, socket):
        if self.key_file:
            public, secret = read_curve_key_file(self.key_file)
            socket.curve_serverkey = read_curve_key_file(self.server_key_file)[0]
            socket.curve_publickey, socket.curve_secretkey = public, secret


class Daemon:
    def __init__(self, hub, session_endpoint, telemetry_endpoint, curve, path=None):
        self.hub = hub
        self.path = path  # hil_web.path.Path: the contour error's commanded path
        self._arrived = False  # the arm has reached the path's start since the last reset
        self._last_step = 0
        self.session_endpoint = session_endpoint
        # None: the endpoint the daemon announces in its status (followed when it changes)
        self.telemetry_override = telemetry_endpoint
        self.telemetry_endpoint = telemetry_endpoint
        self.curve = curve
        self.scenario = None
        self.status = None
        self.periods = 0
        self.last_sequence = 0
        self.lost = 0
        self.telemetry_up = False  # the SUB socket's handshake with the daemon's PUB is done
        self._last_tf = 0.0
        self._executor = concurrent.futures.ThreadPoolExecutor(1, "hil-web-session")
        kwargs = {}
        if curve.key_file:
            kwargs = {"curve_key_file": curve.key_file, "server_key_file": curve.server_key_file}
        self._session = SessionClient(session_endpoint, timeout_s=2.0, **kwargs)

    async def call(self, fn):
        """A session call (fn takes the SessionClient) in the worker thread."""
        loop = asyncio.get_running_loop()
        return await loop.run_in_executor(self._executor, fn, self._session)

    # --- telemetry ---
    def _subscriber(self, ctx):
        s = ctx.socket(zmq.SUB)
        self.curve.apply(s)
        s.setsockopt(zmq.LINGER, 0)
        s.setsockopt(zmq.MAXMSGSIZE, 1 << 20)  # as the daemon's PUB (telemetryLimits)
        s.setsockopt(zmq.RCVHWM, 10000)
        # after a daemon restart the first periods would go unseen for up to the default 100 ms
        s.setsockopt(zmq.RECONNECT_IVL, 10)
        s.setsockopt(zmq.SUBSCRIBE, b"")
        return s

    async def read_telemetry(self):
        """Subscribes where the daemon's telemetry is (--telemetry, or what its status
        announces: waited for, and followed when a restarted daemon announces another)."""
        ctx = zmq.asyncio.Context()  # not .instance(): that may be the sync one
        while True:
            endpoint = await self._telemetry_endpoint()
            sock = self._subscriber(ctx)
            # the monitor before connect(): a handshake done first would never be reported
            monitor = sock.get_monitor_socket(zmq.EVENT_HANDSHAKE_SUCCEEDED | zmq.EVENT_DISCONNECTED)
            watch = asyncio.ensure_future(self._watch_connection(sock, monitor))
            sock.connect(endpoint)
            print(f"hil-web: telemetry from {endpoint}"
                  f"{'' if self.telemetry_override else ' (as the daemon announces)'}",
                  file=sys.stderr, flush=True)
            receive = asyncio.ensure_future(self._receive(sock))
            try:
                while self.telemetry_override or self.telemetry_endpoint == endpoint:
                    await asyncio.sleep(STATUS_PERIOD_S)
            finally:
                receive.cancel()
                watch.cancel()
                self.telemetry_up = False
                sock.close(0)

    async def _telemetry_endpoint(self):
        if self.telemetry_override:
            return self.telemetry_override
        said = False
        while not self.telemetry_endpoint:
            if not said:
                print(f"hil-web: waiting for the daemon at {self.session_endpoint} to announce "
                      "its telemetry endpoint", file=sys.stderr, flush=True)
                said = True
            await asyncio.sleep(0.1)
        return self.telemetry_endpoint

    async def _watch_connection(self, sock, monitor):
        """telemetry_up follows the SUB's connection: status says "connected" only once
        periods can arrive, so a client started on that word misses none."""
        try:
            while True:
                event = parse_monitor_message(await monitor.recv_multipart())["event"]
                self.telemetry_up = event == zmq.EVENT_HANDSHAKE_SUCCEEDED
        finally:
            sock.disable_monitor()
            monitor.close(0)

    async def _receive(self, sock):
        batch = telemetry_pb2.TelemetryBatch()
        while True:
            data = await sock.recv()
            batch.ParseFromString(data)
            self.on_batch(batch)
            await asyncio.sleep(0)  # a ready recv does not yield: let the senders run

    def on_batch(self, batch):
        now = time.monotonic()
        stamp = time.time_ns()
        hub = self.hub
        for r in batch.records:
            if self.last_sequence and r.sequence > self.last_sequence + 1:
                self.lost += r.sequence - self.last_sequence - 1
            self.last_sequence = r.sequence
            self.periods += 1
            if hub.any_wants(channels.PERIOD.id, now):
                hub.publish(channels.PERIOD, stamp, r.SerializeToString(), now)
            if self.path and self._on_path(r) and hub.any_wants(channels.CONTOUR.id, now):
                hub.publish(channels.CONTOUR, stamp, channels.contour_error(self.path, r), now)
        if not batch.records or self.scenario is None:
            return
        if now - self._last_tf >= 1.0 / TF_MAX_RATE_HZ and hub.any_wants(channels.TF.id, now):
            self._last_tf = now
            tf = channels.frame_transforms(self.scenario, batch.records[-1], stamp)
            hub.publish(channels.TF, stamp, tf, now)

    def _on_path(self, record):
        """From the arm's arrival at the path's start until a reset (its step goes back)."""
        if record.step < self._last_step:
            self._arrived = False
        self._last_step = record.step
        f = record.flange_position_m
        self._arrived = self._arrived or self.path.arrived((f.x, f.y, f.z))
        return self._arrived

    # --- status and scenario ---
    def _load_scenario(self, status):
        try:
            self.scenario = Scenario(status.emulator_config_path)
        except (ScenarioError, ValueError) as e:
            self.scenario = None
            self.hub.set_status(1, f"no arm to show: {e}")
            return
        self.hub.publish(channels.ROBOT, time.time_ns(),
                         channels.robot_description(self.scenario, self.scenario.sensors))

    async def poll_status(self):
        while True:
            try:
                status = await self.call(lambda s: s.status())
            except (SessionTimeout, SessionError) as e:
                self.hub.set_status(2, f"daemon at {self.session_endpoint} not answering: {e}")
                self.status = None
                await asyncio.sleep(STATUS_PERIOD_S)
                continue
            if self.scenario is None or status.emulator_config_path != self.scenario.config_path:
                self._load_scenario(status)
            if not self.telemetry_override and status.telemetry_endpoint:
                self.telemetry_endpoint = status.telemetry_endpoint
            if not self.telemetry_endpoint:
                self.hub.set_status(1, f"the daemon at {self.session_endpoint} announces no "
                                       "telemetry endpoint (started with --telemetry \"\"?)")
            elif not self.telemetry_up:
                self.hub.set_status(1, f"telemetry at {self.telemetry_endpoint} not connected yet")
            elif self.scenario is not None:
                self.hub.set_status(0, f"connected to {status.robot_name}")
            self.status = status
            self.hub.publish(channels.STATUS, time.time_ns(), status.SerializeToString())
            await asyncio.sleep(STATUS_PERIOD_S)
