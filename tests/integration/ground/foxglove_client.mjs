// An independent Foxglove WebSocket client: Node's built-in WebSocket (undici; Node 20 needs
// --experimental-websocket). Connects with subprotocol foxglove.websocket.v1, subscribes to one
// topic, decodes the first Message Data frame and prints one JSON line about it, then closes.
//   node --experimental-websocket foxglove_client.mjs ws://127.0.0.1:PORT /flydar/map
const [url, topic] = process.argv.slice(2);
const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
ws.binaryType = "arraybuffer";
setTimeout(() => {
  console.log("TIMEOUT");
  process.exit(3);
}, 20000);
ws.onopen = () => console.log(`open protocol=${ws.protocol}`);
ws.onmessage = (event) => {
  if (typeof event.data === "string") {
    const msg = JSON.parse(event.data);
    if (msg.op === "serverInfo") console.log(`serverInfo name=${msg.name}`);
    if (msg.op === "advertise") {
      for (const c of msg.channels) {
        if (c.topic === topic) {
          console.log(`advertised ${c.topic} schemaName=${c.schemaName} encoding=${c.encoding}`);
          JSON.parse(c.schema);  // the schema itself is JSON
          ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: c.id }] }));
        }
      }
    }
    return;
  }
  const view = new DataView(event.data);
  const payload = JSON.parse(new TextDecoder().decode(new Uint8Array(event.data, 13)));
  console.log(
    "data " +
      JSON.stringify({
        opcode: view.getUint8(0),
        subscription: view.getUint32(1, true),
        timestamp_ns: view.getBigUint64(5, true).toString(),
        frame_id: payload.frame_id,
        column_count: payload.column_count,
        data_bytes: payload.data ? Buffer.from(payload.data, "base64").length : undefined,
        ranges: payload.ranges ? payload.ranges.length : undefined,
      }),
  );
  ws.close(1000, "done");
};
ws.onclose = (event) => {
  console.log(`closed code=${event.code}`);
  process.exit(0);
};
ws.onerror = (event) => {
  console.log(`error ${event.message || ""}`);
  process.exit(2);
};
