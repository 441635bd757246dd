#!/usr/bin/env node
// Bridge benchmark: DDS sample -> WebSocket frame latency (p50/p99) for the pose and the trees with 1 and 5
// clients, the same samples' latency to a plain DDS subscriber (the baseline, in the same run), and the
// bridge's CPU and memory with the trees at 10 Hz.
//
//   node bench/bridge/bridge_bench.mjs [--bin-dir build/bin] [--dds fastdds] [--domain 117] [--seconds 15]
//                                      [--tree-nodes 3000]
// Needs the test suite's npm packages (npm ci in tests/bridge). Prints a table and one JSON line.
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import net from "node:net";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "../../tests/bridge/package.json"));
const WebSocket = require("ws");

const args = { binDir: path.join(here, "../../build/bin"), dds: "fastdds", domain: 117, seconds: 15, treeNodes: 3000, bridgeTreesHz: 10 };
for (let i = 2; i < process.argv.length; i += 2) {
  const key = process.argv[i].slice(2).replace(/-([a-z])/g, (_, c) => c.toUpperCase());
  if (!(key in args)) throw new Error(`unknown option ${process.argv[i]}`);
  args[key] = typeof args[key] === "number" ? Number(process.argv[i + 1]) : process.argv[i + 1];
}

const children = [];
function start(exe, argv) {
  const child = spawn(path.join(args.binDir, exe), argv, { detached: true, stdio: ["ignore", "pipe", "pipe"] });
  child.output = "";
  child.stdout.on("data", (d) => (child.output += d));
  child.stderr.on("data", (d) => (child.output += d));
  children.push(child);
  return child;
}
function stopAll() {
  for (const c of children.splice(0)) {
    try {
      process.kill(-c.pid, "SIGINT");
    } catch {}
  }
}
process.on("exit", stopAll);
process.on("SIGINT", () => process.exit(130));

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function waitFor(child, re, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    const m = child.output.match(re);
    if (m) return m;
    if (child.exitCode !== null) break;
    await sleep(50);
  }
  throw new Error(`no ${re} from ${child.spawnargs[0]}:\n${child.output}`);
}
function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer().listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}
const wallNs = () => BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
function percentile(v, q) {
  if (!v.length) return NaN;
  const s = [...v].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * s.length))];
}
// utime + stime in seconds, and the resident set, of a process.
function usage(pid) {
  const stat = readFileSync(`/proc/${pid}/stat`, "utf8");
  const fields = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
  const cpu = (Number(fields[11]) + Number(fields[12])) / 100;  // CLK_TCK is 100 on Linux
  const rss = Number(readFileSync(`/proc/${pid}/status`, "utf8").match(/VmRSS:\s+(\d+)/)[1]) / 1024;
  return { cpu, rssMiB: rss };
}

function client(port, topics, record) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`ws://127.0.0.1:${port}/`, ["foxglove.websocket.v1"]);
    ws.binaryType = "nodebuffer";
    const subs = new Map();
    ws.on("error", reject);
    ws.on("message", (data, isBinary) => {
      if (isBinary) {
        const topic = subs.get(data.readUInt32LE(1));
        const ms = Number(wallNs() - data.readBigUInt64LE(5)) / 1e6;
        if (topic) record(topic, ms, data.length);
        return;
      }
      const msg = JSON.parse(data.toString());
      if (msg.op !== "advertise") return;
      const subscriptions = msg.channels.filter((c) => topics.includes(c.topic)).map((c) => ({ id: c.id, channelId: c.id }));
      for (const c of msg.channels) subs.set(c.id, c.topic);
      ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
      resolve(ws);
    });
  });
}

async function run(clients) {
  const port = await freePort();
  const transport = ["--dds", args.dds, "--domain", String(args.domain), "--namespace", "bench"];
  const bridge = start("bridge", ["--port", String(port), "--trees-rate-hz", String(args.bridgeTreesHz), ...transport]);
  await waitFor(bridge, /bridge ready/, 20000);
  const listener = start("bridge_bench_feed", ["listen", ...transport]);
  await waitFor(listener, /listener ready/, 20000);
  const samples = { "/robot_pose": [], "/trees": [] };
  let bytes = 0;
  let measuring = false;
  const sockets = [];
  for (let i = 0; i < clients; i++) {
    sockets.push(await client(port, ["/robot_pose", "/trees"], (topic, ms, n) => {
      if (!measuring) return;
      samples[topic].push(ms);
      bytes += n;
    }));
  }
  const feed = start("bridge_bench_feed", ["feed", "--pose-hz", "50", "--trees-hz", "10", "--tree-nodes",
    String(args.treeNodes), ...transport]);
  await waitFor(feed, /feed ready/, 20000);
  await sleep(3000);  // discovery, the first map, warm caches
  const before = usage(bridge.pid);
  measuring = true;
  await sleep(args.seconds * 1000);
  measuring = false;
  const after = usage(bridge.pid);
  for (const ws of sockets) ws.close();
  process.kill(-listener.pid, "SIGINT");
  const baseline = JSON.parse((await waitFor(listener, /\{"listener".*\}/, 10000))[0]).listener;
  stopAll();
  await sleep(500);
  const row = (topic, key) => ({
    n: samples[topic].length,
    p50_ms: percentile(samples[topic], 0.5),
    p99_ms: percentile(samples[topic], 0.99),
    dds_p50_ms: baseline[`${key}_p50_ms`],
    dds_p99_ms: baseline[`${key}_p99_ms`],
  });
  return {
    clients,
    pose: row("/robot_pose", "pose"),
    trees: row("/trees", "trees"),
    cpu_percent: (100 * (after.cpu - before.cpu)) / args.seconds,
    rss_mib: after.rssMiB,
    mib_per_s: bytes / 2 ** 20 / args.seconds,
  };
}

const results = [];
for (const clients of [1, 5]) results.push(await run(clients));
const f = (x) => (Number.isFinite(x) ? x.toFixed(2) : "-");
console.log(`bridge benchmark: ${args.dds}, pose 50 Hz, trees 10 Hz of ${args.treeNodes} nodes, ${args.seconds} s per row`);
console.log("clients | topic       | n     | p50 ms | p99 ms | DDS p50 | DDS p99 | p50 / DDS | bridge CPU % | RSS MiB | MiB/s out");
for (const r of results) {
  for (const [name, t] of [["/robot_pose", r.pose], ["/trees", r.trees]]) {
    console.log(`${String(r.clients).padEnd(7)} | ${name.padEnd(11)} | ${String(t.n).padEnd(5)} | ${f(t.p50_ms).padStart(6)} | ` +
      `${f(t.p99_ms).padStart(6)} | ${f(t.dds_p50_ms).padStart(7)} | ${f(t.dds_p99_ms).padStart(7)} | ` +
      `${f(t.p50_ms / t.dds_p50_ms).padStart(9)} | ${f(r.cpu_percent).padStart(12)} | ${f(r.rss_mib).padStart(7)} | ${f(r.mib_per_s)}`);
  }
}
console.log(JSON.stringify({ bridge_bench: results }));
process.exit(0);
