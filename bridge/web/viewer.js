// The bridge's built-in viewer: a Foxglove WebSocket client (foxglove.websocket.v1) that draws the map, the
// planner's trees, plan and trajectory, the robot and its laser scan on a canvas, shows the planner's and the
// simulator's status, and sends a goal on /goal_pose when the map is tapped (drag to set the heading).
//
// Plain script, no build step: the bridge serves this file as it is. Needs protobuf.js loaded first.
// For tests: window.dtrrtViewer = { state, worldToCanvas, canvasToWorld, sendGoal, redraw }.
(function () {
  "use strict";

  const Proto = window.DtrrtProto;

  // ---------------------------------------------------------------------------------------------------------------
  // Settings

  const SUBPROTOCOL = "foxglove.websocket.v1";
  const RECONNECT_MS = 2000;
  const TOPICS = [
    "/map",
    "/tf",
    "/robot_pose",
    "/trajectory",
    "/plan",
    "/trees",
    "/scan",
    "/planner_status",
    "/sim_status",
    "/controller_status",
  ];
  // The one channel this client publishes on; advertised once per connection, before the first goal.
  const GOAL_CHANNEL = { id: 1, topic: "/goal_pose", encoding: "json", schemaName: "foxglove.PoseInFrame" };
  const MESSAGE_DATA = 1; // opcode of messageData, both directions
  const MESSAGE_DATA_HEADER = 13; // opcode, u32 subscription id, u64 receive time

  const ROBOT_RADIUS_M = 0.2;
  const CLICK_SLOP_PX = 10; // a release closer than this to the press is a plain click: heading from the robot
  const STATUS_SHOW_MS = 6000;
  const FIT_MARGIN_PX = 8;
  const DEFAULT_VIEW = { minX: -1, minY: -1, maxX: 11, maxY: 11 }; // until a map arrives

  const COLORS = {
    background: "#d6d6d6",
    unknown: [150, 150, 150],
    workspaceTree: "rgba(30, 150, 60, 0.75)",
    stateTree: "rgba(30, 90, 220, 0.75)",
    otherEntity: "rgba(120, 120, 120, 0.8)",
    plan: "#8e24aa",
    trajectory: "#ff8c00",
    scan: "#e53935",
    robotFill: "#00bcd4",
    robotEdge: "#004d57",
    goal: "#d81b60",
    refusedGoal: "rgba(90, 90, 90, 0.6)",
  };
  const ENTITY_COLORS = { workspace_tree: COLORS.workspaceTree, state_tree: COLORS.stateTree };

  // dtrrt_msgs constants, for a status sent as a number rather than a name.
  const PLANNER_STATUS_NAMES = [
    "IDLE",
    "PLANNING",
    "PATH_FOUND",
    "PARTIAL",
    "GOAL_REACHED",
    "NO_PATH",
    "INVALID_GOAL",
    "INVALID_START",
    "NO_MAP",
    "ERROR",
  ];
  const SIM_MODE_NAMES = ["IDLE", "TRACKING", "BRAKING", "STOPPED"];

  // ---------------------------------------------------------------------------------------------------------------
  // State: plain data, exposed for tests. Poses are planar {x, y, theta} in the map frame unless said otherwise.

  const state = {
    url: serverUrl(),
    connected: false,
    connection: "connecting", // connecting | connected | disconnected
    serverName: "",
    capabilities: [],
    map: null, // {width, height, resolution, cellHeight, origin: {x, y, theta}, frameId, updates}
    robot: null, // {x, y, theta, source}
    lastGoal: null, // {x, y, theta, stamp: {sec, nsec}, accepted: null until the bridge answers, then bool}
    counts: {}, // messages received per topic
    errors: {}, // decode errors per topic
    planner: null, // the last /planner_status object
    sim: null, // the last /sim_status object (the simulator's truth)
    controller: null, // the last /controller_status object
    tf: {}, // child frame -> {parent, x, y, theta}
    plan: null, // {frameId, poses: [{x, y, theta}]}
    trajectory: null, // same
    trees: {}, // SceneUpdate entity id -> {frameId, lines: [{type, width, scaleInvariant, color, pose, xy}]}
    scan: null, // {frameId, mount: {x, y, theta}, startAngle, endAngle, ranges}
    lastStatus: null, // the last server status {level, message, at}
  };

  // Connection internals, reset with every new socket.
  let ws = null;
  let channels = new Map(); // server channel id -> channel
  let subscriptionTopic = new Map(); // subscription id -> topic
  let subscribedChannels = new Map(); // channel id -> subscription id
  let nextSubscriptionId = 1;
  let goalAdvertised = false;

  // ---------------------------------------------------------------------------------------------------------------
  // Connection

  function serverUrl() {
    const fromQuery = new URLSearchParams(location.search).get("ws");
    if (fromQuery) return fromQuery;
    const scheme = location.protocol === "https:" ? "wss://" : "ws://";
    return scheme + (location.host || "127.0.0.1:8765") + "/"; // a page opened from a file: the default port
  }

  function connect() {
    resetConnection();
    setConnection("connecting");
    let socket;
    try {
      socket = new WebSocket(state.url, [SUBPROTOCOL]);
    } catch (err) {
      showStatus(2, "bad WebSocket URL " + state.url + ": " + err.message);
      scheduleReconnect();
      return;
    }
    socket.binaryType = "arraybuffer";
    socket.onopen = () => setConnection("connected");
    socket.onmessage = (event) => {
      if (typeof event.data === "string") onServerText(event.data);
      else onServerBinary(event.data);
    };
    socket.onclose = () => {
      if (ws !== socket) return;
      ws = null;
      setConnection("disconnected");
      scheduleReconnect();
    };
    ws = socket;
  }

  function scheduleReconnect() {
    setTimeout(connect, RECONNECT_MS);
  }

  // Channel and subscription ids belong to one connection; what was drawn stays until new data replaces it.
  function resetConnection() {
    channels = new Map();
    subscriptionTopic = new Map();
    subscribedChannels = new Map();
    nextSubscriptionId = 1;
    goalAdvertised = false;
  }

  function setConnection(value) {
    state.connection = value;
    state.connected = value === "connected";
    renderConnection();
    requestDraw();
  }

  function sendJson(obj) {
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(obj));
  }

  // ---------------------------------------------------------------------------------------------------------------
  // Server messages

  function onServerText(text) {
    let msg;
    try {
      msg = JSON.parse(text);
    } catch (err) {
      console.warn("viewer: server sent text that is not JSON", text);
      return;
    }
    switch (msg.op) {
      case "serverInfo":
        state.serverName = msg.name || "";
        state.capabilities = Array.isArray(msg.capabilities) ? msg.capabilities : [];
        renderConnection();
        break;
      case "advertise":
        for (const ch of msg.channels || []) channels.set(ch.id, ch);
        subscribeToWanted();
        break;
      case "unadvertise":
        for (const id of msg.channelIds || []) forgetChannel(id);
        break;
      case "status":
        showStatus(msg.level, msg.message);
        noteGoalAnswer(msg.level, String(msg.message || ""));
        break;
      default: // removeStatus, time, parameters...: nothing to show
        break;
    }
  }

  // One subscribe for every advertised channel of a wanted topic not yet subscribed (the server refuses a
  // second subscription to the same channel).
  function subscribeToWanted() {
    const subscriptions = [];
    for (const ch of channels.values()) {
      if (!TOPICS.includes(ch.topic) || subscribedChannels.has(ch.id)) continue;
      const id = nextSubscriptionId++;
      subscribedChannels.set(ch.id, id);
      subscriptionTopic.set(id, ch.topic);
      subscriptions.push({ id, channelId: ch.id });
    }
    if (subscriptions.length > 0) sendJson({ op: "subscribe", subscriptions });
  }

  function forgetChannel(channelId) {
    const sub = subscribedChannels.get(channelId);
    if (sub !== undefined) subscriptionTopic.delete(sub);
    subscribedChannels.delete(channelId);
    channels.delete(channelId);
  }

  function onServerBinary(buffer) {
    const bytes = new Uint8Array(buffer);
    if (bytes.length < MESSAGE_DATA_HEADER || bytes[0] !== MESSAGE_DATA) return; // time frames and the like
    const view = new DataView(buffer);
    const subscriptionId = view.getUint32(1, true);
    const topic = subscriptionTopic.get(subscriptionId);
    if (!topic) return; // a frame sent before an unsubscribe took effect
    const payload = bytes.subarray(MESSAGE_DATA_HEADER);
    state.counts[topic] = (state.counts[topic] || 0) + 1;
    try {
      TOPIC_HANDLERS[topic](payload);
    } catch (err) {
      state.errors[topic] = (state.errors[topic] || 0) + 1;
      if (state.errors[topic] === 1) console.warn("viewer: cannot decode " + topic + ":", err);
    }
    renderCounts();
    requestDraw();
  }

  function decodeJson(payload) {
    return JSON.parse(new TextDecoder("utf-8").decode(payload));
  }

  const TOPIC_HANDLERS = {
    "/map": (p) => onGrid(Proto.decode(Proto.schemas.Grid, p)),
    "/tf": (p) => onFrameTransform(Proto.decode(Proto.schemas.FrameTransform, p)),
    "/robot_pose": (p) => onRobotPose(Proto.decode(Proto.schemas.PoseInFrame, p)),
    "/trajectory": (p) => (state.trajectory = posesInFrame(Proto.decode(Proto.schemas.PosesInFrame, p))),
    "/plan": (p) => (state.plan = posesInFrame(Proto.decode(Proto.schemas.PosesInFrame, p))),
    "/trees": (p) => onSceneUpdate(Proto.decode(Proto.schemas.SceneUpdate, p)),
    "/scan": (p) => onLaserScan(Proto.decode(Proto.schemas.LaserScan, p)),
    "/planner_status": (p) => {
      state.planner = decodeJson(p);
      renderPanel();
    },
    "/sim_status": (p) => {
      state.sim = decodeJson(p);
      renderPanel();
    },
    "/controller_status": (p) => {
      state.controller = decodeJson(p);
      renderPanel();
    },
  };

  // ---------------------------------------------------------------------------------------------------------------
  // Decoded messages into state

  let mapPixels = null; // ImageData, one pixel per cell, row 0 = the grid's first row (smallest y)
  let mapImage = null; // the same on an offscreen canvas, to draw scaled
  let sceneVersion = 0; // bumped by every /map and /trees message: the drawing's background layer is stale

  function onGrid(grid) {
    const cols = grid.column_count;
    const cellStride = grid.cell_stride || 1;
    const rowStride = grid.row_stride || cols * cellStride;
    const data = grid.data || new Uint8Array(0);
    if (cols <= 0 || rowStride <= 0) throw new Error("grid without columns");
    // The last row may lack the row padding, hence not simply data.length / rowStride.
    const rows = Math.max(0, Math.floor((data.length - cols * cellStride) / rowStride) + 1);
    const field = grid.fields.find((f) => f.name === "occupancy") || grid.fields[0] || { offset: 0, type: 2 };
    mapPixels = occupancyPixels(data, cols, rows, rowStride, cellStride, field);
    mapImage = imageCanvas(mapPixels);
    const cellSize = grid.cell_size || { x: 0, y: 0 };
    sceneVersion++;
    state.map = {
      width: cols,
      height: rows,
      resolution: cellSize.x,
      cellHeight: cellSize.y || cellSize.x,
      origin: Proto.pose2d(grid.pose),
      frameId: grid.frame_id,
      updates: state.map ? state.map.updates + 1 : 1,
    };
  }

  // INT8 occupancy (-1 unknown, 0 free .. 100 occupied); UINT8 is taken as the same with 255 for unknown.
  function occupancyPixels(data, cols, rows, rowStride, cellStride, field) {
    const signed = field.type !== Proto.NumericType.UINT8;
    const image = new ImageData(cols, Math.max(rows, 1));
    const px = image.data;
    const [ur, ug, ub] = COLORS.unknown;
    for (let r = 0; r < rows; r++) {
      for (let c = 0; c < cols; c++) {
        const raw = data[r * rowStride + c * cellStride + field.offset];
        const v = signed && raw > 127 ? raw - 256 : raw;
        const i = (r * cols + c) * 4;
        if (v < 0 || v > 100) {
          px[i] = ur;
          px[i + 1] = ug;
          px[i + 2] = ub;
        } else {
          const shade = Math.round(255 - v * 2.55); // free white .. occupied black
          px[i] = px[i + 1] = px[i + 2] = shade;
        }
        px[i + 3] = 255;
      }
    }
    return image;
  }

  function imageCanvas(image) {
    const c = document.createElement("canvas");
    c.width = image.width;
    c.height = image.height;
    c.getContext("2d").putImageData(image, 0, 0);
    return c;
  }

  // A browser may drop canvas contents (a phone with the tab in the background, a lost GPU): make the map's
  // canvas again from its pixels (the bridge re-sends /map only when it changes) and redraw the layer.
  function onContextRestored() {
    if (mapPixels) mapImage = imageCanvas(mapPixels);
    layer = null;
    requestDraw();
  }

  function onFrameTransform(tf) {
    const pose = { x: 0, y: 0, theta: Proto.yawOf(tf.rotation) };
    if (tf.translation) {
      pose.x = tf.translation.x;
      pose.y = tf.translation.y;
    }
    state.tf[tf.child_frame_id] = { parent: tf.parent_frame_id, x: pose.x, y: pose.y, theta: pose.theta };
    if (tf.child_frame_id === "base_link" && isMapFrame(tf.parent_frame_id)) setRobot(pose, "/tf");
  }

  function onRobotPose(msg) {
    const inMap = poseInMap(msg.frame_id, Proto.pose2d(msg.pose));
    if (inMap) setRobot(inMap, "/robot_pose");
  }

  function setRobot(pose, source) {
    state.robot = { x: pose.x, y: pose.y, theta: pose.theta, source };
  }

  function posesInFrame(msg) {
    return { frameId: msg.frame_id, poses: msg.poses.map((p) => Proto.pose2d(p)) };
  }

  function onSceneUpdate(update) {
    sceneVersion++;
    for (const del of update.deletions) {
      if (del.type === Proto.DeletionType.ALL) state.trees = {};
      else delete state.trees[del.id];
    }
    for (const entity of update.entities) {
      state.trees[entity.id] = {
        frameId: entity.frame_id,
        lines: entity.lines.map((line) => sceneLine(entity.id, line)),
      };
    }
  }

  // A LinePrimitive with its points flattened to [x0, y0, x1, y1, ...] (indices applied), ready to draw.
  function sceneLine(entityId, line) {
    const order = line.indices.length > 0 ? line.indices : null;
    const n = order ? order.length : line.points.length;
    const xy = new Float64Array(2 * n);
    for (let i = 0; i < n; i++) {
      const p = line.points[order ? order[i] : i];
      if (!p) continue; // an index past the points: leave (0, 0) rather than fail the whole entity
      xy[2 * i] = p.x;
      xy[2 * i + 1] = p.y;
    }
    const c = line.color;
    const color =
      c && c.a > 0
        ? "rgba(" + [c.r * 255, c.g * 255, c.b * 255].map(Math.round).join(",") + "," + c.a + ")"
        : ENTITY_COLORS[entityId] || COLORS.otherEntity;
    return {
      type: line.type,
      width: line.thickness,
      scaleInvariant: line.scale_invariant,
      color,
      pose: Proto.pose2d(line.pose),
      xy,
    };
  }

  function onLaserScan(scan) {
    state.scan = {
      frameId: scan.frame_id,
      mount: Proto.pose2d(scan.pose),
      startAngle: scan.start_angle,
      endAngle: scan.end_angle,
      ranges: scan.ranges,
    };
  }

  // ---------------------------------------------------------------------------------------------------------------
  // Frames: everything is drawn in the map frame

  function isMapFrame(frameId) {
    return !frameId || frameId === "map";
  }

  function compose(a, b) {
    const c = Math.cos(a.theta);
    const s = Math.sin(a.theta);
    return { x: a.x + c * b.x - s * b.y, y: a.y + s * b.x + c * b.y, theta: a.theta + b.theta };
  }

  // The pose of a frame in the map frame, or null when it is not known (yet): base_link is the robot pose,
  // other frames follow /tf to the map.
  function frameInMap(frameId, depth) {
    if (isMapFrame(frameId)) return { x: 0, y: 0, theta: 0 };
    if (frameId === "base_link") return state.robot;
    const tf = state.tf[frameId];
    if (!tf || (depth || 0) > 8) return null;
    const parent = frameInMap(tf.parent, (depth || 0) + 1);
    return parent ? compose(parent, tf) : null;
  }

  function poseInMap(frameId, pose) {
    const frame = frameInMap(frameId);
    return frame ? compose(frame, pose) : null;
  }

  // ---------------------------------------------------------------------------------------------------------------
  // View: the map fitted to the canvas, y up. Canvas coordinates are CSS pixels from the canvas's top-left.

  const canvas = document.getElementById("map-canvas");
  const ctx = canvas.getContext("2d");
  let cssWidth = 1;
  let cssHeight = 1;

  function worldBounds() {
    const m = state.map;
    if (!m || m.width === 0 || m.height === 0) return DEFAULT_VIEW;
    const o = m.origin;
    const w = m.width * m.resolution;
    const h = m.height * m.cellHeight;
    const corners = [
      [0, 0],
      [w, 0],
      [0, h],
      [w, h],
    ].map(([x, y]) => compose(o, { x, y, theta: 0 }));
    return {
      minX: Math.min(...corners.map((p) => p.x)),
      maxX: Math.max(...corners.map((p) => p.x)),
      minY: Math.min(...corners.map((p) => p.y)),
      maxY: Math.max(...corners.map((p) => p.y)),
    };
  }

  // scale (CSS px per metre) and the canvas position of the world origin.
  function currentView() {
    const b = worldBounds();
    const bw = Math.max(b.maxX - b.minX, 1e-6);
    const bh = Math.max(b.maxY - b.minY, 1e-6);
    const scale = Math.max(
      Math.min((cssWidth - 2 * FIT_MARGIN_PX) / bw, (cssHeight - 2 * FIT_MARGIN_PX) / bh),
      1e-6
    );
    const cx = (b.minX + b.maxX) / 2;
    const cy = (b.minY + b.maxY) / 2;
    return { scale, ox: cssWidth / 2 - scale * cx, oy: cssHeight / 2 + scale * cy };
  }

  // A point {x, y} that also reads as p[0] / p[1], so that a test may use either, in the page or after
  // page.evaluate() has serialised it (an array would lose x and y there).
  function point(x, y) {
    return { x, y, 0: x, 1: y };
  }

  function worldToCanvas(x, y) {
    const v = currentView();
    return point(v.ox + v.scale * x, v.oy - v.scale * y);
  }

  function canvasToWorld(px, py) {
    const v = currentView();
    return point((px - v.ox) / v.scale, (v.oy - py) / v.scale);
  }

  function resizeCanvas() {
    const rect = canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    cssWidth = Math.max(rect.width, 1);
    cssHeight = Math.max(rect.height, 1);
    canvas.width = Math.round(cssWidth * dpr);
    canvas.height = Math.round(cssHeight * dpr);
    draw(); // at once: a resized canvas is blank until drawn
  }

  // ---------------------------------------------------------------------------------------------------------------
  // Drawing

  let drawPending = false;

  function requestDraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      draw();
    });
  }

  function draw() {
    const dpr = canvas.width / cssWidth;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(backgroundLayer(dpr), 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const view = currentView();
    drawPoses(view, state.plan, COLORS.plan, 1.5);
    drawPoses(view, state.trajectory, COLORS.trajectory, 4);
    drawScan(view);
    if (state.lastGoal) drawGoal(view, state.lastGoal, false);
    drawRobot(view);
    drawGesture(view);
    drawNotice();
  }

  // The map and the trees (tens of thousands of segments) change at a few Hz but the robot and the scan at tens
  // of Hz, so the former are drawn into a layer that is kept until a /map or /trees message or a resize. Trees in
  // a frame other than the map follow that frame only as often as they are re-sent.
  let layer = null; // {canvas, key}

  function backgroundLayer(dpr) {
    const key = [sceneVersion, canvas.width, canvas.height, cssWidth, cssHeight].join(" ");
    if (layer && layer.key === key) return layer.canvas;
    const c = layer ? layer.canvas : document.createElement("canvas");
    c.width = canvas.width;
    c.height = canvas.height;
    const g = c.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = COLORS.background;
    g.fillRect(0, 0, cssWidth, cssHeight);
    const view = currentView();
    drawMap(g, view);
    for (const entity of Object.values(state.trees)) drawEntity(g, view, entity);
    layer = { canvas: c, key };
    return c;
  }

  // The cells as one image: grid (col, row) covers [col, col+1] x [row, row+1] cell units from the grid origin.
  function drawMap(g, view) {
    const m = state.map;
    if (!m || !mapImage) return;
    g.save();
    g.transform(view.scale, 0, 0, -view.scale, view.ox, view.oy); // world, y up
    g.translate(m.origin.x, m.origin.y);
    g.rotate(m.origin.theta);
    g.scale(m.resolution, m.cellHeight);
    g.imageSmoothingEnabled = false; // crisp cells when zoomed in
    g.drawImage(mapImage, 0, 0, m.width, m.height);
    g.restore();
  }

  function drawEntity(g, view, entity) {
    const frame = frameInMap(entity.frameId);
    if (!frame) return;
    for (const line of entity.lines) {
      const pose = compose(frame, line.pose);
      const c = Math.cos(pose.theta);
      const s = Math.sin(pose.theta);
      const xy = line.xy;
      const n = xy.length / 2;
      g.beginPath();
      for (let i = 0; i < n; i++) {
        const wx = pose.x + c * xy[2 * i] - s * xy[2 * i + 1];
        const wy = pose.y + s * xy[2 * i] + c * xy[2 * i + 1];
        const px = view.ox + view.scale * wx;
        const py = view.oy - view.scale * wy;
        // LINE_LIST: pairs (0-1, 2-3, ...); LINE_STRIP and LINE_LOOP: one polyline.
        const starts = line.type === Proto.LineType.LINE_LIST ? i % 2 === 0 : i === 0;
        if (starts) g.moveTo(px, py);
        else g.lineTo(px, py);
      }
      if (line.type === Proto.LineType.LINE_LOOP && n > 2) g.closePath();
      g.strokeStyle = line.color;
      g.lineWidth = Math.max(1, line.scaleInvariant ? line.width : line.width * view.scale);
      g.stroke();
    }
  }

  function drawPoses(view, path, color, width) {
    if (!path || path.poses.length < 2) return;
    const frame = frameInMap(path.frameId);
    if (!frame) return;
    ctx.beginPath();
    path.poses.forEach((p, i) => {
      const w = compose(frame, p);
      const px = view.ox + view.scale * w.x;
      const py = view.oy - view.scale * w.y;
      if (i === 0) ctx.moveTo(px, py);
      else ctx.lineTo(px, py);
    });
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    ctx.stroke();
  }

  // Readings at equally spaced bearings from start_angle to end_angle in the laser frame (the scan's pose in
  // its frame, base_link); +inf and NaN are no reading.
  function drawScan(view) {
    const scan = state.scan;
    if (!scan || scan.ranges.length === 0) return;
    const frame = frameInMap(scan.frameId);
    if (!frame) return;
    const laser = compose(frame, scan.mount);
    const n = scan.ranges.length;
    const step = n > 1 ? (scan.endAngle - scan.startAngle) / (n - 1) : 0;
    const c = Math.cos(laser.theta);
    const s = Math.sin(laser.theta);
    ctx.fillStyle = COLORS.scan;
    for (let i = 0; i < n; i++) {
      const r = scan.ranges[i];
      if (!Number.isFinite(r)) continue;
      const a = scan.startAngle + i * step;
      const lx = r * Math.cos(a);
      const ly = r * Math.sin(a);
      const px = view.ox + view.scale * (laser.x + c * lx - s * ly);
      const py = view.oy - view.scale * (laser.y + s * lx + c * ly);
      ctx.fillRect(px - 1.25, py - 1.25, 2.5, 2.5);
    }
  }

  function drawRobot(view) {
    const r = state.robot;
    if (!r) return;
    const p = worldToCanvas(r.x, r.y);
    const radius = Math.max(ROBOT_RADIUS_M * view.scale, 4);
    ctx.beginPath();
    ctx.arc(p.x, p.y, radius, 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.robotFill;
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = COLORS.robotEdge;
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(p.x, p.y);
    ctx.lineTo(p.x + radius * Math.cos(r.theta), p.y - radius * Math.sin(r.theta)); // y up
    ctx.lineWidth = 2;
    ctx.stroke();
  }

  // A ring at the goal and an arrow along its heading; dashed while the gesture is still going on, with the
  // arrow then reaching to the finger (arrowPx) so that the heading is seen to follow it.
  function drawGoal(view, goal, preview, arrowPx) {
    const p = worldToCanvas(goal.x, goal.y);
    const ring = Math.max(0.25 * view.scale, 6);
    const color = goal.accepted === false ? COLORS.refusedGoal : COLORS.goal;
    const arrow = Math.max(0.7 * view.scale, 22, arrowPx || 0);
    const tip = [p.x + arrow * Math.cos(goal.theta), p.y - arrow * Math.sin(goal.theta)];
    ctx.save();
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = 2.5;
    ctx.setLineDash(preview ? [5, 4] : []);
    ctx.beginPath();
    ctx.arc(p.x, p.y, ring, 0, 2 * Math.PI);
    ctx.moveTo(p.x, p.y);
    ctx.lineTo(tip[0], tip[1]);
    ctx.stroke();
    ctx.setLineDash([]);
    const head = 9;
    const back = goal.theta + Math.PI;
    ctx.beginPath();
    ctx.moveTo(tip[0], tip[1]);
    ctx.lineTo(tip[0] + head * Math.cos(back - 0.45), tip[1] - head * Math.sin(back - 0.45));
    ctx.lineTo(tip[0] + head * Math.cos(back + 0.45), tip[1] - head * Math.sin(back + 0.45));
    ctx.closePath();
    ctx.fill();
    ctx.restore();
  }

  function drawGesture(view) {
    if (!gesture) return;
    const drag = Math.hypot(gesture.current[0] - gesture.start[0], gesture.current[1] - gesture.start[1]);
    drawGoal(view, gestureGoal(gesture), true, drag);
  }

  function drawNotice() {
    let text = "";
    if (!state.map) text = state.connected ? "waiting for /map\u2026" : "not connected";
    else if (!state.connected) text = "disconnected: showing the last data";
    if (!text) return;
    ctx.font = "14px system-ui, sans-serif";
    ctx.textAlign = "center";
    ctx.fillStyle = "rgba(0, 0, 0, 0.6)";
    ctx.fillText(text, cssWidth / 2, 44); // below the hint line
    ctx.textAlign = "start";
  }

  // ---------------------------------------------------------------------------------------------------------------
  // Goal gesture: press = position, drag = heading, release = send

  let gesture = null; // {pointerId, start: [px, py], current: [px, py]}

  function canvasPoint(event) {
    const rect = canvas.getBoundingClientRect();
    return [event.clientX - rect.left, event.clientY - rect.top];
  }

  function onPointerDown(event) {
    if (gesture) return; // a second finger: ignore it rather than restart the gesture
    if (event.pointerType === "mouse" && event.button !== 0) return;
    event.preventDefault();
    const p = canvasPoint(event);
    gesture = { pointerId: event.pointerId, start: p, current: p };
    try {
      canvas.setPointerCapture(event.pointerId); // keep the drag when it leaves the canvas
    } catch (err) {
      // synthetic events in tests have no active pointer to capture; the gesture works without capture
    }
    requestDraw();
  }

  function onPointerMove(event) {
    if (!gesture || event.pointerId !== gesture.pointerId) return;
    gesture.current = canvasPoint(event);
    requestDraw();
  }

  function onPointerUp(event) {
    if (!gesture || event.pointerId !== gesture.pointerId) return;
    gesture.current = canvasPoint(event);
    const goal = gestureGoal(gesture);
    gesture = null;
    sendGoal(goal.x, goal.y, goal.theta);
    requestDraw();
  }

  function onPointerCancel(event) {
    if (gesture && event.pointerId === gesture.pointerId) {
      gesture = null;
      requestDraw();
    }
  }

  // The goal a gesture means: its position is where it started; a drag sets the heading (y up, hence the
  // minus), a plain click faces away from the robot, or along x with no robot.
  function gestureGoal(g) {
    const goal = canvasToWorld(g.start[0], g.start[1]);
    const dx = g.current[0] - g.start[0];
    const dy = g.current[1] - g.start[1];
    let theta = 0;
    if (Math.hypot(dx, dy) >= CLICK_SLOP_PX) theta = Math.atan2(-dy, dx);
    else if (state.robot && Math.hypot(goal.x - state.robot.x, goal.y - state.robot.y) > 1e-6) {
      theta = Math.atan2(goal.y - state.robot.y, goal.x - state.robot.x);
    }
    return { x: goal.x, y: goal.y, theta };
  }

  // Publishes a goal as foxglove.PoseInFrame JSON on the client channel /goal_pose. The bridge checks it (finite,
  // inside the map) and answers with a status, which is shown.
  function sendGoal(x, y, theta) {
    if (!ws || ws.readyState !== WebSocket.OPEN) {
      showStatus(2, "not connected: goal not sent");
      return false;
    }
    if (state.serverName !== "" && !state.capabilities.includes("clientPublish")) {
      showStatus(2, "this server does not take client messages (no clientPublish): goal not sent");
      return false;
    }
    if (!goalAdvertised) {
      sendJson({ op: "advertise", channels: [GOAL_CHANNEL] });
      goalAdvertised = true;
    }
    const now = Date.now();
    const stamp = { sec: Math.floor(now / 1000), nsec: (now % 1000) * 1000000 };
    const message = {
      timestamp: stamp,
      frame_id: "map",
      pose: {
        position: { x, y, z: 0 },
        orientation: { x: 0, y: 0, z: Math.sin(theta / 2), w: Math.cos(theta / 2) },
      },
    };
    const json = new TextEncoder().encode(JSON.stringify(message));
    const frame = new Uint8Array(5 + json.length);
    frame[0] = MESSAGE_DATA;
    new DataView(frame.buffer).setUint32(1, GOAL_CHANNEL.id, true);
    frame.set(json, 5);
    ws.send(frame);
    state.lastGoal = { x, y, theta, stamp, accepted: null };
    renderPanel();
    requestDraw();
    return true;
  }

  // The bridge answers a goal with an info status that starts "goal sent:" or with an error status (the only
  // error this client's input can cause once it has subscribed), so the first of these after a goal is its answer.
  function noteGoalAnswer(level, message) {
    const g = state.lastGoal;
    if (!g || g.accepted !== null) return;
    if (level === 0 && message.startsWith("goal sent:")) g.accepted = true;
    else if (level === 2) g.accepted = false;
    else return;
    renderPanel();
    requestDraw();
  }

  // ---------------------------------------------------------------------------------------------------------------
  // Text: connection line, server status line, status panel

  const el = (id) => document.getElementById(id);
  let statusTimer = null;

  function renderConnection() {
    const node = el("conn");
    if (!node) return;
    const labels = {
      connecting: "connecting to " + state.url + "\u2026",
      connected: "connected" + (state.serverName ? " to " + state.serverName : ""),
      disconnected: "disconnected: retrying every " + RECONNECT_MS / 1000 + " s",
    };
    node.textContent = labels[state.connection];
    node.className = "conn " + state.connection;
  }

  // Server status (0 info, 1 warning, 2 error) as one line for a few seconds; the viewer's own notes too.
  function showStatus(level, message) {
    const lvl = [0, 1, 2].includes(level) ? level : 2;
    state.lastStatus = { level: lvl, message: String(message), at: Date.now() };
    const node = el("status-line");
    if (!node) return;
    node.textContent = state.lastStatus.message;
    node.className = "status-line level-" + lvl;
    clearTimeout(statusTimer);
    statusTimer = setTimeout(() => {
      node.className = "status-line hidden";
    }, STATUS_SHOW_MS);
  }

  function setField(key, value) {
    const node = document.querySelector('[data-field="' + key + '"]');
    if (!node) return;
    node.textContent = value;
    node.title = value; // the whole text where the panel cuts it short
  }

  const orDash = (v) => (v === undefined || v === null || v === "" ? "\u2014" : String(v));
  const seconds = (v) => (typeof v === "number" && v >= 0 ? v.toFixed(2) + " s" : "\u2014");
  const named = (v, names) => (typeof v === "number" ? names[v] || String(v) : orDash(v));

  function renderPanel() {
    const p = state.planner;
    if (p) {
      setField("planner.status", named(p.status, PLANNER_STATUS_NAMES));
      setField("planner.reason", orDash(p.reason));
      setField("planner.best_cost_s", seconds(p.best_cost_s));
      setField("planner.nodes", orDash(p.workspace_nodes) + " ws / " + orDash(p.state_nodes) + " state");
      setField("planner.replans", orDash(p.replans));
      setField("planner.refused", orDash(p.refused_goal_reason || p.last_refusal));
    }
    const c = state.controller;
    if (c) {
      setField("sim.mode", named(c.mode, SIM_MODE_NAMES));
      setField("sim.reason", orDash(c.reason));
      setField("sim.protective_stop", c.protective_stop ? "yes" : "no");
    }
    const s = state.sim;
    if (s) {
      setField("sim.collisions", orDash(s.collisions));
      const speed = typeof s.v === "number" ? s.v.toFixed(2) + " m/s" : "\u2014";
      const turn = typeof s.omega === "number" ? s.omega.toFixed(2) + " rad/s" : "\u2014";
      setField("sim.speed", speed + ", " + turn);
    }
    const g = state.lastGoal;
    if (g) {
      const answer = g.accepted === null ? " (sent)" : g.accepted ? "" : " (refused)";
      const degrees = ((g.theta * 180) / Math.PI).toFixed(0);
      setField("goal", g.x.toFixed(2) + ", " + g.y.toFixed(2) + " @ " + degrees + "\u00b0" + answer);
    }
  }

  let countsPending = false;

  // At most once a frame: scans and poses arrive far faster than anyone reads the counts.
  function renderCounts() {
    if (countsPending) return;
    countsPending = true;
    requestAnimationFrame(() => {
      countsPending = false;
      const node = el("counts");
      if (!node) return;
      node.textContent = TOPICS.map((t) => t + " " + (state.counts[t] || 0)).join("  \u00b7  ");
    });
  }

  // ---------------------------------------------------------------------------------------------------------------
  // Start

  function start() {
    canvas.addEventListener("pointerdown", onPointerDown);
    canvas.addEventListener("pointermove", onPointerMove);
    canvas.addEventListener("pointerup", onPointerUp);
    canvas.addEventListener("pointercancel", onPointerCancel);
    canvas.addEventListener("contextmenu", (e) => e.preventDefault()); // a long press is not a menu
    canvas.addEventListener("contextrestored", onContextRestored);
    if (typeof ResizeObserver !== "undefined") new ResizeObserver(resizeCanvas).observe(canvas);
    window.addEventListener("resize", resizeCanvas);
    resizeCanvas();
    renderCounts();
    connect();
  }

  window.dtrrtViewer = { state, worldToCanvas, canvasToWorld, sendGoal, redraw: draw };
  start();
})();
