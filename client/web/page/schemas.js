// Decoding a Foxglove protobuf channel with the schema the server advertised (a
// FileDescriptorSet, base64): used by the page and by the protocol tests alike.
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

function base64Bytes(text) {
  if (typeof Buffer !== "undefined") return new Uint8Array(Buffer.from(text, "base64"));
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

// The message type of a channel: {schemaName, schema (base64 or bytes), schemaEncoding}.
export function channelType(channel) {
  if (channel.schemaEncoding !== "protobuf" && channel.encoding !== "protobuf") {
    throw new Error(`${channel.topic}: not a protobuf channel`);
  }
  const bytes = typeof channel.schema === "string" ? base64Bytes(channel.schema) : channel.schema;
  const root = protobuf.Root.fromDescriptor(descriptor.FileDescriptorSet.decode(bytes));
  return root.lookupType(channel.schemaName);
}

// A decoded message as a plain object: 64-bit integers as numbers, enums as numbers,
// bytes as Uint8Array, defaults filled in.
export function decode(type, data) {
  const view = data instanceof Uint8Array ? data : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  return type.toObject(type.decode(view), { longs: Number, defaults: true, arrays: true });
}
