// ForceBot browser reference client for forcebot-vr/1, playing the VR engine's part (what Unity does in the paper):
// shows the rig from the URDF in hello with the platforms moving, the avatar's feet in a small terrain world
// (flat ground, a raised tile, stairs, uneven tiles) and a camera following the travel; computes from that world
// each foot's contact and the height under its next landing, and sends them (terrain, contact), with heartbeats
// at 10 Hz; STOP sends a stop. It never commands motion.
// The link runs in a worker (link-worker.js): heartbeats and receipt times do not wait for rendering. Latency: pings
// align the worker's clock to the rig's CLOCK_MONOTONIC; each state's receipt time minus its mono_s is the latency
// from the loop's publish to this browser.
// window.vr exposes what the tests read (counts, latencies, messages sent and received).
import * as THREE from 'three';
import URDFLoader from 'urdf-loader';

const params = new URLSearchParams(location.search);
const token = params.get('token');
const wsUrl = `ws://${location.host}/ws${token ? `?token=${encodeURIComponent(token)}` : ''}`;

// The terrain world along the travel direction (world x, m): tiles [x0, x1) with a height above the flat ground.
// ?world=JSON overrides it (a list of [x0, x1, height_m]).
const world = params.get('world') ? JSON.parse(params.get('world')) : [
  [1.0, 1.6, 0.05],                                   // a raised tile
  [2.4, 2.8, 0.03], [2.8, 3.2, 0.06], [3.2, 3.6, 0.09], // stairs
  [4.2, 4.5, 0.02], [4.5, 4.8, -0.02], [4.8, 5.1, 0.03], // uneven tiles
];
const heightAt = (x) => { for (const [a, b, h] of world) if (x >= a && x < b) return h; return 0; };

const vr = window.vr = {
  connected: false, role: null, hello: null, states: 0, firstStateMs: null, lastStateMs: null,
  rawMs: [], recvMs: [], offsetMs: null, bestRttMs: Infinity, sent: [], received: { hello: [], state: [], error: [], pong: [] },
  lastState: null, xMin: [Infinity, Infinity], xMax: [-Infinity, -Infinity], world,
};

// --- scene ---
const view = document.getElementById('view');
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(innerWidth, innerHeight);
  view.appendChild(renderer.domElement);
} catch (e) {
  vr.webglError = String(e);
}
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1d2229);
const camera = new THREE.PerspectiveCamera(45, innerWidth / innerHeight, 0.05, 50);
scene.add(new THREE.HemisphereLight(0xffffff, 0x445566, 2.0));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(2, 4, 3);
scene.add(sun);
// World group: rig frame (x forward, z up) -> three.js (y up): rotate -90 deg about x.
const rigFrame = new THREE.Group();
rigFrame.rotation.x = -Math.PI / 2;
scene.add(rigFrame);
const worldGroup = new THREE.Group();  // the virtual world, moved by -travel under the rig
rigFrame.add(worldGroup);
let ground0 = 0.1;
function buildWorld() {
  worldGroup.clear();
  const floor = new THREE.Mesh(new THREE.BoxGeometry(40, 1.2, 0.01), new THREE.MeshStandardMaterial({ color: 0x3b4a3b, transparent: true, opacity: 0.45 }));  // the rig shows below
  floor.position.set(18, 0, ground0 - 0.005);
  worldGroup.add(floor);
  for (const [a, b, h] of world) {
    const tile = new THREE.Mesh(new THREE.BoxGeometry(b - a, 1.0, Math.abs(h) + 0.01),
      new THREE.MeshStandardMaterial({ color: h > 0 ? 0x8a7a5a : 0x4a5a7a, transparent: true, opacity: 0.7 }));
    tile.position.set((a + b) / 2, 0, ground0 + h / 2);
    worldGroup.add(tile);
  }
}
const feet = [0x66aaff, 0xffaa66].map((c) => {
  const m = new THREE.Mesh(new THREE.BoxGeometry(0.26, 0.1, 0.06), new THREE.MeshStandardMaterial({ color: c }));
  rigFrame.add(m);
  return m;
});
let robot = null;

let lastRenderMs = 0, renderedSeq = -1;
function render(nowMs) {
  requestAnimationFrame(render);
  const s = vr.lastState;
  if (nowMs - lastRenderMs < 33 || (s && s.seq === renderedSeq)) return;  // at most 30 fps, only what is new
  lastRenderMs = nowMs;
  renderedSeq = s ? s.seq : -1;
  const travel = s ? s.travel_x_m : 0;
  worldGroup.position.set(-travel, 0, s ? -s.travel_z_m : 0);
  camera.position.set(0.2, 1.3, 1.9);
  camera.lookAt(0.1, 0.15, 0);
  if (renderer) renderer.render(scene, camera);
}
requestAnimationFrame(render);

