// The messages of one topic of an MCAP recording as JSON lines, decoded with Foxglove's OMG IDL
// reader (npm @foxglove/omgidl-parser, @foxglove/omgidl-serialization) from the schema in the file
// alone: a schema that is not self-contained (an #include, a type it does not define) fails here.
//   AFFORD_VIEWER_WEB=components/viewer/web node mcap_export.mjs FILE.mcap TOPIC
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { plainStruct } from "../support/idl_json.mjs";

const require = createRequire(process.env.AFFORD_VIEWER_WEB + "/package.json");
const { McapStreamReader } = require("@mcap/core");
const { decompress } = require("fzstd");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const [file, topic] = process.argv.slice(2);
const reader = new McapStreamReader({
  decompressHandlers: { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) },
  validateCrcs: true,
});
reader.append(new Uint8Array(await readFile(file)));
const schemas = new Map(), decoders = new Map();
for (let rec; (rec = reader.nextRecord()); ) {
  if (rec.type === "Schema") schemas.set(rec.id, rec);
  if (rec.type === "Channel") {
    const schema = schemas.get(rec.schemaId);
    if (schema.encoding !== "omgidl" || rec.messageEncoding !== "cdr")
      throw new Error(`${rec.topic}: schema ${schema.encoding}, messages ${rec.messageEncoding}`);
    const parsed = parseIDL(new TextDecoder().decode(schema.data));  // throws unless self-contained
    const defs = new Map(parsed.map((d) => [d.name, d]));
    decoders.set(rec.id, { topic: rec.topic, name: schema.name, defs, reader: new MessageReader(schema.name, parsed) });
  }
  if (rec.type === "Message") {
    const d = decoders.get(rec.channelId);
    if (d.topic === topic) console.log(JSON.stringify(plainStruct(d.reader.readMessage(rec.data), d.name, d.defs)));
  }
}
