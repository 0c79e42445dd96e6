// Reads an MCAP file with the MCAP project's own reader (@mcap/core) and decodes every message of
// every channel that has an OMG IDL schema with Foxglove's decoder (@foxglove/omgidl-serialization),
// as Foxglove Studio would. Prints one JSON object: messages and decoded messages per topic, and the
// first decoded sample of each topic. Exits 1 when the file does not read or a message does not decode.
// usage: node validate_mcap.mjs FILE.mcap
import { McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { readFileSync } from "node:fs";

const file = process.argv[2];
const reader = new McapStreamReader();
reader.append(readFileSync(file));
const schemas = new Map(), channels = new Map(), topics = {};
let footer = false;
const text = new TextDecoder();
for (let record; (record = reader.nextRecord()); ) {
  if (record.type === "Schema") {
    schemas.set(record.id, record);
  } else if (record.type === "Channel") {
    let decoder = null;
    const schema = schemas.get(record.schemaId);
    if (schema && schema.encoding === "omgidl") {
      decoder = new MessageReader(schema.name, parseIDL(text.decode(schema.data)));
    }
    channels.set(record.id, { topic: record.topic, encoding: record.messageEncoding, decoder });
    topics[record.topic] ??= { messages: 0, decoded: 0, first: null };
  } else if (record.type === "Message") {
    const ch = channels.get(record.channelId);
    if (!ch) throw new Error(`message on unknown channel ${record.channelId}`);
    const t = topics[ch.topic];
    t.messages++;
    if (ch.decoder && ch.encoding === "cdr") {
      const sample = ch.decoder.readMessage(record.data);
      t.decoded++;
      t.first ??= sample;
    }
  } else if (record.type === "Footer") {
    footer = true;
  }
}
if (!footer || !reader.done()) {
  console.error(`${file}: no footer, or bytes after it`);
  process.exit(1);
}
console.log(JSON.stringify({ file, topics }, (k, v) => (typeof v === "bigint" ? Number(v) : v)));
