// A real Foxglove client (@foxglove/ws-protocol's FoxgloveClient over `ws`) against the bridge: it decodes
// every channel with the schema that channel advertised, checks the map, trees, pose, scan and tf, sends a
// goal through clientPublish and follows the robot until it is there.
//
// node foxglove_client.mjs --url ws://127.0.0.1:P --map-width W --map-height H --map-resolution R
//                          --goal-x X --goal-y Y [--timeout-s 120]
import fg from "@foxglove/ws-protocol";
import WebSocket from "ws";

import {
  NUM, STR, SUBPROTOCOL, channelDecoder, fail, get, goalJson, onCleanup, overallTimeout, parseArgs, pass, round, waitUntil,
} from "./lib.mjs";

const { FoxgloveClient } = fg;
const args = parseArgs({
  url: STR, mapWidth: NUM, mapHeight: NUM, mapResolution: NUM, goalX: NUM, goalY: NUM, timeoutS: 120, radius: 0.5,
});
overallTimeout(args.timeoutS + 60, "foxglove_client");

const EXPECTED = {
  "/map": ["protobuf", "foxglove.Grid"],
  "/trees": ["protobuf", "foxglove.SceneUpdate"],
  "/robot_pose": ["protobuf", "foxglove.PoseInFrame"],
  "/scan": ["protobuf", "foxglove.LaserScan"],
  "/tf": ["protobuf", "foxglove.FrameTransform"],
  "/planner_status": ["json", null],
};

const t0 = Date.now();
const elapsed = () => (Date.now() - t0) / 1000;
const log = (m) => process.stderr.write(`[${elapsed().toFixed(1)} s] ${m}\n`);

