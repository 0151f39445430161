"""hil-web: the page and the Foxglove WebSocket protocol for a running daemon.

  build/bin/hil-web [--emulator EP] [--telemetry EP] [--host H] [--port N]
                    [--token T | --token-file F] [--allow-control]
                    [--curve-key KEY --server-key PUB]

It only subscribes to the daemon's telemetry and uses the session channel like any
client. Loopback by default; any other address only with an access token (refused
otherwise, exit 2). Control actions only with --allow-control.
"""
import argparse
import asyncio
import hmac
import ipaddress
import json
import os
import signal
import socket
import sys

from aiohttp import web

import hil_web
from hil_arm.session import SessionError, SessionTimeout
from hil_web import channels, control, foxglove
from hil_web.daemon import Curve, Daemon
from hil_web.path import Path, PathError

EXIT_REFUSED = 2
COOKIE = "hil_web_token"
PAGE_FILES = {"/": "index.html", "/app.js": "app.js", "/app.js.map": "app.js.map",
              "/style.css": "style.css", "/uPlot.min.css": "uPlot.min.css"}


def is_loopback(host):
    """True when every address the host resolves to is on loopback."""
    try:
        infos = socket.getaddrinfo(host, None)
    except socket.gaierror:
        return False
    addrs = {info[4][0].split("%")[0] for info in infos}
    return bool(addrs) and all(ipaddress.ip_address(a).is_loopback for a in addrs)