// --- link (in a worker: link-worker.js) ---
const link = new Worker('/link-worker.js');
const $ = (id) => document.getElementById(id);
const send = (msg) => {
  const now = performance.now();
  // The loop time it is sent at (the last state's time plus the time since it arrived), for the tests.
  vr.sendTimes.push(vr.lastState ? vr.lastState.t_s + (now - vr.lastStateMs) / 1000 : null);
  link.postMessage({ cmd: 'send', msg });
};
document.getElementById('stop').onclick = () => send({ type: 'stop', reason: 'operator pressed STOP' });
vr.sendTimes = [];
const keep = (type, msg) => { const l = vr.received[type]; if (l && l.length < 20) l.push(msg); };
link.onmessage = (ev) => {
  const e = ev.data;
  if (e.kind === 'open') { vr.connected = true; $('conn').textContent = 'connected'; return; }
  if (e.kind === 'close') { vr.connected = false; vr.closeCode = e.code; $('conn').textContent = 'disconnected'; return; }
  if (e.kind === 'sent') {
    // terrain / contact / stop carry the loop time the page sent them at; heartbeats and pings come from the worker
    const own = e.msg.type === 'terrain' || e.msg.type === 'contact' || e.msg.type === 'stop';
    vr.sent.push({ msg: e.msg, loop_t_s: own ? vr.sendTimes.shift() : null });
    return;
  }
  const msg = e.msg;
  keep(msg.type, msg);
  vr.bestRttMs = e.bestRttMs;
  vr.offsetMs = e.offsetMs;
  if (msg.type === 'hello') onHello(msg);
  else if (msg.type === 'state') { vr.recvMs.push(e.recvMs); onState(msg, performance.now(), e.rawMs); }
  else if (msg.type === 'error') console.warn('forcebot-vr error:', msg.message);
};
link.postMessage({ cmd: 'connect', url: wsUrl });

function onHello(h) {
  vr.hello = { rate_hz: h.rate_hz, role: h.role, rig: h.rig };
  vr.role = h.role;
  $('role').textContent = `(${h.role}, ${h.rate_hz} Hz)`;
  ground0 = h.rig.workspace.ground_z_m;
  buildWorld();
  robot = new URDFLoader().parse(h.urdf);
  rigFrame.add(robot);
  vr.urdfJoints = Object.keys(robot.joints);
}

const sentHeight = [null, null];
const sentContact = [null, null];
// Latencies with the best clock offset known now (the offset of an early, slower ping would bias them).
vr.latencies = () => (vr.offsetMs === null ? [] : vr.rawMs.map((r) => r + vr.offsetMs));
function onState(s, now, rawMs) {
  vr.states++;
  if (vr.firstStateMs === null) vr.firstStateMs = now;
  vr.lastStateMs = now;
  vr.lastState = s;
  vr.rawMs.push(rawMs);
  const names = ['right', 'left'];
  names.forEach((name, i) => {
    const f = s.feet[name];
    vr.xMin[i] = Math.min(vr.xMin[i], f.x_m);
    vr.xMax[i] = Math.max(vr.xMax[i], f.x_m);
    if (robot) { robot.setJointValue(`${name}_x`, f.x_m); robot.setJointValue(`${name}_z`, f.z_m); }
    feet[i].position.set(f.x_m, (i === 0 ? -0.15 : 0.15), f.z_m + 0.03);
    // The VR engine's part: the height under where this foot is (in swing: where it will land) and its contact.
    const xw = s.travel_x_m + f.x_m;
    const h = Math.round(heightAt(xw) * 1000) / 1000;
    if (vr.role === 'controller' && f.phase === 'swing' && h !== sentHeight[i]) {
      send({ type: 'terrain', foot: name, step_height_m: h });
      sentHeight[i] = h;
    }
    const contact = f.z_m - (ground0 + heightAt(xw)) < 0.01;
    if (vr.role === 'controller' && contact !== sentContact[i]) {
      send({ type: 'contact', foot: name, contact, t_s: now / 1000 });
      sentContact[i] = contact;
    }
    $(`${name[0]}_phase`).textContent = f.phase;
    $(`${name[0]}_force`).textContent =
      `x ${f.x_m.toFixed(3)} m z ${f.z_m.toFixed(3)} m  f ${(f.fx_N ?? NaN).toFixed(1)} / ${(f.fz_N ?? NaN).toFixed(1)} N`;
  });
  $('t').textContent = `${s.t_s.toFixed(2)} s`;
  const span = (vr.lastStateMs - vr.firstStateMs) / 1000;
  if (span > 0) $('rate').textContent = `${((vr.states - 1) / span).toFixed(1)} Hz`;
  $('speed').textContent = `${s.walk_speed_mps.toFixed(2)} m/s`;
  $('travel').textContent = `${s.travel_x_m.toFixed(2)} m, ${s.travel_z_m.toFixed(3)} m`;
  $('terrain').textContent = `next: right ${sentHeight[0] ?? '-'} m, left ${sentHeight[1] ?? '-'} m`;
  if (vr.offsetMs !== null && vr.states % 30 === 0) {
    const l = vr.latencies();
    const sorted = [...l].sort((a, b) => a - b);
    $('latency').textContent = `median ${sorted[Math.floor(sorted.length / 2)].toFixed(2)} ms, ` +
      `p99 ${sorted[Math.floor(sorted.length * 0.99)].toFixed(2)} ms (n ${sorted.length})`;
  }
  $('fault').textContent = s.fault ?? 'none';
  $('fault').className = s.fault ? 'fault' : 'ok';
}
