// The page as a Foxglove WebSocket client of afford-viewer: the same protocol and decoding as
// Foxglove's own (schema: the channel's self-contained IDL; messages: CDR), so the page knows no
// project file and shows whatever the running system's types are.
import { FoxgloveClient } from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

// How long to wait before reconnecting after the viewer went away (ms).
const kReconnectDelayMs = 1000;

export class Connection {
  // url: ws://host:port; onStatus(text, ok) for the page's connection line.
  constructor(url, onStatus) {
    this.url = url;
    this.onStatus = onStatus;
    this.channels = new Map();  // topic -> channel
    this.wanted = [];           // {match(channel), onMessage(msg, channel, receiveNs)}
    this.subscribed = new Map();  // channel id -> {sub, reader, handlers, latestOnly, pending}
    this.skipped = 0;  // latestOnly messages not decoded: a newer one came first
    this.connected = false;
    this.connect();
  }

  // Calls onMessage(msg, channel, receiveTimeNs) for each message of every channel that
  // match(channel) accepts, decoded; with latestOnly, for the newest when several wait.
  subscribe(match, onMessage, { latestOnly = false } = {}) {
    this.wanted.push({ match, onMessage, latestOnly });
    for (const ch of this.channels.values()) this.maybeSubscribe(ch);
  }

  connect() {
    const ws = new WebSocket(this.url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    this.client = new FoxgloveClient({ ws });
    this.onStatus(`connecting to ${this.url}`, false);
    this.client.on("open", () => {
      this.connected = true;
      this.onStatus(`connected to ${this.url}`, true);
    });
    this.client.on("serverInfo", (info) => {
      this.connected = true;
      this.onStatus(`connected to ${info.name}`, true);
    });
    this.client.on("advertise", (chs) => chs.forEach((c) => this.advertised(c)));
    this.client.on("unadvertise", (ids) => ids.forEach((id) => this.unadvertised(id)));
    this.client.on("message", (m) => this.received(m));
    this.client.on("status", (s) => console.info(`afford-viewer: ${s.message}`));
    this.client.on("close", () => {
      this.connected = false;
      this.onStatus(`no connection to ${this.url}; retrying`, false);
      this.channels.clear();
      this.subscribed.clear();
      setTimeout(() => this.connect(), kReconnectDelayMs);
    });
  }

  advertised(ch) {
    this.channels.set(ch.topic, ch);
    this.maybeSubscribe(ch);
  }

  unadvertised(id) {
    for (const [topic, ch] of this.channels) if (ch.id === id) this.channels.delete(topic);
    this.subscribed.delete(id);
  }

  maybeSubscribe(ch) {
    const wanted = this.wanted.filter((w) => w.match(ch));
    const handlers = wanted.map((w) => w.onMessage);
    if (handlers.length === 0) return;
    const known = this.subscribed.get(ch.id);
    if (known) {
      for (const h of handlers) if (!known.handlers.includes(h)) known.handlers.push(h);
      return;
    }
    let reader;
    try {
      reader = readerFor(ch);
    } catch (e) {
      console.warn(`channel ${ch.topic}: cannot decode (${e.message})`);
      return;
    }
    const sub = this.client.subscribe(ch.id);
    const latestOnly = wanted.some((w) => w.latestOnly);
    this.subscribed.set(ch.id, { sub, reader, handlers, channel: ch, latestOnly, pending: null });
  }

  // A big message (a cloud) is decoded in a task of its own, and only the newest: when the page
  // falls behind, the messages waiting in the socket are skipped, not drawn late one by one.
  deferLatest(s, data, timestamp) {
    const pending = s.pending;
    s.pending = { data: new Uint8Array(data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength)), timestamp };
    if (pending) {
      this.skipped++;
      return;
    }
    setTimeout(() => {
      const { data: d, timestamp: t } = s.pending;
      s.pending = null;
      const t0 = performance.now();
      const msg = s.reader(d);
      this.decodeMs = performance.now() - t0;
      for (const h of s.handlers) h(msg, s.channel, t);
    }, 0);
  }

  received({ subscriptionId, timestamp, data }) {
    for (const s of this.subscribed.values()) {
      if (s.sub !== subscriptionId) continue;
      if (s.latestOnly) {
        this.deferLatest(s, data, timestamp);
        continue;
      }
      const msg = s.reader(data);
      for (const h of s.handlers) h(msg, s.channel, timestamp);
    }
  }

  // The topics on offer whose schema name is `type`, sorted.
  topicsOf(type) {
    return [...this.channels.values()].filter((c) => c.schemaName === type).map((c) => c.topic).sort();
  }
}

function readerFor(ch) {
  if (ch.encoding === "json") {
    const text = new TextDecoder();
    return (data) => JSON.parse(text.decode(data));
  }
  if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl")
    throw new Error(`encoding ${ch.encoding} / ${ch.schemaEncoding}`);
  const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
  return (data) => reader.readMessage(data);
}

// A topic match by IDL type name (and optionally by topic).
export const ofType = (type, topic) => (ch) =>
  ch.schemaName === type && (topic === undefined || ch.topic === topic);
