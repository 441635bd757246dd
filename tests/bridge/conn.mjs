// A raw foxglove.websocket.v1 connection over `ws` for the tests that send what a good client never would:
// it keeps the server's statuses, channels and binary frames, and sends JSON or bytes as they are.
import WebSocket from "ws";

import { SUBPROTOCOL, channelDecoder, parseServerBinary, sleep, waitUntil } from "./lib.mjs";

export class Conn {
  constructor(url, name, { onFrame } = {}) {
    this.name = name;
    this.ws = new WebSocket(url, [SUBPROTOCOL], { maxPayload: 256 * 1024 * 1024 });
    this.serverInfo = null;
    this.channels = new Map(); // topic -> channel
    this.channelById = new Map();
    this.statuses = []; // {level, message, at}
    this.subs = new Map(); // subscription id -> topic
    this.frames = new Map(); // subscription id -> count
    this.frameTimes = new Map(); // topic -> [ms]
    this.maxBytes = {}; // topic -> largest payload seen
    this.decoders = new Map();
    this.closed = null;
    this.errors = [];
    this.nextSubId = 1;
    this.onFrame = onFrame;
    this.ws.on("error", (e) => this.errors.push(e.message));
    this.ws.on("close", (code, reason) => {
      this.closed = `code ${code}${reason?.length ? ` (${reason})` : ""}`;
    });
    this.ws.on("message", (data, isBinary) => {
      if (isBinary) {
        const f = parseServerBinary(data);
        if (f.op !== 1) return;
        this.frames.set(f.subscriptionId, (this.frames.get(f.subscriptionId) ?? 0) + 1);
        const topic = this.subs.get(f.subscriptionId);
        if (topic !== undefined) {
          let times = this.frameTimes.get(topic);
          if (!times) this.frameTimes.set(topic, (times = []));
          times.push(Date.now());
          if (!(f.payload.length <= this.maxBytes[topic])) this.maxBytes[topic] = f.payload.length;
          this.onFrame?.(topic, f);
        }
        return;
      }
      let m;
      try {
        m = JSON.parse(data.toString());
      } catch {
        this.errors.push(`the server sent text that is not JSON: ${data.toString().slice(0, 200)}`);
        return;
      }
      if (m.op === "serverInfo") this.serverInfo = m;
      else if (m.op === "advertise") {
        for (const c of m.channels) {
          this.channels.set(c.topic, c);
          this.channelById.set(c.id, c);
        }
      } else if (m.op === "status") this.statuses.push({ level: m.level, message: m.message, at: Date.now() });
    });
  }

  get open() {
    return this.ws.readyState === WebSocket.OPEN && !this.closed;
  }

  async ready(topics, seconds = 15) {
    await waitUntil(() => this.serverInfo && topics.every((t) => this.channels.has(t)), seconds,
      () => `${this.name}: serverInfo and the channels ${topics.join(", ")}${this.closed ? ` (closed: ${this.closed})` : ""}${this.errors.length ? ` (errors: ${this.errors.join("; ")})` : ""}`);
    return this;
  }

  decoder(topic) {
    const c = this.channels.get(topic);
    if (!this.decoders.has(topic)) this.decoders.set(topic, channelDecoder(c));
    return this.decoders.get(topic);
  }

  sendJson(obj) {
    this.ws.send(typeof obj === "string" ? obj : JSON.stringify(obj));
  }

  sendBinary(buf) {
    this.ws.send(buf, { binary: true });
  }

  subscribe(topic) {
    const id = this.nextSubId++;
    this.subs.set(id, topic);
    this.sendJson({ op: "subscribe", subscriptions: [{ id, channelId: this.channels.get(topic).id }] });
    return id;
  }

  unsubscribe(id) {
    this.sendJson({ op: "unsubscribe", subscriptionIds: [id] });
  }

  /** Subscribes to `topic`, waits for one frame on that subscription, unsubscribes; false if none came. */
  async subscribeWorks(topic, seconds = 5) {
    if (!this.open) return false;
    const id = this.subscribe(topic);
    const deadline = Date.now() + seconds * 1000;
    while (Date.now() < deadline && !(this.frames.get(id) > 0) && this.open) await sleep(20);
    const ok = this.frames.get(id) > 0;
    if (this.open) this.unsubscribe(id);
    return ok;
  }

  close() {
    try {
      this.ws.terminate();
    } catch {
      // already gone
    }
  }
}
