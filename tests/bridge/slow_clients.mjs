// Five clients subscribe to every channel; one of them stops reading (its socket is paused right after it
// subscribed) and keeps asking for the whole map, so that its backlog would grow without bound if the bridge
// did not bound it. The four readers must keep their /robot_pose rate and the bridge's memory must stay flat.
//
// node slow_clients.mjs --url ws://127.0.0.1:P --bridge-pid PID [--duration-s 20] [--goal-x X --goal-y Y]
//                       [--stall-map-hz 20] [--max-rss-growth-mib 64] [--require-drop-warning 0]
import fs from "fs";

import { Conn } from "./conn.mjs";
import { NUM, STR, clientMessageData, fail, goalJson, onCleanup, overallTimeout, parseArgs, pass, round, sleep, waitUntil } from "./lib.mjs";

const args = parseArgs({
  url: STR, bridgePid: NUM, durationS: 20, windowS: 5, clients: 5, goalX: NaN, goalY: NaN, stallMapHz: 20,
  maxRssGrowthMib: 64, minRateRatio: 0.8, requireDropWarning: 0, resumeS: 5,
});
overallTimeout(args.durationS + args.resumeS + 60, "slow_clients");

const t0 = Date.now();
const log = (m) => process.stderr.write(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${m}\n`);

function rssKib() {
  let text;
  try {
    text = fs.readFileSync(`/proc/${args.bridgePid}/status`, "utf8");
  } catch {
    return null;
  }
  const m = /^VmRSS:\s+(\d+) kB/m.exec(text);
  return m ? Number(m[1]) : null;
}
if (rssKib() === null) fail(`no VmRSS for the bridge's pid ${args.bridgePid}`);

const conns = [];
onCleanup(() => conns.forEach((c) => c.close()));
for (let i = 0; i < args.clients; i++) conns.push(new Conn(args.url, i === 0 ? "stalled" : `reader${i}`));
await Promise.all(conns.map((c) => c.ready(["/robot_pose", "/map", "/trees"])));
const topics = [...conns[0].channels.keys()];
for (const c of conns) for (const t of topics) c.subscribe(t);
const [stalled, ...readers] = conns;

// The stalled client: the map it subscribed to is on its way; from now on it reads nothing.
await waitUntil(() => stalled.frames.size > 0 || Date.now() - t0 > 3000, 5, "a first frame for the stalled client");
stalled.ws.pause();
const mapChannel = stalled.channels.get("/map").id;
// Its subscription to /map is replaced again and again (a channel takes one subscription per client), and each
// new subscription is answered with the whole latest map.
let mapSubId = [...stalled.subs.entries()].find(([, t]) => t === "/map")[0];
let resubscribes = 0;
const stallTimer = args.stallMapHz > 0 ? setInterval(() => {
  if (!stalled.open) return;
  stalled.sendJson({ op: "unsubscribe", subscriptionIds: [mapSubId] });
  mapSubId = 10000 + ++resubscribes;
  stalled.sendJson({ op: "subscribe", subscriptions: [{ id: mapSubId, channelId: mapChannel }] });
}, 1000 / args.stallMapHz) : null;
onCleanup(() => stallTimer && clearInterval(stallTimer));

// A goal makes the planner grow its trees (the biggest frames after the map).
if (Number.isFinite(args.goalX) && Number.isFinite(args.goalY)) {
  const r = readers[0];
  r.sendJson({ op: "advertise", channels: [{ id: 1, topic: "/goal_pose", encoding: "json", schemaName: "foxglove.PoseInFrame" }] });
  r.sendBinary(clientMessageData(1, Buffer.from(JSON.stringify(goalJson(args.goalX, args.goalY)))));
  log(`goal (${args.goalX}, ${args.goalY}) sent by ${r.name}`);
}

// The run: RSS once a second.
const tStart = Date.now();
const rss = [];
while (Date.now() - tStart < args.durationS * 1000) {
  const v = rssKib();
  if (v === null) fail(`the bridge (pid ${args.bridgePid}) is gone after ${round((Date.now() - tStart) / 1000, 1)} s`);
  rss.push(v);
  if (rss.length % 5 === 1) {
    log(`rss ${round(v / 1024, 1)} MiB; reader1 /robot_pose ${readers[0].frameTimes.get("/robot_pose")?.length ?? 0} frames; /map resubscribes ${resubscribes}`);
  }
  await sleep(1000);
}
const tEnd = Date.now();
rss.push(rssKib());
if (stallTimer) clearInterval(stallTimer);

const inWindow = (times, a, b) => (times ?? []).filter((t) => t >= a && t < b).length;
const w = args.windowS * 1000;
const problems = [];
const perReader = readers.map((r) => {
  const pose = r.frameTimes.get("/robot_pose");
  const trees = r.frameTimes.get("/trees");
  const out = {
    name: r.name,
    open: r.open,
    pose_hz_first: round(inWindow(pose, tStart, tStart + w) / args.windowS, 2),
    pose_hz_last: round(inWindow(pose, tEnd - w, tEnd) / args.windowS, 2),
    trees_hz_first: round(inWindow(trees, tStart, tStart + w) / args.windowS, 2),
    trees_hz_last: round(inWindow(trees, tEnd - w, tEnd) / args.windowS, 2),
    map_frames: r.frameTimes.get("/map")?.length ?? 0,
    warnings: r.statuses.filter((s) => s.level >= 1).map((s) => s.message),
  };
  if (!r.open) problems.push(`${r.name} was disconnected: ${r.closed}`);
  if (!(out.pose_hz_last > 0)) problems.push(`${r.name} got no /robot_pose in the last ${args.windowS} s`);
  else if (out.pose_hz_last < args.minRateRatio * out.pose_hz_first) {
    problems.push(`${r.name}'s /robot_pose rate fell from ${out.pose_hz_first} Hz to ${out.pose_hz_last} Hz`);
  }
  const errors = r.statuses.filter((s) => s.level === 2).map((s) => s.message);
  if (errors.length) problems.push(`${r.name} got error statuses: ${[...new Set(errors)].join(" | ")}`);
  // A reader that keeps up may still lose a frame now and then behind a big one (the trees are ~1 MB); what
  // counts is its pose rate. The drops it was told of are reported.
  out.told_dropped = {};
  for (const m of out.warnings) {
    const inner = /\(([^)]*)\)/.exec(m)?.[1] ?? "";
    for (const [, topic, n] of inner.matchAll(/(\/[\w/]+): (\d+)/g)) out.told_dropped[topic] = (out.told_dropped[topic] ?? 0) + Number(n);
  }
  out.warnings = out.warnings.length;
  out.max_bytes = r.maxBytes;
  return out;
});
const rssMib = rss.filter((v) => v !== null).map((v) => v / 1024);
const growth = Math.max(...rssMib) - rssMib[0];
if (growth > args.maxRssGrowthMib) problems.push(`the bridge's RSS grew ${round(growth, 1)} MiB (${round(rssMib[0], 1)} -> ${round(Math.max(...rssMib), 1)} MiB)`);

