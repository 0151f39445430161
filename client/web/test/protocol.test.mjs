// hil-web's Foxglove WebSocket protocol, read by Foxglove's own client library
// (@foxglove/ws-protocol) while hil-controller runs against a lockstep daemon; the access
// token; control actions only with --allow-control.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;
import { channelType, decode } from "../page/schemas.js";
import { join } from "node:path";
import { copyFile } from "node:fs/promises";
import { Emulator, Web, runController, run, tempDir, BIN, SOURCE } from "./fixture.mjs";

let emulator;
before(async () => {
  emulator = new Emulator(tempDir("hil-web-proto-"));
});
after(async () => {
  assert.equal(await emulator.stop(), 0);
});

function connect(url) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  return new FoxgloveClient({ ws });
}

test("a Foxglove client decodes every channel with its advertised schema; periods arrive in sequence", async () => {
  const web = await Web.start(emulator, ["--program", join(SOURCE, "tests/data/short_move.yaml")]);
  try {
    await web.waitForDaemon();
    const client = connect(web.wsUrl);
    const byTopic = new Map();  // topic -> {type, messages: []}
    const bySub = new Map();
    let serverInfo = null;
    const params = new Promise((resolve) => client.on("parameterValues", resolve));
    client.on("serverInfo", (info) => (serverInfo = info));
    const advertised = new Promise((resolve) => client.on("advertise", (channels) => {
      for (const ch of channels) {
        const entry = { type: channelType(ch), messages: [], channel: ch };
        byTopic.set(ch.topic, entry);
        bySub.set(client.subscribe(ch.id), entry);
      }
      resolve(channels);
    }));
    client.on("message", ({ subscriptionId, timestamp, data }) => {
      const e = bySub.get(subscriptionId);
      e.messages.push({ timestamp, value: decode(e.type, data) });
    });
    const channels = await advertised;
    assert.deepEqual(channels.map((c) => c.topic).sort(),
      ["/hil/contour_error", "/hil/period", "/hil/status", "/robot_description", "/tf"]);
    assert.equal(serverInfo.name, "hil-web");
    client.getParameters(["/robot_description"], "p1");

    assert.equal(await runController(emulator, "tests/data/short_move.yaml"), 0);
    await new Promise((r) => setTimeout(r, 1000));  // the last batches and a status poll
    client.close();

    const periods = byTopic.get("/hil/period").messages.map((m) => m.value);
    assert.ok(periods.length >= 500, `only ${periods.length} periods`);
    for (let i = 1; i < periods.length; i++) {
      assert.equal(periods[i].sequence, periods[i - 1].sequence + 1, `a gap after sequence ${periods[i - 1].sequence}`);
    }
    const last = periods[periods.length - 1];
    assert.equal(last.link_position_rad.length, 5);
    assert.equal(last.feedback.encoder_counts.length, 5);
    assert.ok(periods.some((p) => p.command.enable), "no enabled command seen");

    const robot = byTopic.get("/robot_description").messages.at(-1).value;
    assert.equal(robot.robot_name, "dobdpf_5dof");
    assert.match(robot.urdf, /<robot name="dobdpf_5dof">/);
    assert.deepEqual(robot.joint_names, ["joint1", "joint2", "joint3", "joint4", "joint5"]);
    assert.equal(robot.rad_per_count.length, 5);

    const status = byTopic.get("/hil/status").messages.at(-1).value;
    assert.equal(status.robot_name, "dobdpf_5dof");
    assert.ok(status.commands_applied > 0);

    // /tf is computed at most 30 times a second of wall-clock time: a lockstep run of about
    // a thousand periods may last a tenth of a second, so its count is not asserted
    const tfs = byTopic.get("/tf").messages;
    assert.ok(tfs.length >= 1, "no /tf message");
    for (let i = 1; i < tfs.length; i++) {
      const gap = Number(tfs[i].timestamp - tfs[i - 1].timestamp) / 1e9;
      assert.ok(gap >= 0.99 / 30, `/tf ${gap} s after the one before`);
    }
    const frames = tfs.at(-1).value.transforms.map((t) => t.child_frame_id);
    for (const link of ["link1", "link5", "encoder/link5"]) assert.ok(frames.includes(link), `no frame ${link} in ${frames}`);
    for (const t of tfs.at(-1).value.transforms) {
      const q = t.rotation;
      assert.ok(Math.abs(Math.hypot(q.x, q.y, q.z, q.w) - 1) < 1e-9, "a rotation that is no unit quaternion");
    }

    // The path begins where the first move ends (320, 0, 100 mm): the approach to it is no
    // contour error, so the channel starts at the first period within 10 mm of that point.
    const contour = byTopic.get("/hil/contour_error").messages.map((m) => m.value);
    const start = [0.32, 0, 0.1];
    const arrival = periods.findIndex((r) => Math.hypot(...["x", "y", "z"].map((a, i) => r.flange_position_m[a] - start[i])) <= 0.010);
    assert.ok(arrival > 0, `the arm was ${arrival === 0 ? "at the path's start from the first period" : "never at the path's start"}`);
    assert.deepEqual(contour.map((c) => c.sequence), periods.slice(arrival).map((r) => r.sequence));
    // on the way out and back the flange keeps within a few mm of the commanded line
    assert.ok(Math.max(...contour.slice(-300).map((c) => c.error_m)) < 0.005);

    const p = await params;
    assert.equal(p.id, "p1");
    assert.match(p.parameters[0].value, /<robot/);
    const info = await web.info();
    assert.equal(info.lost, 0);
  } finally {
    assert.equal(await web.stop(), 0);
  }
});