const ws = new WebSocket(args.url, [SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
onCleanup(() => ws.terminate());

let serverInfo = null;
let closed = null;
const channels = new Map(); // topic -> channel
const decoders = new Map(); // channel id -> decoder
const subs = new Map(); // subscription id -> topic
const latest = {}; // topic -> last decoded message
const counts = {}; // topic -> messages
const statuses = [];
const tfEdges = new Set();
let treesWithPoints = null;
let lastPose = null;

client.on("error", (e) => log(`client error: ${e?.message ?? e}`));
client.on("close", (e) => {
  closed = `code ${e?.code} ${e?.reason ?? ""}`;
});
client.on("serverInfo", (info) => {
  serverInfo = info;
});
client.on("status", (s) => {
  statuses.push(s);
  log(`status level ${s.level}: ${s.message}`);
});
client.on("advertise", (list) => {
  for (const c of list) channels.set(c.topic, c);
});
client.on("message", ({ subscriptionId, data }) => {
  const topic = subs.get(subscriptionId);
  if (topic === undefined) fail(`message for unknown subscription ${subscriptionId}`);
  const channel = channels.get(topic);
  let msg;
  try {
    msg = decoders.get(channel.id).decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  } catch (e) {
    fail(`${topic}: cannot decode a message with its own schema ${channel.schemaName}: ${e.message}`);
  }
  counts[topic] = (counts[topic] ?? 0) + 1;
  latest[topic] = msg;
  if (topic === "/tf") tfEdges.add(`${get(msg, "parent_frame_id")}->${get(msg, "child_frame_id")}`);
  if (topic === "/robot_pose") lastPose = msg;
  if (topic === "/trees") {
    const ents = get(msg, "entities") ?? [];
    const points = (id) => {
      const e = ents.find((x) => get(x, "id") === id);
      if (!e) return 0;
      return (get(e, "lines") ?? []).reduce((n, l) => n + (get(l, "points") ?? []).length, 0);
    };
    const w = points("workspace_tree"), s = points("state_tree");
    if (w > 0 && s > 0) treesWithPoints = { workspace_tree_points: w, state_tree_points: s };
  }
});

const whyNotConnected = () => (closed ? `(the connection closed: ${closed})` : "");

// 1. serverInfo and the channels.
await waitUntil(() => serverInfo, 15, () => `serverInfo ${whyNotConnected()}`);
if (ws.protocol !== SUBPROTOCOL) fail(`the server chose subprotocol '${ws.protocol}', not ${SUBPROTOCOL}`);
const caps = serverInfo.capabilities ?? [];
if (!caps.includes("clientPublish")) fail(`serverInfo capabilities ${JSON.stringify(caps)} lack clientPublish`);
log(`serverInfo: ${serverInfo.name}, capabilities ${JSON.stringify(caps)}, encodings ${JSON.stringify(serverInfo.supportedEncodings)}`);
await waitUntil(() => Object.keys(EXPECTED).every((t) => channels.has(t)), 15,
  () => `advertise of ${Object.keys(EXPECTED).filter((t) => !channels.has(t)).join(", ")} (have: ${[...channels.keys()].join(", ")})`);

for (const [topic, [encoding, schemaName]] of Object.entries(EXPECTED)) {
  const c = channels.get(topic);
  if (c.encoding !== encoding) fail(`${topic}: encoding ${c.encoding}, expected ${encoding}`);
  if (schemaName && c.schemaName !== schemaName) fail(`${topic}: schemaName ${c.schemaName}, expected ${schemaName}`);
  try {
    decoders.set(c.id, channelDecoder(c));
  } catch (e) {
    fail(`${topic}: its schema does not load: ${e.message}`);
  }
}
for (const topic of Object.keys(EXPECTED)) subs.set(client.subscribe(channels.get(topic).id), topic);

// 2. What the robot side publishes without a goal.
const before = ["/map", "/robot_pose", "/scan", "/tf"];
await waitUntil(() => before.every((t) => latest[t]), 30,
  () => `first messages on ${before.filter((t) => !latest[t]).join(", ")} ${whyNotConnected()}`);

const grid = latest["/map"];
const columns = get(grid, "column_count");
const rowStride = get(grid, "row_stride");
const data = get(grid, "data");
const cellSize = get(grid, "cell_size");
if (columns !== args.mapWidth) fail(`/map column_count ${columns}, expected ${args.mapWidth}`);
if (!(rowStride > 0)) fail(`/map row_stride ${rowStride}`);
if (data.length % rowStride !== 0) fail(`/map data length ${data.length} is not a multiple of row_stride ${rowStride}`);
const rows = data.length / rowStride;
if (rows !== args.mapHeight) fail(`/map has ${rows} rows (data ${data.length} / row_stride ${rowStride}), expected ${args.mapHeight}`);
if (Math.abs(get(cellSize, "x") - args.mapResolution) > 1e-6) fail(`/map cell_size.x ${get(cellSize, "x")}, expected ${args.mapResolution}`);
if (Math.abs(get(cellSize, "y") - args.mapResolution) > 1e-6) fail(`/map cell_size.y ${get(cellSize, "y")}, expected ${args.mapResolution}`);
const fields = get(grid, "fields") ?? [];
const occ = fields.find((f) => get(f, "name") === "occupancy");
if (!occ) fail(`/map has no field 'occupancy' (fields ${JSON.stringify(fields)})`);
if (get(occ, "type") !== "INT8") fail(`/map field occupancy has type ${get(occ, "type")}, expected INT8`);
const cellValues = { unknown: 0, free: 0, occupied: 0, other: 0 };
for (const b of data) {
  const v = b > 127 ? b - 256 : b;
  if (v === -1) cellValues.unknown++;
  else if (v === 0) cellValues.free++;
  else if (v === 100) cellValues.occupied++;
  else cellValues.other++;
}
if (cellValues.free === 0 || cellValues.occupied === 0) fail(`/map cells ${JSON.stringify(cellValues)}: expected free and occupied cells`);
if (get(grid, "frame_id") !== "map") fail(`/map frame_id '${get(grid, "frame_id")}', expected map`);

const position = get(get(lastPose, "pose"), "position");
for (const k of ["x", "y", "z"]) {
  if (!Number.isFinite(get(position, k))) fail(`/robot_pose position.${k} is ${get(position, k)}`);
}
if (get(lastPose, "frame_id") !== "map") fail(`/robot_pose frame_id '${get(lastPose, "frame_id")}', expected map`);
const scan = latest["/scan"];
const ranges = get(scan, "ranges") ?? [];
if (ranges.length === 0) fail("/scan has no ranges");
const finiteRanges = ranges.filter(Number.isFinite).length;
if (finiteRanges === 0) fail(`/scan: none of its ${ranges.length} ranges is finite`);
await waitUntil(() => tfEdges.has("map->base_link"), 10, () => `/tf map->base_link (heard ${[...tfEdges].join(", ")})`);
log(`map ${columns}x${rows} @ ${get(cellSize, "x")} cells ${JSON.stringify(cellValues)}; pose (${round(get(position, "x"))}, ${round(get(position, "y"))}); scan ${ranges.length} ranges (${finiteRanges} finite); tf ${[...tfEdges].join(", ")}`);

// 3. A goal through clientPublish.
const start = { x: get(position, "x"), y: get(position, "y") };
const goalChannel = client.advertise({ topic: "/goal_pose", encoding: "json", schemaName: "foxglove.PoseInFrame" });
const yaw = Math.atan2(args.goalY - start.y, args.goalX - start.x);
const statusesBefore = statuses.length;
client.sendMessage(goalChannel, Buffer.from(JSON.stringify(goalJson(args.goalX, args.goalY, yaw))));
const goalSentAt = Date.now();
const ack = await waitUntil(() => {
  const fresh = statuses.slice(statusesBefore);
  const err = fresh.find((s) => s.level === 2);
  if (err) fail(`the goal was answered with an error status: ${err.message}`);
  return fresh.find((s) => s.level === 0 && typeof s.message === "string" && s.message.startsWith("goal sent:"));
}, 10, "an info status starting 'goal sent:'");
log(`ack: ${ack.message}`);

// 4. Follow the robot.
const dist = () => {
  const p = get(get(lastPose, "pose"), "position");
  return Math.hypot(get(p, "x") - args.goalX, get(p, "y") - args.goalY);
};
let lastLog = 0;
await waitUntil(() => {
  if (Date.now() - lastLog > 5000) {
    lastLog = Date.now();
    log(`robot ${round(dist(), 2)} m from the goal; planner ${JSON.stringify(latest["/planner_status"]?.status ?? null)}`);
  }
  if (closed) fail(`the connection closed while following the robot: ${closed}`);
  return dist() < args.radius;
}, args.timeoutS, () => `the robot within ${args.radius} m of (${args.goalX}, ${args.goalY}); it is ${round(dist(), 2)} m away; planner status ${JSON.stringify(latest["/planner_status"])}`);
const reachedS = (Date.now() - goalSentAt) / 1000;

// 5. What the planner published on the way.
await waitUntil(() => treesWithPoints, 10, () => `/trees with points in both workspace_tree and state_tree (${counts["/trees"] ?? 0} /trees messages; last entities: ${JSON.stringify((get(latest["/trees"], "entities") ?? []).map((e) => get(e, "id")))})`);
await waitUntil(() => latest["/planner_status"], 5, "a /planner_status message");

const p = get(get(lastPose, "pose"), "position");
console.log(JSON.stringify({
  ok: true,
  grid: [columns, rows],
  resolution: get(cellSize, "x"),
  cells: cellValues,
  start: [round(start.x), round(start.y)],
  goal: [args.goalX, args.goalY],
  final: [round(get(p, "x")), round(get(p, "y"))],
  reached_s: round(reachedS, 2),
  ack: ack.message,
  trees: treesWithPoints,
  scan_ranges: ranges.length,
  tf: [...tfEdges],
  counts,
  planner_status: latest["/planner_status"],
  server: serverInfo.name,
  errors: statuses.filter((s) => s.level === 2).map((s) => s.message),
}));
ws.close();
await pass();
