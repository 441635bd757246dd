// Bad input from one client: each case must be answered with an error status (level 2) that names the problem,
// the client must stay connected (a later subscribe still delivers), nothing may be published for a bad goal,
// and a second, well-behaved client connected all along must keep receiving /robot_pose.
//
// node bad_input.mjs --url ws://127.0.0.1:P
import { Conn } from "./conn.mjs";
import { STR, clientMessageData, fail, get, goalJson, onCleanup, overallTimeout, parseArgs, pass, round, sleep, waitUntil } from "./lib.mjs";

const args = parseArgs({ url: STR, replySeconds: 5 });
overallTimeout(240, "bad_input");

const t0 = Date.now();
const log = (m) => process.stderr.write(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${m}\n`);

// The observer: subscribes to /robot_pose and must never notice anything.
let lastPose = null;
const observer = new Conn(args.url, "observer", {
  onFrame: (topic, f) => {
    if (topic === "/robot_pose") lastPose = observer.decoder("/robot_pose").decode(f.payload);
  },
});
onCleanup(() => observer.close());
await observer.ready(["/robot_pose"]);
observer.subscribe("/robot_pose");
await waitUntil(() => lastPose, 20, "the observer's first /robot_pose frame");
const poseAt = () => {
  const p = get(get(lastPose, "pose"), "position");
  return { x: get(p, "x"), y: get(p, "y") };
};
const startPose = poseAt();
const poseTimes = () => observer.frameTimes.get("/robot_pose") ?? [];

let tester = null;
async function connectTester() {
  tester?.close();
  tester = new Conn(args.url, "tester");
  await tester.ready(["/robot_pose"]);
  return tester;
}
onCleanup(() => tester?.close());
await connectTester();

// Client channels the goal cases publish on.
let nextClientChannel = 1;
function advertise(encoding, schemaName = "foxglove.PoseInFrame", topic = "/goal_pose") {
  const id = nextClientChannel++;
  tester.sendJson({ op: "advertise", channels: [{ id, topic, encoding, schemaName }] });
  return id;
}
const poseType = () => tester.decoder("/robot_pose"); // the server's own foxglove.PoseInFrame, to encode goals with
function protobufGoal(x, y, yaw = 0) {
  const g = goalJson(x, y, yaw);
  return poseType().encode({ timestamp: { seconds: 0, nanos: 0 }, frameId: "map", pose: g.pose });
}
function jsonGoalText(obj) {
  return Buffer.from(typeof obj === "string" ? obj : JSON.stringify(obj));
}

const cases = [
  {
    name: "malformed_json",
    send: () => tester.sendJson('{"op": "subscribe", "subscriptions": [{"id": 5, '),
    expect: /json|pars|malformed|syntax/i,
  },
  {
    name: "unknown_op",
    send: () => tester.sendJson({ op: "frobnicate", x: 1 }),
    expect: /frobnicate|unknown op|unsupported op|unknown.*\bop\b/i,
  },
  {
    name: "subscribe_unknown_channel",
    send: () => tester.sendJson({ op: "subscribe", subscriptions: [{ id: 900, channelId: 987654 }] }),
    expect: /987654|unknown channel|no (such )?channel/i,
  },
  {
    name: "truncated_binary",
    send: () => tester.sendBinary(Buffer.from([1, 1, 0])),
    expect: /truncat|short|too small|incomplete|\b3 bytes?|fewer than|less than/i,
  },
  {
    name: "oversize_binary",
    send: () => {
      const ch = advertise("json");
      const b = Buffer.alloc(100 * 1024, 0x20);
      b[0] = 1;
      b.writeUInt32LE(ch, 1);
      tester.sendBinary(b);
    },
    expect: /64 ?KiB|65536|too (large|big|long)|over .*limit|exceed|size/i,
  },
  {
    name: "unadvertised_channel",
    send: () => tester.sendBinary(clientMessageData(4242, jsonGoalText(goalJson(3, 3)))),
    expect: /4242|not advertised|never advertised|unknown (client )?channel|unadvertised/i,
  },
  {
    name: "goal_nan_protobuf",
    goal: true,
    send: () => tester.sendBinary(clientMessageData(advertise("protobuf"), protobufGoal(NaN, 3))),
    expect: /nan|finite/i,
    field: /position|\bx\b/i,
  },
  {
    name: "goal_inf_protobuf",
    goal: true,
    send: () => tester.sendBinary(clientMessageData(advertise("protobuf"), protobufGoal(3, Infinity))),
    expect: /inf|finite/i,
    field: /position|\by\b/i,
  },
  {
    name: "goal_nan_json_string",
    goal: true,
    send: () => {
      const g = goalJson(3, 3);
      g.pose.position.x = "NaN";
      tester.sendBinary(clientMessageData(advertise("json"), jsonGoalText(g)));
    },
    expect: /nan|finite|number|position|\bx\b/i,
  },
  {
    name: "goal_null_json",
    goal: true,
    send: () => {
      const g = goalJson(3, 3);
      g.pose.position.x = null;
      tester.sendBinary(clientMessageData(advertise("json"), jsonGoalText(g)));
    },
    expect: /null|finite|number|missing|position|\bx\b/i,
  },
  {
    name: "goal_malformed_json",
    goal: true,
    send: () => tester.sendBinary(clientMessageData(advertise("json"), jsonGoalText('{"pose": {"position": '))),
    expect: /json|pars|malformed|syntax/i,
  },
  {
    name: "goal_zero_quaternion",
    goal: true,
    send: () => {
      const g = goalJson(3, 3);
      g.pose.orientation = { x: 0, y: 0, z: 0, w: 0 };
      tester.sendBinary(clientMessageData(advertise("json"), jsonGoalText(g)));
    },
    expect: /quaternion|orientation|unit|norm/i,
  },
  {
    name: "goal_outside_map",
    goal: true,
    send: () => tester.sendBinary(clientMessageData(advertise("json"), jsonGoalText(goalJson(1e6, 3)))),
    expect: /outside|bounds|not (in|on) the map|off the map/i,
  },
];

const results = [];
for (const c of cases) {
  if (!tester.open) {
    log(`tester was disconnected (${tester.closed}); reconnecting for ${c.name}`);
    await connectTester();
    nextClientChannel = 1;
  }
  const mark = tester.statuses.length;
  const obsBefore = poseTimes().length;
  const started = Date.now();
  c.send();
  const deadline = Date.now() + args.replySeconds * 1000;
  let match = null;
  while (Date.now() < deadline && tester.open) {
    match = tester.statuses.slice(mark).find((s) => s.level === 2 && c.expect.test(s.message ?? ""));
    if (match) break;
    await sleep(20);
  }
  await sleep(150); // any further status of this case arrives before the next case starts
  const fresh = tester.statuses.slice(mark);
  const problems = [];
  if (!match) {
    const errs = fresh.filter((s) => s.level === 2).map((s) => s.message);
    problems.push(errs.length
      ? `error status(es) ${JSON.stringify(errs)} do not match ${c.expect}`
      : `no error status within ${args.replySeconds} s${tester.open ? "" : ` (the connection closed: ${tester.closed})`}; statuses seen: ${JSON.stringify(fresh)}`);
  } else if (c.field && !c.field.test(match.message)) {
    problems.push(`error status '${match.message}' does not name the field (${c.field})`);
  }
  if (c.goal) {
    const sent = fresh.find((s) => s.level === 0 && /^goal sent:/.test(s.message ?? ""));
    if (sent) problems.push(`the bad goal was published: '${sent.message}'`);
  }
  const stillOpen = tester.open;
  const subscribeOk = stillOpen && (await tester.subscribeWorks("/robot_pose"));
  if (!stillOpen) problems.push(`the client was disconnected: ${tester.closed}`);
  else if (!subscribeOk) problems.push("a later subscribe to /robot_pose delivered no frame within 5 s");
  const obsFrames = poseTimes().length - obsBefore;
  if (obsFrames === 0) problems.push("the observer got no /robot_pose frame during the case");
  if (!observer.open) problems.push(`the observer was disconnected: ${observer.closed}`);
  const r = {
    name: c.name,
    ok: problems.length === 0,
    status: match?.message ?? (fresh.filter((s) => s.level === 2).map((s) => s.message).join(" | ") || null),
    reply_ms: match ? match.at - started : null,
    observer_frames: obsFrames,
  };
  if (problems.length) r.problems = problems;
  results.push(r);
  log(`${r.ok ? "PASS" : "FAIL"} ${c.name}: ${r.status ?? "(no status)"}${problems.length ? ` -- ${problems.join("; ")}` : ""}`);
  if (!observer.open) break;
}

// The observer never noticed: its frames kept coming and it got no error status.
const times = poseTimes();
let maxGap = 0;
for (let i = 1; i < times.length; i++) maxGap = Math.max(maxGap, times[i] - times[i - 1]);
const observerErrors = observer.statuses.filter((s) => s.level === 2).map((s) => s.message);
const endPose = poseAt();
const moved = Math.hypot(endPose.x - startPose.x, endPose.y - startPose.y);
const overall = [];
if (maxGap > 2000) overall.push(`the observer's /robot_pose frames stopped for ${maxGap} ms`);
if (observerErrors.length) overall.push(`the observer got error statuses: ${JSON.stringify(observerErrors)}`);
if (moved > 0.2) overall.push(`the robot moved ${round(moved, 2)} m although every goal was bad`);

const passed = results.filter((r) => r.ok).map((r) => r.name);
const failed = results.filter((r) => !r.ok).map((r) => r.name);
console.log(JSON.stringify({
  ok: failed.length === 0 && overall.length === 0 && results.length === cases.length,
  passed,
  failed,
  observer: { frames: times.length, max_gap_ms: maxGap, errors: observerErrors.length },
  robot_moved_m: round(moved, 3),
  problems: overall,
  cases: results,
}));
observer.close();
tester.close();
if (failed.length || overall.length || results.length !== cases.length) {
  fail(`bad_input: ${failed.length} of ${cases.length} cases failed (${failed.join(", ")})${overall.length ? "; " + overall.join("; ") : ""}`);
}
await pass();
