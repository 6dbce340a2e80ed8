// A recorded flight read back by readers no one here wrote: npm's @mcap/core (the
// indexed reader through the footer, summary and chunk indexes; the stream reader
// record by record, CRCs checked), fzstd for the chunks, and Foxglove's OMG IDL parser
// and CDR deserializer on the schemas the file carries.
//
//   node recording.test.mjs --cinemesh BUILD/bin/cinemesh --out DIR
//
// It flies a short lock-step flight with `cinemesh run` (the recorder on), then checks:
// every channel's schema (omgidl, the project's IDL) and encoding (cdr); the message
// counts per topic against what each node logged it sent; time order; the director's
// cuts decoded from CDR against the master's log; a drone state decoded against its
// channel's partition; the statistics against the messages.

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress } from "fzstd";
import { execFileSync } from "node:child_process";
import { openSync, readSync, fstatSync, readFileSync, readdirSync, rmSync } from "node:fs";
import path from "node:path";
import assert from "node:assert/strict";

const args = process.argv.slice(2);
const option = (name) => {
  const at = args.indexOf(name);
  if (at < 0 || at + 1 >= args.length) throw new Error(`usage: node recording.test.mjs --cinemesh BIN --out DIR (missing ${name})`);
  return args[at + 1];
};
const cinemesh = option("--cinemesh");
const out = option("--out");

const decompressHandlers = { zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))) };

function fileReadable(file) {
  const fd = openSync(file, "r");
  const size = BigInt(fstatSync(fd).size);
  return {
    size: async () => size,
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      readSync(fd, buffer, 0, Number(length), Number(offset));
      return buffer;
    },
  };
}

// What each node logged it wrote: "NAME: samples sent: cinemesh/plan 120, cinemesh/actor 120".
function samplesSent(logs) {
  const sent = {};  // topic -> { node -> count }
  for (const name of readdirSync(logs).filter((f) => f.endsWith(".log"))) {
    for (const line of readFileSync(path.join(logs, name), "utf8").split("\n")) {
      const at = line.indexOf("samples sent: ");
      if (at < 0) continue;
      const node = name.replace(/\.log$/, "");
      for (const entry of line.slice(at + "samples sent: ".length).split(", ")) {
        const [topic, count] = entry.trim().split(" ");
        if (!topic.startsWith("cinemesh/")) continue;
        (sent[topic] ??= {})[node] = Number(count);
      }
    }
  }
  return sent;
}

function check(name, fn) {
  return fn().then(
    () => console.log(`ok - ${name}`),
    (e) => {
      console.log(`not ok - ${name}\n${e.stack}`);
      process.exitCode = 1;
    },
  );
}

rmSync(out, { recursive: true, force: true });
console.log(`flying: ${cinemesh} run --scenario suburban --no-video --out ${out}`);
execFileSync(cinemesh, ["run", "--scenario", "suburban", "--no-video", "--out", out], { stdio: ["ignore", "inherit", "ignore"] });
const file = path.join(out, "flight.mcap");
const reader = await McapIndexedReader.Initialize({ readable: fileReadable(file), decompressHandlers });
const messages = [];
for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(m);
const topicOf = (m) => reader.channelsById.get(m.channelId).topic;
const countBy = (list, key) => list.reduce((counts, m) => ((counts[key(m)] = (counts[key(m)] ?? 0) + 1), counts), {});

await check("every channel has the project's IDL as its omgidl schema and carries CDR", async () => {
  const idl = readFileSync(new URL("../../common/idl/cinemesh_messages.idl", import.meta.url), "utf8");
  assert.ok(reader.channelsById.size >= 10, `${reader.channelsById.size} channels`);
  for (const channel of reader.channelsById.values()) {
    const schema = reader.schemasById.get(channel.schemaId);
    assert.ok(schema, `channel ${channel.topic} has schema ${channel.schemaId}`);
    assert.equal(schema.encoding, "omgidl");
    assert.equal(new TextDecoder().decode(schema.data), idl);
    assert.match(schema.name, /^cinemesh::msg::[A-Za-z]+$/);
    assert.equal(channel.messageEncoding, "cdr");
    assert.ok(channel.metadata.has("partition"), `${channel.topic} names its partition`);
  }
});