test("without --telemetry hil-web subscribes where the daemon's status says its telemetry is", async () => {
  // The emulator's telemetry is on a private endpoint, not the default one.
  const web = await Web.start(emulator, [], 0, null);
  try {
    await web.waitForDaemon();
    assert.match(web.stderr, new RegExp(`telemetry from ${emulator.telemetry} \\(as the daemon announces\\)`));
  } finally {
    assert.equal(await web.stop(), 0);
  }
});

test("with a token, a wrong or missing one is refused (HTTP and WebSocket)", async () => {
  const token = "s3cret-token";
  const web = await Web.start(emulator, ["--token", token]);
  try {
    for (const url of [`${web.url}`, `${web.url}api/info`, `${web.url}?token=wrong`]) {
      const r = await fetch(url);
      assert.equal(r.status, 401, url);
      assert.equal((await r.json()).error.code, "unauthorized");
    }
    assert.equal((await fetch(`${web.url}?token=${token}`)).status, 200);
    const refused = (url) => new Promise((resolve) => {
      const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
      ws.on("unexpected-response", (_req, res) => resolve(res.statusCode));
      ws.on("open", () => { ws.close(); resolve("open"); });
      ws.on("error", () => {});
    });
    assert.equal(await refused(web.wsUrl), 401);
    assert.equal(await refused(`${web.wsUrl}?token=wrong`), 401);
    assert.equal(await refused(`${web.wsUrl}?token=${token}`), "open");
  } finally {
    assert.equal(await web.stop(), 0);
  }
});

test("off loopback without a token hil-web refuses to start", async () => {
  const r = await run(`${BIN}/hil-web`, ["--host", "0.0.0.0", "--port", "0"]);
  assert.equal(r.code, 2);
  assert.match(r.stderr, /off loopback\) without an access token/);
});

test("control actions are refused without --allow-control, carried out with it", async () => {
  const post = (web, body) => fetch(`${web.url}api/control`, {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  let web = await Web.start(emulator);
  try {
    for (const body of [{ action: "payload", kg: 1.0 }, { action: "reset" }, { action: "record_start", path: "/tmp/x" }]) {
      const r = await post(web, body);
      assert.equal(r.status, 403);
      assert.equal((await r.json()).error.code, "control_disabled");
    }
    assert.equal((await web.info()).control, false);
  } finally {
    assert.equal(await web.stop(), 0);
  }
  web = await Web.start(emulator, ["--allow-control"]);
  try {
    await web.waitForDaemon();
    let r = await post(web, { action: "payload", kg: 1.5 });
    assert.equal(r.status, 200);
    assert.equal((await r.json()).result.mass_kg, 1.5);
    r = await post(web, { action: "payload", kg: -1 });  // the daemon's typed error
    assert.equal(r.status, 409);
    assert.equal((await r.json()).error.code, "ERROR_CODE_OUT_OF_RANGE");
    r = await post(web, { action: "launch" });
    assert.equal(r.status, 400);
    r = await post(web, { action: "payload", kg: 0 });
    assert.equal(r.status, 200);
  } finally {
    assert.equal(await web.stop(), 0);
  }
});

test("hil-web follows a daemon that stops and comes back: an error status, then periods again", async () => {
  const dir = tempDir("hil-web-restart-");
  let daemon = new Emulator(dir);
  const web = await Web.start(daemon);
  try {
    await web.waitForDaemon();
    const client = connect(web.wsUrl);
    const statuses = [];
    let periods = 0;
    client.on("status", (s) => statuses.push(s));
    client.on("advertise", (chs) => client.subscribe(chs.find((c) => c.topic === "/hil/period").id));
    client.on("message", () => periods++);
    const until = async (fn, what) => {
      for (let i = 0; i < 300 && !fn(); i++) await new Promise((r) => setTimeout(r, 100));
      assert.ok(fn(), what);
    };
    assert.equal(await daemon.stop(), 0);
    await until(() => statuses.some((s) => s.level === 2 && /not answering/.test(s.message)), "no error status");
    daemon = new Emulator(dir);
    await until(() => statuses.at(-1).level === 0, "no status back to normal");
    assert.equal(await runController(daemon, "tests/data/short_move.yaml"), 0);
    await until(() => periods >= 1000, `${periods} periods after the restart`);
    client.close();
  } finally {
    assert.equal(await web.stop(), 0);
    assert.equal(await daemon.stop(), 0);
  }
});

test("against a CURVE daemon hil-web reads status and telemetry with its keys, nothing without", async () => {
  const dir = tempDir("hil-web-curve-");
  for (const who of ["server", "web"]) {
    assert.equal((await run(join(BIN, "hilctl"), ["keygen", join(dir, who)])).code, 0);
  }
  await copyFile(join(dir, "web.pub"), join(dir, "allow.txt"));
  const daemon = new Emulator(dir, ["--curve-key", join(dir, "server.key"), "--allow", join(dir, "allow.txt")]);
  const keys = ["--curve-key", join(dir, "web.key"), "--server-key", join(dir, "server.pub")];
  const open = await Web.start(daemon);
  const web = await Web.start(daemon, keys);
  try {
    await web.waitForDaemon();
    const client = connect(web.wsUrl);
    let periods = 0;
    client.on("advertise", (chs) => client.subscribe(chs.find((c) => c.topic === "/hil/period").id));
    client.on("message", () => periods++);
    assert.equal(await runController(daemon, "tests/data/short_move.yaml", keys), 0);
    for (let i = 0; i < 100 && periods < 1000; i++) await new Promise((r) => setTimeout(r, 100));
    assert.ok(periods >= 1000, `${periods} periods through CURVE`);
    client.close();
    const refused = await open.info();
    assert.equal(refused.daemon_up, false);
    assert.equal(refused.periods, 0);
  } finally {
    assert.equal(await web.stop(), 0);
    assert.equal(await open.stop(), 0);
    assert.equal(await daemon.stop(), 0);
  }
});
