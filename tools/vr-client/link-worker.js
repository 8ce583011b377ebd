// The forcebot-vr/1 link of the browser client, in a Web Worker so that rendering on the page's main thread can
// never delay a heartbeat or a receipt time: it owns the WebSocket, sends heartbeats (10 Hz, controller only) and
// pings (5 Hz), aligns its clock to the rig's CLOCK_MONOTONIC from the least-delayed ping (offset = server time -
// (send time + rtt / 2)), stamps each state's receipt (receipt - mono_s; the latency once the best offset is added) and forwards every message to the
// page. The page sends terrain, contact and stop through it.
let ws = null, role = null, bestRtt = Infinity, offset = null, pongs = 0, pingId = 0;
const send = (msg) => {
  if (!ws || ws.readyState !== WebSocket.OPEN) return;
  ws.send(JSON.stringify(msg));
  postMessage({ kind: 'sent', msg });
};
onmessage = (ev) => {
  const m = ev.data;
  if (m.cmd === 'connect') connect(m.url);
  else if (m.cmd === 'send') send(m.msg);
};
function connect(url) {
  ws = new WebSocket(url);
  ws.onopen = () => postMessage({ kind: 'open' });
  ws.onclose = (e) => postMessage({ kind: 'close', code: e.code, reason: e.reason });
  ws.onmessage = (ev) => {
    const now = performance.now();
    const msg = JSON.parse(ev.data);
    let rawMs = null;
    if (msg.type === 'hello') role = msg.role;
    else if (msg.type === 'pong') {
      const rtt = now - msg.client_t_ms;
      if (rtt < bestRtt) { bestRtt = rtt; offset = msg.server_mono_s * 1000 - (msg.client_t_ms + rtt / 2); }
      pongs++;
    } else if (msg.type === 'state') {
      rawMs = now - msg.mono_s * 1000;  // latency = raw + offset (the page applies the best offset known)
    }
    postMessage({ kind: 'message', msg, rawMs, recvMs: now, offsetMs: pongs >= 5 ? offset : null, bestRttMs: bestRtt });
  };
  setInterval(() => send({ type: 'ping', id: ++pingId, client_t_ms: performance.now() }), 200);
  setInterval(() => { if (role === 'controller') send({ type: 'heartbeat' }); }, 100);
}
