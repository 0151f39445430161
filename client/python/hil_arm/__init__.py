"""hil_arm: scripting the hil-arm emulator daemon from Python.

Runs on Debian's /usr/bin/python3 with python3-zmq and python3-protobuf. The protocol
modules (hil.v1.*_pb2) are generated into the build tree (build/python); set
HIL_PYTHON_PROTO to use another folder.
"""
import os
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.normpath(os.path.join(_HERE, "..", "..", ".."))
BUILD_DIR = os.environ.get("HIL_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
_PROTO = os.environ.get("HIL_PYTHON_PROTO", os.path.join(BUILD_DIR, "python"))
if not os.path.isdir(os.path.join(_PROTO, "hil", "v1")):
    raise ImportError(f"hil_arm: no generated protocol modules in {_PROTO} "
                      "(build the project: bash scripts/setup.sh)")
if _PROTO not in sys.path:
    sys.path.insert(0, _PROTO)

from hil_arm.session import SessionClient, SessionError, SessionTimeout  # noqa: E402,F401
from hil_arm.telemetry import TelemetrySubscriber  # noqa: E402,F401
from hil_arm.experiment import run_controller, ControllerFailed  # noqa: E402,F401