await check("the statistics count what the file holds; the stream reader reads it all, CRCs checked", async () => {
  assert.equal(reader.statistics.messageCount, BigInt(messages.length));
  let perChannel = 0n;
  for (const n of reader.statistics.channelMessageCounts.values()) perChannel += n;
  assert.equal(perChannel, BigInt(messages.length));
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(readFileSync(file));
  let streamed = 0, footer = false;
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Message") streamed++;
    if (r.type === "Footer") footer = true;
  }
  assert.ok(stream.done() && footer, "the stream reader reached the footer");
  assert.equal(streamed, messages.length);
});

await check("messages come in time order", async () => {
  for (let i = 1; i < messages.length; i++) assert.ok(messages[i].logTime >= messages[i - 1].logTime, `message ${i}`);
});

await check("per topic, the file holds what the nodes logged they sent", async () => {
  const sent = samplesSent(path.join(out, "logs"));
  const recorded = countBy(messages, topicOf);
  // Every reader of an exclusive-ownership topic takes the strongest live writer's samples:
  // the master's, and after it leaves, a standby's.
  const exclusive = new Set(["cinemesh/plan", "cinemesh/actor", "cinemesh/cut", "cinemesh/settings", "cinemesh/mission"]);
  // Best effort (the camera previews): a loaded machine may drop one on the way, never add one.
  const bestEffort = new Set(["cinemesh/camera", "cinemesh/heartbeat"]);
  for (const [topic, byNode] of Object.entries(sent)) {
    const total = Object.values(byNode).reduce((a, b) => a + b, 0);
    const got = recorded[topic] ?? 0;
    if (exclusive.has(topic)) {
      assert.ok(got >= byNode.master && got <= total, `${topic}: recorded ${got}, the master sent ${byNode.master} (all ${total})`);
    } else if (bestEffort.has(topic)) {
      assert.ok(got <= total && got >= 0.95 * total, `${topic}: recorded ${got}, sent ${total}`);
    } else {
      assert.equal(got, total, `${topic}: recorded ${got}, sent ${JSON.stringify(byNode)}`);
    }
  }
  assert.ok(sent["cinemesh/drone_state"] && sent["cinemesh/plan"], "the nodes logged what they sent");
});

await check("the director's cuts decode from CDR with the IDL, as the master logged them", async () => {
  const schema = [...reader.schemasById.values()].find((s) => s.name === "cinemesh::msg::DirectorCut");
  const definitions = parseIDL(new TextDecoder().decode(schema.data));
  const cuts = new MessageReader("cinemesh::msg::DirectorCut", definitions);
  const decoded = messages.filter((m) => topicOf(m) === "cinemesh/cut").map((m) => cuts.readMessage(m.data));
  const logged = [...readFileSync(path.join(out, "logs", "master.log"), "utf8").matchAll(/master: t ([0-9.]+) s: cut to camera (\d+)/g)];
  assert.ok(logged.length >= 2, `${logged.length} cuts in the master's log`);
  const live = decoded.filter((c) => c.camera >= 0);
  assert.equal(live.length, logged.length);
  live.forEach((c, i) => {
    assert.equal(c.camera, Number(logged[i][2]), `cut ${i}'s camera`);
    assert.ok(Math.abs(c.stamp - Number(logged[i][1])) < 0.01, `cut ${i} at ${c.stamp}, logged ${logged[i][1]}`);
  });
  assert.equal(decoded.at(-1).camera, -1, "the film's end is the last cut");
});

await check("a drone's state decodes to that drone, in its own partition", async () => {
  const schema = [...reader.schemasById.values()].find((s) => s.name === "cinemesh::msg::DroneState");
  const states = new MessageReader("cinemesh::msg::DroneState", parseIDL(new TextDecoder().decode(schema.data)));
  let checked = 0;
  for (const m of messages) {
    const channel = reader.channelsById.get(m.channelId);
    if (channel.topic !== "cinemesh/drone_state") continue;
    const s = states.readMessage(m.data);
    assert.equal(`drone-${s.drone}`, channel.metadata.get("partition"));
    assert.ok(Number.isFinite(s.position.x) && Math.abs(s.position.z) < 100, JSON.stringify(s.position));
    checked++;
  }
  assert.ok(checked > 1000, `${checked} states`);
});
