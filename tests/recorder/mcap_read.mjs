// Reads an MCAP file with the ecosystem's own reader (npm @mcap/core, zstd by fzstd), both ways:
// through its summary and indexes (McapIndexedReader) and linearly with CRC checks
// (McapStreamReader). Prints one JSON line per way: the topics' message counts, the schemas, the
// statistics, and an FNV-1a hash over every message's sequence and data in log-time order.
//   AFFORD_VIEWER_WEB=components/viewer/web node mcap_read.mjs FILE.mcap
import { open } from "node:fs/promises";
import { createRequire } from "node:module";

// The project's one pinned npm tree (installed by scripts/install-deps.sh).
const require = createRequire(process.env.AFFORD_VIEWER_WEB + "/package.json");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { decompress } = require("fzstd");

const decompressHandlers = {
  zstd: (data, size) => decompress(data, new Uint8Array(Number(size))),
};

function fnv1a(h, bytes) {
  for (const b of bytes) h = Math.imul(h ^ b, 16777619) >>> 0;
  return h;
}

function hashMessage(h, m) {
  const seq = new Uint8Array(4);
  new DataView(seq.buffer).setUint32(0, m.sequence, true);
  return fnv1a(fnv1a(h, seq), m.data);
}

async function indexed(path) {
  const fh = await open(path, "r");
  const readable = {
    size: async () => BigInt((await fh.stat()).size),
    read: async (offset, size) => {
      const buf = new Uint8Array(Number(size));
      await fh.read(buf, 0, Number(size), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const counts = {};
  let hash = 2166136261;
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    counts[topic] = (counts[topic] ?? 0) + 1;
    hash = hashMessage(hash, m);
  }
  const schemas = [...reader.schemasById.values()].map((s) => `${s.name}|${s.encoding}`).sort();
  const stats = reader.statistics;
  await fh.close();
  return {
    way: "indexed", counts, schemas, hash,
    messageCount: Number(stats.messageCount), chunkCount: stats.chunkCount,
    chunkIndexes: reader.chunkIndexes.length,
  };
}

async function stream(path) {
  const fh = await open(path, "r");
  const data = new Uint8Array(await fh.readFile());
  await fh.close();
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(data);
  const channels = new Map(), counts = {};
  const schemas = new Set();
  let hash = 2166136261, footer = false;
  for (let rec; (rec = reader.nextRecord()); ) {
    if (rec.type === "Schema") schemas.add(`${rec.name}|${rec.encoding}`);
    if (rec.type === "Channel") channels.set(rec.id, rec);
    if (rec.type === "Message") {
      const topic = channels.get(rec.channelId).topic;
      counts[topic] = (counts[topic] ?? 0) + 1;
      hash = hashMessage(hash, rec);
    }
    if (rec.type === "Footer") footer = true;
  }
  return { way: "stream", counts, schemas: [...schemas].sort(), hash, footer, done: reader.done() };
}

const path = process.argv[2];
console.log(JSON.stringify(await indexed(path)));
console.log(JSON.stringify(await stream(path)));
