#!/usr/bin/python3
"""The pyzmq half of hil-bench's bare ZeroMQ limit (zmq_baseline.h): a minimal lockstep
drive client written from docs/PROTOCOL.md and proto/hil/v3/drive.proto. Hello, the handshake and the frame
that follows it, then a DriveCommand (drives disabled) and its feedback per cycle, then
Goodbye. Prints `cycles_per_s RATE`; exits 1 if a feedback is not the reply to the
command just sent (two commands in flight is not lockstep)."""
import argparse
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("--drive", required=True)
ap.add_argument("--cycles", type=int, default=10000)
ap.add_argument("--modules", required=True, help="the folder of the generated hil/v3 modules")
a = ap.parse_args()
sys.path.insert(0, a.modules)
import zmq  # noqa: E402
from hil.v3 import drive_pb2  # noqa: E402

ctx = zmq.Context(1)
s = ctx.socket(zmq.DEALER)
s.setsockopt(zmq.LINGER, 200)
s.setsockopt(zmq.RCVTIMEO, 2000)
s.setsockopt(zmq.SNDTIMEO, 2000)
s.connect(a.drive)
out, reply = drive_pb2.ControllerMessage(), drive_pb2.EmulatorMessage()


HEADER = b"hil.drive/3"  # every message's first frame


def receive(kind):
    frames = s.recv_multipart()
    if len(frames) != 2 or frames[0] != HEADER:
        sys.exit("not a hil-arm drive endpoint of protocol 3: %r" % frames[0][:16])
    reply.ParseFromString(frames[1])
    if reply.WhichOneof("msg") != kind:
        sys.exit("expected %s, got %s" % (kind, reply.WhichOneof("msg")))


out.hello.protocol_version = 3
out.hello.client_name = "hil-bench minimal pyzmq"
s.send_multipart([HEADER, out.SerializeToString()])
receive("handshake")
joints = reply.handshake.joint_count
period = reply.handshake.control_period_ns
receive("feedback")  # the frame that follows the handshake: left unread, every later
# receive would return the feedback of the command before
out.Clear()
out.command.voltage.extend([0.0] * joints)
t0 = time.perf_counter()
for k in range(1, a.cycles + 1):
    out.command.sequence = k
    out.command.controller_time_ns = k * period
    s.send_multipart([HEADER, out.SerializeToString()])
    receive("feedback")
    if reply.feedback.sequence != k:
        sys.exit("feedback of command %d after command %d: not lockstep" % (reply.feedback.sequence, k))
dt = time.perf_counter() - t0
out.Clear()
out.goodbye.SetInParent()
s.send_multipart([HEADER, out.SerializeToString()])
s.close()
ctx.term()
print("cycles_per_s %.1f" % (a.cycles / dt))
