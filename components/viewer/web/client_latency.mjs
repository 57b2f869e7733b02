// bench/viewer_latency.sh's protocol-only client: Foxglove's own client in Node.js (no decoding,
// no drawing) subscribes to a topic for SECONDS and prints, as one JSON line, the rate it got and
// the latency from the viewer's DDS reception (the message's timestamp) to its arrival here.
//   node client_latency.mjs WS_URL TOPIC SECONDS
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

const [url, topic, seconds] = process.argv.slice(2);
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const latencies = [];
client.on("advertise", (channels) => {
  const c = channels.find((ch) => ch.topic === topic);
  if (c) client.subscribe(c.id);
});
client.on("message", ({ timestamp }) => latencies.push(Date.now() - Number(timestamp / 1000000n)));
setTimeout(() => {
  const s = [...latencies].sort((a, b) => a - b);
  const at = (f) => (s.length ? s[Math.min(s.length - 1, Math.floor(s.length * f))] : null);
  console.log(JSON.stringify({ rate_hz: s.length / Number(seconds), latency_median_ms: at(0.5),
    latency_p95_ms: at(0.95), messages: s.length }));
  process.exit(0);
}, Number(seconds) * 1000);  // the measurement's length
