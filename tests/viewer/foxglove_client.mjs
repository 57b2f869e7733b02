// An independent Foxglove WebSocket client (Foxglove's own @foxglove/ws-protocol, in Node.js):
// connects to afford-viewer, subscribes to one topic, decodes a message's CDR with
// @foxglove/omgidl-serialization from the schema the server advertised (it knows none of the
// project's files), and prints it as one JSON line, enum values by name as `afford topic echo`
// writes them; a channel in JSON encoding (the derived 3D ones) is printed as it came. Then the advertised channel, as a second line. Exit 0 on a message, 2 on an error,
// 3 on no message within the timeout.
//   node foxglove_client.mjs WS_URL TOPIC [TIMEOUT_S]
import { createRequire } from "node:module";
import { plainStruct } from "../support/idl_json.mjs";

const require = createRequire(process.env.AFFORD_VIEWER_WEB + "/package.json");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const [url, topic, timeoutS = "60"] = process.argv.slice(2);
const fail = (code, why) => {
  console.error(`foxglove_client: ${why}`);
  process.exit(code);
};
setTimeout(() => fail(3, `no message on '${topic}' within ${timeoutS} s`), Number(timeoutS) * 1000);

const client = new FoxgloveClient({
  ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]),
});
let reader, defs, channel;
client.on("error", (e) => fail(2, `connection error: ${e?.message ?? e}`));
client.on("advertise", (channels) => {
  const ch = channels.find((c) => c.topic === topic);
  if (!ch || reader) return;
  channel = ch;
  if (ch.encoding === "json" && ch.schemaEncoding === "jsonschema") {
    JSON.parse(ch.schema);  // a schema that is no JSON fails here
    reader = { readMessage: (data) => JSON.parse(new TextDecoder().decode(data)) };
    client.subscribe(ch.id);
    return;
  }
  if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl")
    fail(2, `channel '${topic}': encoding ${ch.encoding}, schema ${ch.schemaEncoding}`);
  const parsed = parseIDL(ch.schema);
  defs = new Map(parsed.map((d) => [d.name, d]));
  reader = new MessageReader(ch.schemaName, parsed);
  client.subscribe(ch.id);
});
client.on("message", ({ data }) => {
  const msg = reader.readMessage(data);
  console.log(JSON.stringify(defs ? plainStruct(msg, channel.schemaName, defs) : msg));
  const { schema, ...rest } = channel;
  console.log(JSON.stringify({ ...rest, schemaBytes: schema.length }));
  process.exit(0);
});
