"""hil_arm.drive: your own controller in Python, on the same library as hil-controller.

    from hil_arm.drive import Robot

    with Robot("ipc:///tmp/hil-drive") as robot:
        for _ in range(1000):
            state = robot.step(kp * (q_goal - state.q))   # numpy in, numpy out

Robot connects over ipc://, tcp:// (CURVE with curve_key_file/server_key_file) or shm://,
and its lease is yours until stop() or the end of the `with`. step() (or send() then
receive()) is one cycle; control(callback) is libfranka's loop: callback(state, period_s)
returns joint torques [N m] or Torques(tau, finished=True). Every error is an Error with
its data (LeaseHeld.holder, DriveFault.fault_word, CommandRefused.code); by the time it is
raised the drives are off and the lease released. A Ctrl-C while a call waits does the
same and is raised as KeyboardInterrupt. docs/SDK.md has the rest.
"""
import hil_arm  # noqa: F401  (puts the build's or the install's modules on sys.path)

from _hil_arm import (  # noqa: F401
    PROTOCOL_VERSION, Robot, RobotInfo, RobotState, JointInfo, SensorInfo, SensorSample,
    Torques, Error, NetworkError, HandshakeTimeout, CurveRefused, FeedbackLost,
    ConnectionClosed, ProtocolError, IncompatibleVersion, WrongChannel, LeaseHeld,
    CommandRefused, ControlError, DriveFault, Interrupted)
