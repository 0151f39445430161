// Writes an MCAP file with @mcap/core from the framed stream hil_web/mcap_export.py
// sends on stdin: a JSON line (channels with their protobuf schemas, metadata,
// attachments), then per message channel id (u16), log time (u64), size (u32), bytes.
//   node mcap-writer.mjs OUT      prints {"chunks": ..., "bytes": ...} as JSON
import { open } from "node:fs/promises";
import { McapWriter } from "@mcap/core";

class FileWritable {
  constructor(handle) {
    this.handle = handle;
    this.offset = 0n;
  }
  position() {
    return this.offset;
  }
  async write(buffer) {
    await this.handle.write(buffer);
    this.offset += BigInt(buffer.byteLength);
  }
}

// The stdin bytes, handed out by length.
class Input {
  constructor(stream) {
    this.it = stream[Symbol.asyncIterator]();
    this.buf = Buffer.alloc(0);
    this.done = false;
  }
  async fill(n) {
    while (this.buf.length < n && !this.done) {
      const { value, done } = await this.it.next();
      if (done) this.done = true;
      else this.buf = this.buf.length ? Buffer.concat([this.buf, value]) : value;
    }
    return this.buf.length >= n;
  }
  take(n) {
    const out = this.buf.subarray(0, n);
    this.buf = this.buf.subarray(n);
    return out;
  }
  async line() {
    for (;;) {
      const i = this.buf.indexOf(10);
      if (i >= 0) return this.take(i + 1).toString("utf8");
      if (!(await this.fill(this.buf.length + 1))) throw new Error("stdin ended before the header line");
    }
  }
}

async function main(out) {
  const input = new Input(process.stdin);
  const head = JSON.parse(await input.line());
  const handle = await open(out, "w");
  const writer = new McapWriter({ writable: new FileWritable(handle), useStatistics: true,
    useChunks: true, useChunkIndex: true, useMessageIndex: true, useSummaryOffsets: true });
  await writer.start({ profile: "", library: "hil-arm mcap-writer (@mcap/core)" });
  const ids = new Map();  // stream channel id -> {channelId, sequence}
  for (const ch of head.channels) {
    const schemaId = await writer.registerSchema({ name: ch.schemaName, encoding: ch.schemaEncoding,
      data: new Uint8Array(Buffer.from(ch.schema, "base64")) });
    const channelId = await writer.registerChannel({ topic: ch.topic, schemaId,
      messageEncoding: ch.messageEncoding, metadata: new Map() });
    ids.set(ch.id, { channelId, sequence: 0 });
  }
  await writer.addMetadata({ name: "hil-arm", metadata: new Map(Object.entries(head.metadata)) });
  for (const a of head.attachments) {
    await writer.addAttachment({ name: a.name, mediaType: a.mediaType, logTime: 0n, createTime: 0n,
      data: new TextEncoder().encode(a.data) });
  }
  let messages = 0;
  while (await input.fill(14)) {
    const frame = input.take(14);
    const id = frame.readUInt16LE(0), logTime = frame.readBigUInt64LE(2), size = frame.readUInt32LE(10);
    if (!(await input.fill(size))) throw new Error("stdin ended inside a message");
    const ch = ids.get(id);
    if (!ch) throw new Error(`a message on channel ${id}, which the header did not list`);
    await writer.addMessage({ channelId: ch.channelId, sequence: ch.sequence++, logTime,
      publishTime: logTime, data: new Uint8Array(input.take(size)) });
    messages++;
  }
  if (input.buf.length) throw new Error("stdin ended inside a frame");
  await writer.end();
  await handle.close();
  process.stdout.write(JSON.stringify({ written: messages }) + "\n");
}

if (process.argv.length !== 3) {
  console.error("usage: node mcap-writer.mjs OUT");
  process.exit(100);
}
main(process.argv[2]).catch((e) => {
  console.error(e.message);
  process.exit(1);
});
