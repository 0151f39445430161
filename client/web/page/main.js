// The page: a Foxglove WebSocket client (@foxglove/ws-protocol) of hil-web, decoding each
// channel with its advertised protobuf schema; decimated by hil-web to MAX_RATE_HZ.
import { FoxgloveClient } from "@foxglove/ws-protocol";
import { channelType, decode } from "./schemas.js";
import { ArmView } from "./arm.js";
import { Chart } from "./charts.js";

const MAX_RATE_HZ = 60;
const FAULT_BITS = { 1: "watchdog", 2: "drive fault", 4: "e-stop" };
const params = new URLSearchParams(location.search);
const token = params.get("token");

// What the tests read (samples received and drawn).
const view = (window.hilView = { periods: 0, statusMessages: 0, connected: false, connects: 0, errors: [] });
let arm = null;
try {
  arm = new ArmView(document.getElementById("arm"));
} catch (e) {
  view.errors.push(`3D view: ${e.message}`);
  document.getElementById("arm").textContent = `no WebGL: ${e.message}`;
}
const chartsDiv = document.getElementById("charts");
let charts = null;
let description = null;

function makeCharts(desc, firstRecord) {
  chartsDiv.textContent = "";
  const joints = desc.joint_names;
  const digital = (firstRecord.command.torque_permille || []).length > 0;
  const trackers = desc.sensor_kinds.map((k, i) => [k, desc.sensor_names[i], i]).filter(([k]) => k === "tracker");
  charts = {
    error: new Chart(chartsDiv, "joint error: encoders minus truth (mrad)", joints),
    torque: new Chart(chartsDiv, digital ? "torque command (per mille)" : "torque command (V)", joints),
    flange: new Chart(chartsDiv, "flange, ground truth (mm)", ["x", "y", "z"]),
    health: new Chart(chartsDiv, "tracker valid / fault word", [...trackers.map(([, n]) => `${n} valid`), "fault word"]),
  };
  charts.all = [charts.error, charts.torque, charts.flange, charts.health];
  charts.trackers = trackers.map(([, , i]) => i);
  charts.digital = digital;
  view.charts = charts;
}

const NO_COMMAND = { voltage: [], torque_permille: [] };
const NO_FEEDBACK = { encoder_counts: [], sensors: [], emulator_time_ns: 0, fault_word: 0 };

function onPeriod(record) {
  const r = { ...record, command: record.command || NO_COMMAND, feedback: record.feedback || NO_FEEDBACK };
  view.periods++;
  view.lastSequence = r.sequence;
  if (!description) return;
  const counts = r.feedback.encoder_counts || [];
  const qEnc = counts.length ? counts.map((c, i) => c * description.rad_per_count[i]) : null;
  const qTrue = r.link_position_rad;
  if (arm) arm.set(qTrue, qEnc);
  if (!charts) makeCharts(description, r);
  const t = r.feedback.emulator_time_ns / 1e9;
  charts.error.push(t, qTrue.map((q, i) => (qEnc ? (qEnc[i] - q) * 1e3 : null)));
  charts.torque.push(t, charts.digital ? r.command.torque_permille : r.command.voltage);
  const f = r.flange_position_m || { x: 0, y: 0, z: 0 };
  charts.flange.push(t, [f.x * 1e3, f.y * 1e3, f.z * 1e3]);
  const sensors = r.feedback.sensors || [];
  charts.health.push(t, [...charts.trackers.map((i) => (sensors[i] && sensors[i].valid ? 1 : 0)), r.feedback.fault_word]);
}

// /hil/contour_error (hil-web --program): a chart of its own from the first sample on.
function onContour(c) {
  if (!charts) return;
  if (!charts.contour) {
    charts.contour = new Chart(chartsDiv, "contour error: flange to the commanded path, from its arrival at the start (mm)", ["contour error"]);
    charts.all.push(charts.contour);
  }
  charts.contour.push(c.emulator_time_ns / 1e9, [c.error_m * 1e3]);
}

function faultNames(word) {
  if (!word) return "none";
  return Object.entries(FAULT_BITS).filter(([b]) => word & b).map(([, n]) => n).join(", ") || String(word);
}

