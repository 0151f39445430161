// `hilctl record export FILE --mcap OUT` round trip: a recording of a controller's run,
// exported, read back with @mcap/core's indexed reader; every message is decoded with
// the schema the MCAP file carries and compared with the source recording's entry
// (decoded with the build's descriptor set).
import { test } from "node:test";
import assert from "node:assert/strict";
import { open, readFile } from "node:fs/promises";
import { join } from "node:path";
import { McapIndexedReader } from "@mcap/core";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";
import { channelType, decode } from "../page/schemas.js";
import { Emulator, runController, run, tempDir, BIN, BUILD, SOURCE } from "./fixture.mjs";

const hilctl = (emulator, ...args) => run(join(BIN, "hilctl"), ["--emulator", emulator.session, ...args]);

// The recording's entries, decoded: {kind: "header" | "period" | ..., value}.
async function readRecording(path) {
  const set = descriptor.FileDescriptorSet.decode(await readFile(join(BUILD, "proto", "hil_v3.desc")));
  const Entry = protobuf.Root.fromDescriptor(set).lookupType("hil.v3.RecordingEntry");
  const data = new Uint8Array(await readFile(path));  // not a Buffer: bytes fields as in MCAP's
  assert.equal(new TextDecoder().decode(data.subarray(0, 8)), "HILREC1\n");
  const reader = protobuf.Reader.create(data.subarray(8));
  const out = [];
  while (reader.pos < reader.len) {
    const entry = decode(Entry, reader.bytes());
    const kind = Object.keys(entry).find((k) => ["header", "period", "session", "drive"].includes(k) && entry[k]);
    out.push({ kind, value: entry[kind] });
  }
  return out;
}