// The stalled client reads again: it should hear that frames were dropped for it.
const stalledFramesBefore = [...stalled.frames.values()].reduce((a, b) => a + b, 0);
const stalledOpenAtEnd = stalled.open;
let dropWarning = null;
if (stalled.open) {
  stalled.ws.resume();
  const until = Date.now() + args.resumeS * 1000;
  while (Date.now() < until && !dropWarning && stalled.open) {
    dropWarning = stalled.statuses.find((s) => s.level === 1 && /drop/i.test(s.message ?? "")) ?? null;
    await sleep(50);
  }
}
const stalledFramesAfter = [...stalled.frames.values()].reduce((a, b) => a + b, 0);
const stalledErrors = stalled.statuses.filter((s) => s.level === 2).map((s) => s.message);
if (stalledErrors.length) problems.push(`the stalled client got error statuses: ${[...new Set(stalledErrors)].join(" | ")}`);
if (args.requireDropWarning && !dropWarning) problems.push(`the stalled client got no warning status about dropped frames within ${args.resumeS} s of reading again`);
if (rssKib() === null) problems.push("the bridge is gone at the end of the run");

const summary = {
  ok: problems.length === 0,
  duration_s: round((tEnd - tStart) / 1000, 1),
  rss_mib: { start: round(rssMib[0], 1), max: round(Math.max(...rssMib), 1), end: round(rssMib[rssMib.length - 1], 1), growth: round(growth, 1) },
  readers: perReader,
  stalled: {
    open_at_end: stalledOpenAtEnd,
    closed: stalled.closed,
    map_resubscribes: resubscribes,
    frames_before_resume: stalledFramesBefore,
    frames_after_resume: stalledFramesAfter,
    drop_warning: dropWarning?.message ?? null,
    statuses: stalled.statuses.length,
    first_statuses: stalled.statuses.slice(0, 5).map((s) => `${s.level}: ${s.message}`),
  },
  problems,
};
console.log(JSON.stringify(summary));
conns.forEach((c) => c.close());
if (problems.length) fail(`slow_clients: ${problems.join("; ")}`);
await pass();
