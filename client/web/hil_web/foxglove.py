"""The Foxglove WebSocket protocol (foxglove.websocket.v1), server side, per client.

Each client has its own bounded send queue and sender task, so a slow client loses
messages (counted; the gap shows in PeriodRecord.sequence) and never holds up the
others or the telemetry reader. Decimation is per client: a client that connects with
`?max_rate=HZ` gets at most HZ messages a second on each channel (the newest period when
its turn comes, by the wall clock); without it, every period.
"""
import asyncio
import json
import struct
import time

from aiohttp import WSMsgType

SUBPROTOCOL = "foxglove.websocket.v1"
QUEUE_LIMIT = 4096  # messages waiting for one client; beyond it they are dropped
_MESSAGE_DATA = 0x01


def message_data(subscription_id, stamp_ns, payload):
    return struct.pack("<BIQ", _MESSAGE_DATA, subscription_id, stamp_ns) + payload


class Client:
    def __init__(self, ws, max_rate_hz, name):
        self.ws = ws
        self.name = name
        self.min_interval_s = 1.0 / max_rate_hz if max_rate_hz > 0 else 0.0
        self.subscriptions = {}  # subscription id -> channel id
        self.by_channel = {}     # channel id -> [subscription ids]
        self.last_sent = {}      # channel id -> wall time of the last message
        self.queue = asyncio.Queue(QUEUE_LIMIT)
        self.sent = 0
        self.dropped = 0

    def wants(self, channel_id, now):
        """Whether a message on the channel is due for this client now (decimation)."""
        if not self.by_channel.get(channel_id):
            return False
        if self.min_interval_s and now - self.last_sent.get(channel_id, 0.0) < self.min_interval_s:
            return False
        return True

    def send(self, channel_id, stamp_ns, payload, now):
        self.last_sent[channel_id] = now
        for sid in self.by_channel.get(channel_id, ()):
            self._put(message_data(sid, stamp_ns, payload))

    def send_json(self, obj):
        self._put(json.dumps(obj))

    def _put(self, item):
        try:
            self.queue.put_nowait(item)
        except asyncio.QueueFull:
            self.dropped += 1

    async def run_sender(self):
        while True:
            item = await self.queue.get()
            if item is None:
                return
            if isinstance(item, str):
                await self.ws.send_str(item)
            else:
                await self.ws.send_bytes(item)
            self.sent += 1


class Hub:
    """The clients, the channels and the latest message of each latched channel."""

    def __init__(self, channels, server_name, parameters):
        self.channels = {c.id: c for c in channels}
        self.server_name = server_name
        self.parameters = parameters  # name -> callable returning the value
        self.clients = set()
        self.latched = {}  # channel id -> (stamp_ns, payload)
        self.status = None  # (level, message) shown to every client

    def any_wants(self, channel_id, now):
        return any(c.wants(channel_id, now) for c in self.clients)

    def publish(self, channel, stamp_ns, payload, now=None, due_only=True):
        """Sends to every client the message is due for (latched channels to all)."""
        now = time.monotonic() if now is None else now
        if channel.latched:
            self.latched[channel.id] = (stamp_ns, payload)
        for c in self.clients:
            if not due_only or channel.latched or c.wants(channel.id, now):
                c.send(channel.id, stamp_ns, payload, now)

    def set_status(self, level, message):
        if self.status == (level, message):
            return
        self.status = (level, message)
        for c in self.clients:
            c.send_json({"op": "status", "level": level, "message": message})

    async def close_all(self):
        for c in list(self.clients):
            await c.ws.close(code=1001, message=b"hil-web is stopping")

    def _welcome(self, client):
        client.send_json({"op": "serverInfo", "name": self.server_name,
                          "capabilities": ["parameters"], "supportedEncodings": [],
                          "metadata": {}, "sessionId": str(int(time.time()))})
        client.send_json({"op": "advertise",
                          "channels": [c.advertisement() for c in self.channels.values()]})
        if self.status:
            client.send_json({"op": "status", "level": self.status[0], "message": self.status[1]})

    def _subscribe(self, client, subs):
        for s in subs:
            sid, cid = int(s["id"]), int(s["channelId"])
            if cid not in self.channels or sid in client.subscriptions:
                client.send_json({"op": "status", "level": 1,
                                  "message": f"subscription {sid}: no channel {cid} or id in use"})
                continue
            client.subscriptions[sid] = cid
            client.by_channel.setdefault(cid, []).append(sid)
            if cid in self.latched:
                stamp, payload = self.latched[cid]
                client._put(message_data(sid, stamp, payload))

    def _unsubscribe(self, client, ids):
        for sid in ids:
            cid = client.subscriptions.pop(int(sid), None)
            if cid is not None:
                client.by_channel[cid].remove(int(sid))

    def _get_parameters(self, client, msg):
        names = msg.get("parameterNames") or list(self.parameters)
        values = [{"name": n, "value": self.parameters[n]()} for n in names if n in self.parameters]
        reply = {"op": "parameterValues", "parameters": values}
        if "id" in msg:
            reply["id"] = msg["id"]
        client.send_json(reply)

    def handle(self, client, text):
        try:
            msg = json.loads(text)
            op = msg.get("op")
            if op == "subscribe":
                self._subscribe(client, msg.get("subscriptions", []))
            elif op == "unsubscribe":
                self._unsubscribe(client, msg.get("subscriptionIds", []))
            elif op == "getParameters":
                self._get_parameters(client, msg)
            else:
                client.send_json({"op": "status", "level": 1, "message": f"unsupported op {op!r}"})
        except (ValueError, KeyError, TypeError, AttributeError) as e:
            client.send_json({"op": "status", "level": 2, "message": f"bad message: {e}"})

    async def serve(self, ws, max_rate_hz, name):
        """One connection, until it closes."""
        client = Client(ws, max_rate_hz, name)
        self._welcome(client)
        self.clients.add(client)
        sender = asyncio.ensure_future(client.run_sender())
        try:
            async for msg in ws:
                if msg.type == WSMsgType.TEXT:
                    self.handle(client, msg.data)
                elif msg.type in (WSMsgType.ERROR, WSMsgType.CLOSE):
                    break
        finally:
            self.clients.discard(client)
            sender.cancel()
        return client
