// Helpers shared by the bridge's test scripts: arguments, a hard timeout, failing with a message, decoding
// a channel's messages with the schema the channel itself advertised, and the protocol's binary frames.
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

export const SUBPROTOCOL = "foxglove.websocket.v1";

/** A required option: a number or a string. */
export const NUM = Symbol("number");
export const STR = Symbol("string");

/** --key value pairs of process.argv (--map-width -> mapWidth); `spec` gives each key's default, or NUM/STR. */
export function parseArgs(spec) {
  const out = {};
  const argv = process.argv.slice(2);
  const isNum = (k) => spec[k] === NUM || typeof spec[k] === "number";
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (!a.startsWith("--")) fail(`unexpected argument ${a}`);
    const key = a.slice(2).replace(/-([a-z])/g, (_, c) => c.toUpperCase());
    if (!(key in spec)) fail(`unknown option ${a}`);
    if (i + 1 >= argv.length) fail(`option ${a} needs a value`);
    const v = argv[++i];
    out[key] = isNum(key) ? Number(v) : v;
    if (isNum(key) && (v.trim() === "" || !Number.isFinite(out[key]))) fail(`option ${a}: '${v}' is not a number`);
  }
  for (const [k, v] of Object.entries(spec)) {
    if (k in out) continue;
    if (v === NUM || v === STR) fail(`missing option --${k.replace(/[A-Z]/g, (c) => "-" + c.toLowerCase())}`);
    out[k] = v;
  }
  return out;
}

const cleanups = [];
/** fn runs (once) before the process exits through fail() or the overall timeout. */
export function onCleanup(fn) {
  cleanups.push(fn);
}

async function runCleanups() {
  while (cleanups.length) {
    const fn = cleanups.pop();
    try {
      await Promise.race([fn(), sleep(5000)]);
    } catch {
      // cleaning up after a failure: the failure is what counts
    }
  }
}

class Failed extends Error {}
let failing = false;
/** Prints the reason, runs the cleanups and exits non-zero; throws so that the caller goes no further. */
export function fail(message) {
  failNow(message);
  throw new Failed(message);
}

function failNow(message) {
  if (failing) return;
  failing = true;
  process.stderr.write(`FAIL: ${message}\n`);
  process.exitCode = 1;
  runCleanups().finally(() => process.exit(1));
}

/** Exits with the reason once `seconds` have passed, whatever the script is waiting for. */
export function overallTimeout(seconds, what) {
  const t = setTimeout(() => failNow(`${what}: overall timeout of ${seconds} s`), seconds * 1000);
  t.unref();
}

/** Exits 0 after the cleanups (browsers, sockets). */
export async function pass() {
  await runCleanups();
  process.exit(0);
}

function onUncaught(e) {
  if (e instanceof Failed) return;
  failNow(`unexpected error: ${e?.stack ?? e}`);
}
process.on("unhandledRejection", onUncaught);
process.on("uncaughtException", onUncaught);

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Polls cond() every `everyMs` until it is truthy (returns its value) or `seconds` pass (fails with `what`). */
export async function waitUntil(cond, seconds, what, everyMs = 50) {
  const deadline = Date.now() + seconds * 1000;
  for (;;) {
    const v = cond();
    if (v) return v;
    if (Date.now() > deadline) {
      const detail = typeof what === "function" ? what() : what;
      fail(`timed out after ${seconds} s waiting for ${detail}`);
    }
    await sleep(everyMs);
  }
}

/** Field of a decoded protobuf object by its .proto (snake_case) name; protobufjs may have camel-cased it. */
export function get(obj, name) {
  if (obj == null) return undefined;
  if (name in obj) return obj[name];
  return obj[name.replace(/_([a-z0-9])/g, (_, c) => c.toUpperCase())];
}

const textDecoder = new TextDecoder();

/**
 * A decoder for one advertised channel, built from what the channel sent: protobuf with a base64
 * FileDescriptorSet (looked up by the channel's schemaName), or json. Returns {decode(bytes) -> object, type}.
 */
export function channelDecoder(channel) {
  if (channel.encoding === "protobuf") {
    if (channel.schemaEncoding !== undefined && channel.schemaEncoding !== "protobuf") {
      throw new Error(`${channel.topic}: protobuf channel with schemaEncoding ${channel.schemaEncoding}`);
    }
    const bytes = Buffer.from(channel.schema, "base64");
    if (bytes.length === 0) throw new Error(`${channel.topic}: empty schema`);
    const fds = descriptor.FileDescriptorSet.decode(bytes);
    const root = protobuf.Root.fromDescriptor(fds);
    let type;
    try {
      type = root.lookupType(channel.schemaName);
    } catch (e) {
      const files = fds.file.map((f) => f.name).join(", ");
      throw new Error(`${channel.topic}: schema ${channel.schemaName} is not in its FileDescriptorSet (${files}): ${e.message}`);
    }
    return {
      type,
      decode: (u8) => type.toObject(type.decode(u8), { longs: Number, enums: String, defaults: true, arrays: true }),
      encode: (obj) => type.encode(type.fromObject(obj)).finish(),
    };
  }
  if (channel.encoding === "json") {
    return { type: null, decode: (u8) => JSON.parse(textDecoder.decode(u8)), encode: (o) => Buffer.from(JSON.stringify(o)) };
  }
  throw new Error(`${channel.topic}: unexpected encoding ${channel.encoding}`);
}

/** Server binary frame: {op, subscriptionId, timestampNs, payload} for messageData, {op} otherwise. */
export function parseServerBinary(buf) {
  const u8 = buf instanceof ArrayBuffer ? new Uint8Array(buf) : new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  if (u8.length < 1) return { op: -1 };
  const op = u8[0];
  if (op !== 1 || u8.length < 13) return { op };
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  return { op, subscriptionId: dv.getUint32(1, true), timestampNs: dv.getBigUint64(5, true), payload: u8.subarray(13) };
}

/** Client messageData frame: opcode 1, u32 LE channel id, payload. */
export function clientMessageData(channelId, payload) {
  const out = Buffer.alloc(5 + payload.length);
  out[0] = 1;
  out.writeUInt32LE(channelId >>> 0, 1);
  Buffer.from(payload.buffer ?? payload, payload.byteOffset ?? 0, payload.byteLength ?? payload.length).copy(out, 5);
  return out;
}

export function yawOf(q) {
  const x = get(q, "x") ?? 0, y = get(q, "y") ?? 0, z = get(q, "z") ?? 0, w = get(q, "w") ?? 1;
  return Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

export function quatOfYaw(yaw) {
  return { x: 0, y: 0, z: Math.sin(yaw / 2), w: Math.cos(yaw / 2) };
}

/** A goal as the README's JSON form of foxglove.PoseInFrame. */
export function goalJson(x, y, yaw = 0) {
  return {
    timestamp: { sec: 0, nsec: 0 },
    frame_id: "map",
    pose: { position: { x, y, z: 0 }, orientation: quatOfYaw(yaw) },
  };
}

export function round(v, digits = 3) {
  const k = 10 ** digits;
  return Math.round(v * k) / k;
}
