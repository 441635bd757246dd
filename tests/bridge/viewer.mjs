// The bridge's built-in viewer in headless Chromium (Debian's /usr/bin/chromium, driven by playwright-core):
// the page connects, draws the map and the robot (checked on the canvas's own pixels), fits a phone screen, and
// a click on the map sends a goal that the robot then reaches.
//
// node viewer.mjs --url http://127.0.0.1:P/ --screenshot OUT.png --goal-x X --goal-y Y
//                 [--chromium /usr/bin/chromium] [--timeout-s 120]
import { chromium } from "playwright-core";

import { NUM, STR, fail, onCleanup, overallTimeout, parseArgs, pass, round, sleep } from "./lib.mjs";

const args = parseArgs({
  url: STR, screenshot: STR, goalX: NUM, goalY: NUM, chromium: "/usr/bin/chromium", timeoutS: 120, radius: 0.5,
});
overallTimeout(args.timeoutS + 120, "viewer");

const t0 = Date.now();
const log = (m) => process.stderr.write(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${m}\n`);
const sibling = (suffix) => args.screenshot.replace(/(\.png)?$/i, `${suffix}.png`);

const browser = await chromium.launch({
  executablePath: args.chromium,
  args: ["--no-sandbox", "--headless=new"],
  timeout: 60000,
});
onCleanup(() => browser.close());
log(`chromium ${browser.version()}`);

const pageErrors = [];
const consoleErrors = [];
async function openPage(name, contextOptions) {
  const context = await browser.newContext(contextOptions);
  const page = await context.newPage();
  page.on("pageerror", (e) => pageErrors.push(`${name}: ${e.message}`));
  page.on("console", (m) => {
    if (m.type() === "error") consoleErrors.push(`${name}: ${m.text()}`);
  });
  const resp = await page.goto(args.url, { waitUntil: "load", timeout: 30000 });
  if (!resp || !resp.ok()) fail(`${name}: GET ${args.url} answered ${resp ? resp.status() : "nothing"}`);
  return page;
}

/** Waits in the page until the viewer has its map and the robot, with a readable reason on timeout. */
async function waitForData(page, name, seconds = 45) {
  try {
    await page.waitForFunction(() => {
      const v = window.dtrrtViewer;
      return v && v.state.connected && v.state.map && v.state.map.width > 0 && v.state.robot;
    }, null, { timeout: seconds * 1000, polling: 100 });
  } catch {
    const s = await page.evaluate(() => {
      const v = window.dtrrtViewer;
      if (!v) return "window.dtrrtViewer is not defined";
      const { connected, map, robot, counts, errors, lastStatus } = v.state;
      return JSON.stringify({ connected, map, robot, counts, errors, lastStatus });
    });
    fail(`${name}: no map and robot in the viewer within ${seconds} s: ${s}; page errors: ${JSON.stringify(pageErrors)}`);
  }
  await page.waitForTimeout(500); // a drawn frame after the data came
}

// Reads the canvas's pixels in the page (no PNG decoding here): counts of map-black and free-white pixels,
// the colour at the robot and the usual colour of the map around the robot.
async function canvasFacts(page) {
  return page.evaluate(() => {
    const v = window.dtrrtViewer;
    const canvas = document.getElementById("map-canvas");
    if (!canvas) return { error: "no #map-canvas" };
    const rect = canvas.getBoundingClientRect();
    const copy = document.createElement("canvas");
    copy.width = canvas.width;
    copy.height = canvas.height;
    const cx = copy.getContext("2d");
    cx.drawImage(canvas, 0, 0);
    const img = cx.getImageData(0, 0, copy.width, copy.height).data;
    const kx = canvas.width / rect.width;
    const ky = canvas.height / rect.height;
    const at = (px, py) => {
      const X = Math.round(px * kx), Y = Math.round(py * ky);
      if (X < 0 || Y < 0 || X >= copy.width || Y >= copy.height) return null;
      const i = (Y * copy.width + X) * 4;
      return [img[i], img[i + 1], img[i + 2]];
    };
    const grey = (r, g, b) => Math.max(r, g, b) - Math.min(r, g, b) < 12;
    let black = 0, white = 0;
    for (let i = 0; i < img.length; i += 4) {
      const r = img[i], g = img[i + 1], b = img[i + 2];
      if (!grey(r, g, b)) continue;
      if (r < 40) black++;
      else if (r > 245) white++;
    }
    const xy = (p) => (Array.isArray(p) ? p : [p.x ?? p[0], p.y ?? p[1]]);
    const r = v.state.robot;
    const [rx, ry] = xy(v.worldToCanvas(r.x, r.y));
    const [ax, ay] = xy(v.worldToCanvas(r.x + 1, r.y));
    const pxPerM = Math.hypot(ax - rx, ay - ry);
    // The map's colour near the robot: the most common colour on rings 0.45..0.8 m around it.
    const hist = new Map();
    for (let rad = 0.45; rad <= 0.8; rad += 0.05) {
      for (let k = 0; k < 72; k++) {
        const a = (k * Math.PI) / 36;
        const c = at(rx + Math.cos(a) * rad * pxPerM, ry + Math.sin(a) * rad * pxPerM);
        if (c) hist.set(c.join(","), (hist.get(c.join(",")) ?? 0) + 1);
      }
    }
    const mapColour = [...hist.entries()].sort((a, b) => b[1] - a[1])[0]?.[0].split(",").map(Number) ?? null;
    // The robot: pixels within 0.1 m of its centre that differ from that colour.
    const disc = Math.max(0.1 * pxPerM, 2);
    let inDisc = 0, differ = 0;
    const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    for (let dy = -disc; dy <= disc; dy += 0.5) {
      for (let dx = -disc; dx <= disc; dx += 0.5) {
        if (dx * dx + dy * dy > disc * disc) continue;
        const c = at(rx + dx, ry + dy);
        if (!c) continue;
        inDisc++;
        if (mapColour && dist(c, mapColour) > 60) differ++;
      }
    }
    return {
      canvas: { css: [rect.width, rect.height], backing: [canvas.width, canvas.height] },
      pixels: copy.width * copy.height,
      black,
      white,
      robot: { world: [r.x, r.y], canvas: [rx, ry], px_per_m: pxPerM, colour: at(rx, ry) },
      map_colour_near_robot: mapColour,
      robot_disc: { pixels: inDisc, differ },
    };
  });
}

function checkPixels(name, f) {
  if (f.error) fail(`${name}: ${f.error}`);
  const min = Math.max(50, f.pixels * 0.001);
  if (f.black < min) fail(`${name}: only ${f.black} map-black pixels on the canvas (want >= ${min}): ${JSON.stringify(f)}`);
  if (f.white < min) fail(`${name}: only ${f.white} free-white pixels on the canvas (want >= ${min}): ${JSON.stringify(f)}`);
  if (!f.map_colour_near_robot) fail(`${name}: the robot is not on the canvas: ${JSON.stringify(f.robot)}`);
  if (f.robot_disc.pixels === 0 || f.robot_disc.differ < 0.5 * f.robot_disc.pixels) {
    fail(`${name}: at the robot (${f.robot.canvas.map((v) => round(v, 1))} px) the canvas looks like the map around it: ${JSON.stringify(f)}`);
  }
}

// 1. The desktop view.
const page = await openPage("800x600", { viewport: { width: 800, height: 600 } });
await waitForData(page, "800x600");
await page.screenshot({ path: args.screenshot });
const desktop = await canvasFacts(page);
checkPixels("800x600", desktop);
const mapState = await page.evaluate(() => window.dtrrtViewer.state.map);
log(`800x600: map ${mapState.width}x${mapState.height}; ${desktop.black} black, ${desktop.white} white px; robot colour ${desktop.robot.colour} vs map ${desktop.map_colour_near_robot}`);

// 2. A phone: the whole canvas on screen, no sideways scrolling, the map drawn and inside the canvas.
const phone = await openPage("375x667", { viewport: { width: 375, height: 667 }, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
await waitForData(phone, "375x667");
const layout = await phone.evaluate(() => {
  const c = document.getElementById("map-canvas").getBoundingClientRect();
  const v = window.dtrrtViewer;
  const m = v.state.map;
  const o = m.origin ?? { x: 0, y: 0 };
  const ox = Array.isArray(o) ? o[0] : o.x, oy = Array.isArray(o) ? o[1] : o.y;
  const xy = (p) => (Array.isArray(p) ? p : [p.x ?? p[0], p.y ?? p[1]]);
  const corners = [[ox, oy], [ox + m.width * m.resolution, oy + m.height * m.resolution]].map(([x, y]) => xy(v.worldToCanvas(x, y)));
  return {
    canvas: [c.left, c.top, c.right, c.bottom],
    viewport: [window.innerWidth, window.innerHeight],
    scrollWidth: document.documentElement.scrollWidth,
    clientWidth: document.documentElement.clientWidth,
    mapCorners: corners,
  };
});
{
  const [l, t, r, b] = layout.canvas;
  const [vw, vh] = layout.viewport;
  const e = 0.5;
  if (!(r - l > 0 && b - t > 0)) fail(`375x667: the canvas has no area: ${JSON.stringify(layout)}`);
  if (l < -e || t < -e || r > vw + e || b > vh + e) fail(`375x667: the canvas is not fully visible: ${JSON.stringify(layout)}`);
  if (layout.scrollWidth > layout.clientWidth) fail(`375x667: the page scrolls sideways (scrollWidth ${layout.scrollWidth} > ${layout.clientWidth})`);
  for (const [x, y] of layout.mapCorners) {
    if (x < -1 || y < -1 || x > r - l + 1 || y > b - t + 1) fail(`375x667: the map does not fit the canvas: ${JSON.stringify(layout)}`);
  }
}
await phone.screenshot({ path: sibling("-phone") });
const phoneFacts = await canvasFacts(phone);
checkPixels("375x667", phoneFacts);
log(`375x667: canvas ${layout.canvas.map((v) => round(v, 1))} in ${layout.viewport}; ${phoneFacts.black} black, ${phoneFacts.white} white px`);
await phone.context().close();

// 3. A click on the goal; the robot goes there.
const target = await page.evaluate(([gx, gy]) => {
  const p = window.dtrrtViewer.worldToCanvas(gx, gy);
  const r = document.getElementById("map-canvas").getBoundingClientRect();
  const [px, py] = Array.isArray(p) ? p : [p.x ?? p[0], p.y ?? p[1]];
  return { x: r.left + px, y: r.top + py, px, py };
}, [args.goalX, args.goalY]);
const statusBefore = await page.evaluate(() => window.dtrrtViewer.state.lastStatus);
await page.mouse.click(target.x, target.y);
const clickedAt = Date.now();
let lastGoal = null;
for (let i = 0; i < 50 && !lastGoal; i++) {
  lastGoal = await page.evaluate(() => window.dtrrtViewer.state.lastGoal);
  if (!lastGoal) await sleep(100);
}
if (!lastGoal) fail(`a click at (${round(target.x, 1)}, ${round(target.y, 1)}) px set no goal in the viewer`);
const goalError = Math.hypot(lastGoal.x - args.goalX, lastGoal.y - args.goalY);
if (goalError > 0.1) fail(`the click meant (${round(lastGoal.x, 2)}, ${round(lastGoal.y, 2)}), ${round(goalError, 2)} m from the goal (${args.goalX}, ${args.goalY})`);
log(`clicked at (${round(target.x, 1)}, ${round(target.y, 1)}) px: goal (${round(lastGoal.x, 3)}, ${round(lastGoal.y, 3)})`);

let ack = null;
let startDistance = null;
let midrun = null;
let lastReport = 0;
let robot = null;
for (;;) {
  const s = await page.evaluate(() => {
    const { robot, lastStatus, planner, connected } = window.dtrrtViewer.state;
    return { robot, lastStatus, planner, connected };
  });
  robot = s.robot;
  if (s.lastStatus && s.lastStatus !== statusBefore && s.lastStatus.at !== statusBefore?.at) {
    if (s.lastStatus.level === 2) fail(`the viewer shows an error after the click: ${s.lastStatus.message}`);
    if (/^goal sent:/.test(s.lastStatus.message)) ack ??= s.lastStatus.message;
  }
  const d = Math.hypot(robot.x - args.goalX, robot.y - args.goalY);
  startDistance ??= d;
  if (!midrun && d < 0.6 * startDistance) {  // on the way, trees and trajectory drawn: the picture for docs/
    midrun = sibling("-midrun");
    await page.screenshot({ path: midrun });
  }
  if (d < args.radius) break;
  if (Date.now() - clickedAt > args.timeoutS * 1000) {
    await page.screenshot({ path: sibling("-timeout") });
    fail(`the robot is still ${round(d, 2)} m from the goal ${args.timeoutS} s after the click; planner ${JSON.stringify(s.planner)}; last status ${JSON.stringify(s.lastStatus)}`);
  }
  if (Date.now() - lastReport > 5000) {
    lastReport = Date.now();
    log(`robot (${round(robot.x, 2)}, ${round(robot.y, 2)}), ${round(d, 2)} m to go; connected ${s.connected}`);
  }
  await sleep(200);
}
const reachedS = (Date.now() - clickedAt) / 1000;
await page.waitForTimeout(300);
await page.screenshot({ path: sibling("-arrived") });
const final = await page.evaluate(() => {
  const { counts, errors, planner, lastStatus } = window.dtrrtViewer.state;
  return { counts, errors, planner, lastStatus };
});
if (!ack) fail(`the viewer never showed a 'goal sent:' status (last: ${JSON.stringify(final.lastStatus)})`);
const decodeErrors = Object.entries(final.errors ?? {}).filter(([, n]) => n > 0);
if (decodeErrors.length) fail(`the viewer could not decode: ${JSON.stringify(Object.fromEntries(decodeErrors))}`);
if (pageErrors.length) fail(`uncaught errors in the page: ${JSON.stringify(pageErrors)}`);

console.log(JSON.stringify({
  ok: true,
  chromium: browser.version(),
  map: [mapState.width, mapState.height, mapState.resolution],
  desktop: { black: desktop.black, white: desktop.white, robot_colour: desktop.robot.colour, map_colour: desktop.map_colour_near_robot, canvas: desktop.canvas },
  phone: { canvas: layout.canvas.map((v) => round(v, 1)), viewport: layout.viewport, black: phoneFacts.black, white: phoneFacts.white },
  goal: [round(lastGoal.x, 3), round(lastGoal.y, 3)],
  ack,
  reached_s: round(reachedS, 2),
  final_robot: [round(robot.x, 3), round(robot.y, 3)],
  counts: final.counts,
  console_errors: consoleErrors,
  screenshots: [args.screenshot, sibling("-phone"), midrun, sibling("-arrived")].filter(Boolean),
}));
await pass();