def parse_args(argv):
    p = argparse.ArgumentParser(prog="hil-web", description=__doc__.split("\n\n")[0],
                                epilog="Exit codes: 0 stopped by SIGINT/SIGTERM; 2 refused at "
                                "start (off loopback without a token, bad options, port in use).",
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--emulator", default="ipc:///tmp/hil-session", help="the daemon's session endpoint")
    p.add_argument("--telemetry", default=None,
                   help="its telemetry endpoint (default: the one its status announces)")
    p.add_argument("--host", default="127.0.0.1", help="address to serve on (default loopback)")
    p.add_argument("--port", type=int, default=8765, help="port (0: any free one; printed)")
    p.add_argument("--token", help="access token: required of every request (page, WebSocket, API)")
    p.add_argument("--token-file", help="read the token from this file")
    p.add_argument("--program", help="the program (or experiment YAML) a controller runs: "
                   "/hil/contour_error is the flange's distance to its lines and circles")
    p.add_argument("--allow-control", action="store_true",
                   help="let clients reset, set payload, wrench, fault schedule and recording")
    p.add_argument("--curve-key", help="this client's key (hilctl keygen) for a CURVE daemon")
    p.add_argument("--server-key", help="the daemon's .pub")
    p.add_argument("--version", action="version", version="hil-web 0.1.0")
    a = p.parse_args(argv)
    if a.token_file:
        with open(a.token_file) as f:
            a.token = f.read().strip()
    return a


class App:
    def __init__(self, args):
        self.args = args
        self.page_dir = os.path.join(hil_web.WEB_BUILD_DIR, "page")
        self.hub = foxglove.Hub(channels.LIVE, "hil-web",
                                {"/robot_description": self._urdf})
        self.daemon = Daemon(self.hub, args.emulator, args.telemetry,
                             Curve(args.curve_key, args.server_key),
                             Path(args.program) if args.program else None)

    @staticmethod
    def check(args):
        """The options' files, before anything is served (refused: exit 2)."""
        if args.program:
            Path(args.program)
        Curve(args.curve_key, args.server_key)

    def _urdf(self):
        return self.daemon.scenario.urdf_text if self.daemon.scenario else ""

    def authorized(self, request):
        token = self.args.token
        if not token:
            return True
        given = request.query.get("token") or request.cookies.get(COOKIE) or ""
        auth = request.headers.get("Authorization", "")
        if auth.startswith("Bearer "):
            given = auth[7:]
        return hmac.compare_digest(given.encode(), token.encode())

    @staticmethod
    def error(status, code, message):
        return web.json_response({"error": {"code": code, "message": message}}, status=status)

    async def root(self, request):
        if not self.authorized(request):
            return self.error(401, "unauthorized", "a wrong or missing access token")
        if request.headers.get("Upgrade", "").lower() == "websocket":
            return await self.websocket(request)
        return self.page(request)

    def page(self, request):
        path = os.path.join(self.page_dir, PAGE_FILES[request.path])
        if not os.path.isfile(path):
            return self.error(500, "not_built", f"{path} is missing (bash scripts/setup.sh)")
        resp = web.FileResponse(path, headers={"Cache-Control": "no-cache"})
        if self.args.token and "token" in request.query:
            resp.set_cookie(COOKIE, self.args.token, httponly=True, samesite="Strict")
        return resp

    async def asset(self, request):
        if not self.authorized(request):
            return self.error(401, "unauthorized", "a wrong or missing access token")
        return self.page(request)

    async def websocket(self, request):
        ws = web.WebSocketResponse(protocols=(foxglove.SUBPROTOCOL,), max_msg_size=1 << 20,
                                   compress=False)
        if not ws.can_prepare(request).ok:
            return self.error(400, "bad_request", "not a WebSocket upgrade")
        await ws.prepare(request)
        if ws.ws_protocol != foxglove.SUBPROTOCOL:
            await ws.close(code=1002, message=b"subprotocol foxglove.websocket.v1 required")
            return ws
        try:
            rate = float(request.query.get("max_rate", "0"))
        except ValueError:
            rate = 0.0
        await self.hub.serve(ws, rate, request.remote or "?")
        return ws

    async def info(self, request):
        if not self.authorized(request):
            return self.error(401, "unauthorized", "a wrong or missing access token")
        d = self.daemon
        return web.json_response({
            "control": self.args.allow_control, "emulator": self.args.emulator,
            "daemon_up": d.status is not None and d.telemetry_up, "periods": d.periods, "lost": d.lost,
            "clients": [{"name": c.name, "sent": c.sent, "dropped": c.dropped,
                         "max_rate_hz": round(1 / c.min_interval_s, 3) if c.min_interval_s else 0}
                        for c in self.hub.clients]})

    async def control(self, request):
        if not self.authorized(request):
            return self.error(401, "unauthorized", "a wrong or missing access token")
        if not self.args.allow_control:
            return self.error(403, "control_disabled",
                              "hil-web was started without --allow-control")
        try:
            name, fn = control.action(await request.json())
        except (ValueError, control.ControlError) as e:
            return self.error(400, "bad_request", str(e))
        try:
            result = await self.daemon.call(fn)
        except SessionError as e:
            return self.error(409, e.code, e.message)
        except SessionTimeout as e:
            return self.error(504, "timeout", str(e))
        except ValueError as e:
            return self.error(400, "bad_request", str(e))
        return web.json_response({"action": name, "result": result})

    def make(self):
        app = web.Application(client_max_size=1 << 20)
        app.router.add_get("/", self.root)
        for path in PAGE_FILES:
            if path != "/":
                app.router.add_get(path, self.asset)
        app.router.add_get("/api/info", self.info)
        app.router.add_post("/api/control", self.control)
        return app


async def run(args):
    application = App(args)
    runner = web.AppRunner(application.make(), access_log=None, handle_signals=False)
    await runner.setup()
    site = web.TCPSite(runner, args.host, args.port, reuse_address=True, shutdown_timeout=1.0)
    try:
        await site.start()
    except OSError as e:
        print(f"hil-web: cannot serve on {args.host}:{args.port}: {e.strerror}", file=sys.stderr)
        return EXIT_REFUSED
    port = site._server.sockets[0].getsockname()[1]
    host = f"[{args.host}]" if ":" in args.host else args.host
    print(f"hil-web: serving http://{host}:{port}/ for the daemon at {args.emulator}"
          f"{' (control allowed)' if args.allow_control else ''}", flush=True)
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        loop.add_signal_handler(sig, stop.set)
    tasks = [asyncio.ensure_future(application.daemon.read_telemetry()),
             asyncio.ensure_future(application.daemon.poll_status())]
    await stop.wait()
    for t in tasks:
        t.cancel()
    await application.hub.close_all()
    await runner.cleanup()
    return 0


def main(argv=None):
    try:
        args = parse_args(sys.argv[1:] if argv is None else argv)
    except OSError as e:
        print(f"hil-web: {e.filename}: {e.strerror}", file=sys.stderr)
        return EXIT_REFUSED
    if not args.token and not is_loopback(args.host):
        print(f"hil-web: refusing to serve on {args.host} (off loopback) without an access "
              "token (--token or --token-file)", file=sys.stderr)
        return EXIT_REFUSED
    try:
        App.check(args)
    except (PathError, ValueError, OSError) as e:
        print(f"hil-web: {e}", file=sys.stderr)
        return EXIT_REFUSED
    try:
        os.nice(5)  # below the daemon's loop: the view never competes with it
    except OSError:
        pass
    return asyncio.run(run(args))


if __name__ == "__main__":
    sys.exit(main())
