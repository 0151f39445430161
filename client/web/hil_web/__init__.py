"""hil-web: the live view of a running hil-emulator daemon.

A separate process that only subscribes to the daemon's telemetry and talks to its
session channel like any other client: it serves a page (HTTP) and the Foxglove
WebSocket protocol (foxglove.websocket.v1) on one port. Runs on Debian's /usr/bin/python3
(python3-zmq, python3-protobuf, python3-websockets, python3-yaml).
"""
import os
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
_INSTALLED_WEB = os.path.normpath(os.path.join(_HERE, "..", "..", "web"))
# Installed, this package sits in share/hil-arm/python; in the source tree, in client/web
# (whose page/ folder holds the page's sources, so that alone does not tell them apart).
if (os.path.basename(os.path.dirname(_HERE)) == "python"
        and os.path.isdir(os.path.join(_INSTALLED_WEB, "page"))):
    # An install: <prefix>/share/hil-arm/python/hil_web, the web files in share/hil-arm/web
    # (hil_arm and the protocol modules are beside this package on the path).
    WEB_BUILD_DIR = _INSTALLED_WEB
    WEB_SCRIPT_DIR = _INSTALLED_WEB
    _PATHS = (os.path.join(WEB_BUILD_DIR, "python"),)
else:
    SOURCE_DIR = os.path.normpath(os.path.join(_HERE, "..", "..", ".."))
    BUILD_DIR = os.environ.get("HIL_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
    WEB_BUILD_DIR = os.path.join(BUILD_DIR, "web")
    WEB_SCRIPT_DIR = os.path.join(SOURCE_DIR, "client", "web")
    # hil_arm (the Python client) and the generated protocol modules of both schemas.
    _PATHS = (os.path.join(SOURCE_DIR, "client", "python"), os.path.join(BUILD_DIR, "python"),
              os.path.join(WEB_BUILD_DIR, "python"))
for path in _PATHS:
    if path not in sys.path:
        sys.path.insert(0, path)