async function readMcap(path) {
  const handle = await open(path, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await handle.read(buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const types = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (ch.topic.startsWith("/hil/sensors/")) {  // JSON with a JSON schema: named values
      assert.equal(schema.encoding, "jsonschema");
      assert.equal(ch.messageEncoding, "json");
      const fields = Object.keys(JSON.parse(new TextDecoder().decode(schema.data)).properties);
      types.set(id, { topic: ch.topic, fields, json: true });
      continue;
    }
    assert.equal(schema.encoding, "protobuf");
    assert.equal(ch.messageEncoding, "protobuf");
    types.set(id, { topic: ch.topic, type: channelType({ topic: ch.topic, schemaName: schema.name, schema: schema.data, schemaEncoding: "protobuf" }) });
  }
  const byTopic = {};
  let lastTime = 0n;
  for await (const m of reader.readMessages()) {
    assert.ok(m.logTime >= lastTime, "messages out of time order");
    lastTime = m.logTime;
    const { topic, type, json } = types.get(m.channelId);
    (byTopic[topic] ||= []).push(json ? JSON.parse(new TextDecoder().decode(m.data)) : decode(type, m.data));
  }
  const attachments = [];
  for await (const a of reader.readAttachments()) attachments.push(a);
  const metadata = [];
  for await (const md of reader.readMetadata()) metadata.push(md);
  await handle.close();
  const fields = Object.fromEntries([...types.values()].filter((t) => t.json).map((t) => [t.topic, t.fields]));
  return { byTopic, fields, attachments, metadata, statistics: reader.statistics };
}

// What /hil/sensors/NAME should hold: each new sample of the sensor, named as in the CSV
// export ("t1_x_m"), computed here from the recording's periods and its header.
function expectedSamples(periods, info, index) {
  const suffix = (u) => { const s = u.replace(/\//g, "_").replace(/[^A-Za-z0-9_]/g, "").toLowerCase();
    return s === "" || s === "1" ? "" : "_" + s.replace(/_+/g, "_"); };
  const names = info.channels.map((c, k) => `${info.name}_${c}${suffix(info.units[k] ?? "")}`);
  const out = [];
  let last = null;
  for (const p of periods) {
    const s = p.feedback.sensors[index];
    if (s.sample_time_ns === last) continue;
    last = s.sample_time_ns;
    const m = { [`${info.name}_valid`]: s.valid, [`${info.name}_time_ns`]: s.sample_time_ns };
    names.forEach((n, k) => (m[n] = s.values[k]));
    out.push(m);
  }
  return { names, out };
}

test("a recording exported as MCAP reads back message for message", async () => {
  const dir = tempDir("hil-web-mcap-");
  const emulator = new Emulator(dir);
  const rec = join(dir, "run.hilrec"), out = join(dir, "run.mcap");
  try {
    for (const args of [["status"], ["record", "start", rec], ["reset"], ["payload", "0.5"]]) {
      let r = await hilctl(emulator, ...args);
      for (let i = 0; r.code !== 0 && args[0] === "status" && i < 50; i++) r = await hilctl(emulator, ...args);
      assert.equal(r.code, 0, `hilctl ${args.join(" ")}: ${r.stderr}`);
    }
    assert.equal(await runController(emulator, "tests/data/short_move.yaml"), 0);
    assert.equal((await hilctl(emulator, "record", "stop")).code, 0);
  } finally {
    assert.equal(await emulator.stop(), 0);
  }
  const r = await run(join(BIN, "hilctl"), ["--json", "record", "export", rec, "--mcap", out]);
  assert.equal(r.code, 0, r.stderr);
  const summary = JSON.parse(r.stdout);

  const source = await readRecording(rec);
  const mcap = await readMcap(out);
  const periods = source.filter((e) => e.kind === "period").map((e) => e.value);
  assert.ok(periods.length >= 1000, `${periods.length} periods recorded`);
  assert.equal(summary.periods, periods.length);
  assert.equal(mcap.byTopic["/hil/period"].length, periods.length);
  mcap.byTopic["/hil/period"].forEach((m, i) => assert.deepEqual(m, periods[i], `period ${i} differs`));
  for (const [kind, topic] of [["drive", "/hil/drive_event"], ["session", "/hil/session_event"]]) {
    const events = source.filter((e) => e.kind === kind).map((e) => e.value);
    assert.ok(events.length >= 1, `no ${kind} events recorded`);
    assert.deepEqual(mcap.byTopic[topic], events);
  }
  const header = source[0].value;
  const robot = mcap.byTopic["/robot_description"];
  assert.equal(robot.length, 1);
  assert.equal(robot[0].urdf, await readFile(join(SOURCE, "configs/robots/dobdpf_5dof.urdf"), "utf8"));
  const tf = mcap.byTopic["/tf"];
  assert.equal(tf.length, Math.ceil(periods.length / 10));  // every 10 ms at 1 ms
  const joints = robot[0].urdf.match(/<joint /g).length;  // the 5 axes and the flange
  assert.equal(tf[0].transforms.length, 2 * joints + 1);  // true arm, encoder arm and its root
  assert.ok(header.sensors.length >= 1, "the recording has no sensors");
  header.sensors.forEach((info, i) => {
    const topic = `/hil/sensors/${info.name}`;
    const { names, out: expected } = expectedSamples(periods, info, i);
    assert.ok(expected.length >= 2, `${topic}: ${expected.length} samples`);
    assert.deepEqual(mcap.fields[topic], [`${info.name}_valid`, `${info.name}_time_ns`, ...names]);
    assert.deepEqual(mcap.byTopic[topic], expected, `${topic} differs from the recording`);
  });
  assert.ok(mcap.fields["/hil/sensors/t1"].includes("t1_x_m"), "the tracker's x is not named t1_x_m");
  assert.equal(mcap.attachments.length, 1);
  assert.equal(new TextDecoder().decode(mcap.attachments[0].data), header.emulator_config_yaml);
  assert.equal(mcap.metadata[0].metadata.get("emulator_config_path"), header.emulator_config_path);
  assert.equal(Number(mcap.statistics.messageCount), summary.written);
});

test("a file that is no recording is refused with its name", async () => {
  const dir = tempDir("hil-web-mcap-bad-");
  const bad = join(dir, "bad.hilrec");
  await (await open(bad, "w")).writeFile("not a recording");
  const r = await run(join(BIN, "hilctl"), ["record", "export", bad, "--mcap", join(dir, "x.mcap")]);
  assert.equal(r.code, 1);
  assert.match(r.stderr, /bad\.hilrec: not a hil-arm recording/);
});
