"""hil_arm: scripting the hil-arm emulator daemon from Python.

Runs on Debian's /usr/bin/python3 with python3-zmq and python3-protobuf. The protocol
modules (hil.v3.*_pb2) are generated into the build tree (build/python); an install
(cmake --install) puts them beside this package in <prefix>/share/hil-arm/python. Set
HIL_PYTHON_PROTO to use another folder, HIL_BUILD_DIR for another build tree.
"""
import os
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
_PYTHON_DIR = os.path.dirname(_HERE)
if os.path.isdir(os.path.join(_PYTHON_DIR, "hil", "v3")):
    # An install prefix: <prefix>/share/hil-arm/python/hil_arm, programs in <prefix>/bin.
    BUILD_DIR = os.path.normpath(os.path.join(_PYTHON_DIR, "..", "..", ".."))
    _DEFAULT_PROTO = _PYTHON_DIR
    DATA_DIR = os.path.dirname(_PYTHON_DIR)  # configs/ and python/
else:
    # The source tree's client/python (also reached through build/share/hil-arm/python).
    SOURCE_DIR = os.path.normpath(os.path.join(os.path.realpath(_HERE), "..", "..", ".."))
    BUILD_DIR = os.environ.get("HIL_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
    _DEFAULT_PROTO = os.path.join(BUILD_DIR, "python")
    DATA_DIR = SOURCE_DIR
BIN_DIR = os.path.join(BUILD_DIR, "bin")
_PROTO = os.environ.get("HIL_PYTHON_PROTO", _DEFAULT_PROTO)
if not os.path.isdir(os.path.join(_PROTO, "hil", "v3")):
    raise ImportError(f"hil_arm: no generated protocol modules in {_PROTO} "
                      "(build the project: bash scripts/setup.sh)")
if _PROTO not in sys.path:
    sys.path.insert(0, _PROTO)

from hil_arm.session import SessionClient, SessionError, SessionTimeout  # noqa: E402,F401
from hil_arm.telemetry import TelemetrySubscriber  # noqa: E402,F401
from hil_arm.experiment import run_controller, ControllerFailed  # noqa: E402,F401
from hil_arm.capture import TelemetryCapture, read_capture  # noqa: E402,F401