function onStatus(s) {
  view.statusMessages++;
  view.status = s;
  const rows = [
    ["controller", s.controller_connected ? s.controller_name : "none (lease free)"],
    ["timing", s.timing_mode === 2 ? "realtime" : "lockstep"],
    ["emulated time", `${(s.emulator_time_ns / 1e9).toFixed(3)} s`],
    ["drives", s.drives_enabled ? "enabled" : "disabled"],
    ["payload", `${s.payload_kg} kg`],
    ["success rate", `${(100 * s.command_success_rate).toFixed(0)} % of the last 100 periods`],
    ["late periods", s.late_periods],
    ["watchdog trips", s.watchdog_trips],
    ["fault word", faultNames(s.fault_word)],
    ["faults scheduled", s.faults_scheduled],
    ["recording", s.recording ? s.recording_path : "no"],
    ["periods seen", view.periods],
  ];
  const table = document.getElementById("status-table");
  table.innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${String(v).replace(/</g, "&lt;")}</td></tr>`).join("");
}

function onDescription(d) {
  description = d;
  charts = null;
  document.getElementById("robot").textContent = `${d.robot_name} (${d.emulator_config_path})`;
  if (arm) arm.load(d);
  view.robot = d.robot_name;
}

const handlers = { "/hil/period": onPeriod, "/hil/status": onStatus, "/robot_description": onDescription,
  "/hil/contour_error": onContour };

function setConnection(ok, text) {
  const el = document.getElementById("connection");
  el.textContent = text;
  el.className = `state ${ok ? "good" : "bad"}`;
}

function connect() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  const query = `max_rate=${MAX_RATE_HZ}${token ? `&token=${encodeURIComponent(token)}` : ""}`;
  const client = new FoxgloveClient({
    ws: new WebSocket(`${scheme}://${location.host}/?${query}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
  });
  const subs = new Map();  // subscription id -> {type, handler}
  client.on("open", () => { view.connected = true; view.connects++; setConnection(true, "connected"); });
  client.on("advertise", (channels) => {
    for (const ch of channels) {
      const handler = handlers[ch.topic];
      if (!handler) continue;
      subs.set(client.subscribe(ch.id), { type: channelType(ch), handler });
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    const sub = subs.get(subscriptionId);
    if (sub) sub.handler(decode(sub.type, data));
  });
  client.on("status", (s) => {
    if (s.level >= 2) setConnection(false, s.message);
    else if (view.connected) setConnection(true, s.message);
  });
  client.on("close", () => {
    view.connected = false;
    setConnection(false, "hil-web not reachable: reconnecting");
    setTimeout(connect, 1000);
  });
  client.on("error", () => {});
}

function frame() {
  requestAnimationFrame(frame);  // first: an error below must not stop the view
  if (arm) arm.draw();
  if (charts) for (const c of charts.all) c.draw();
  if (arm) view.armFrames = arm.frames;
  if (charts) {
    view.chartSamples = Object.fromEntries(["error", "torque", "flange", "health", "contour"]
      .filter((k) => charts[k]).map((k) => [k, charts[k].drawnSamples]));
  }
}

async function controlRequest(body) {
  const out = document.getElementById("control-result");
  const headers = { "Content-Type": "application/json" };
  if (token) headers.Authorization = `Bearer ${token}`;
  const resp = await fetch("api/control", { method: "POST", headers, body: JSON.stringify(body) });
  const reply = await resp.json();
  out.className = reply.error ? "error" : "";
  out.textContent = reply.error ? `${reply.error.code}: ${reply.error.message}` : `${reply.action}: ${JSON.stringify(reply.result)}`;
  view.lastControl = reply;
}

function controlBody(action) {
  const value = (id) => document.getElementById(id).value;
  switch (action) {
    case "payload": return { action, kg: Number(value("payload-kg")) };
    case "wrench": return { action, shape: "constant", force_n: value("force").trim().split(/\s+/).map(Number) };
    case "wrench-off": return { action: "wrench", shape: "none" };
    case "record_start": return { action, path: value("record-path") };
    case "faults-clear": return { action: "faults", faults: [] };
    default: return { action };
  }
}

async function setupControls() {
  const headers = token ? { Authorization: `Bearer ${token}` } : {};
  const info = await (await fetch("api/info", { headers })).json();
  if (!info.control) return;
  const panel = document.getElementById("controls");
  panel.hidden = false;
  panel.addEventListener("click", (e) => {
    const action = e.target.dataset && e.target.dataset.action;
    if (action) controlRequest(controlBody(action)).catch((err) => view.errors.push(String(err)));
  });
}

connect();
requestAnimationFrame(frame);
setupControls().catch((e) => view.errors.push(String(e)));
