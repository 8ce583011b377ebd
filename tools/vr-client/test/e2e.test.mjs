// End-to-end test of the VR link in real Chromium (Debian's /usr/bin/chromium driven by playwright-core):
// starts `forcebot rig --backend sim --vr-listen 127.0.0.1:0` on subject01 slowed to 0.4 m/s, opens the reference
// client served by the rig, and checks: state arrives at the hello's rate (90 Hz), the platforms move, every message
// either way validates against the JSON Schemas, the latency from the loop's publish to the browser (ping-aligned
// clock) is measured (median, p99; the goal is p99 under one 90 Hz frame, 11.1 ms, reported with the machine's load,
// not asserted) and the alignment is sane, and the page's terrain is realised: every landing
// of a foot happens at the height the page last sent for that foot (replay.json's steps, and log.csv's mid-stance
// platform height), including landings on the raised tile. Keeps a screenshot and the figures in its output folder.
// Run by ctest (vr_browser_e2e) with FORCEBOT=path/to/forcebot OUT=folder; VR_E2E_SECONDS=S runs the rig for S s
// of loop time instead of 14 (a longer latency figure, README "Tests and figures").
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { chromiumArgs, quantile, sleep, waitForFile } from './browser.mjs';
import { loadSchemas } from './schemas.mjs';

const forcebot = process.env.FORCEBOT;
const out = process.env.OUT || mkdtempSync(join(tmpdir(), 'vr-e2e-'));

const duration = Number(process.env.VR_E2E_SECONDS || 14);  // loop time; the slowed gait cycle is 3.5 s

test('browser client against rig --backend sim', { timeout: 76000 + 1000 * duration }, async () => {
  assert.ok(duration >= 14, `VR_E2E_SECONDS: ${process.env.VR_E2E_SECONDS} is not a number of seconds >= 14`);
  assert.ok(forcebot && existsSync(forcebot), 'FORCEBOT must name the built forcebot binary');
  rmSync(out, { recursive: true, force: true });
  mkdirSync(out, { recursive: true });
  // Chromium first (its start-up takes seconds on a loaded machine), then the rig, then the page.
  const userDataDir = mkdtempSync(join(tmpdir(), 'vr-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: '/usr/bin/chromium', headless: true, args: chromiumArgs, viewport: { width: 960, height: 600 },
  });
  const rig = spawn(forcebot, ['rig', '--backend', 'sim', '--vr-listen', '127.0.0.1:0', '--time-scale', '2.8',
    '--cycles', String(Math.max(6, Math.ceil(duration / 3))), '--duration', String(duration), '--out', out, '--no-report'], { stdio: ['ignore', 'pipe', 'pipe'] });
  let rigOut = '';
  rig.stdout.on('data', (d) => { rigOut += d; });
  rig.stderr.on('data', (d) => { rigOut += d; });
  const rigExit = new Promise((resolve) => rig.on('exit', (code) => resolve(code)));
  try {
    const info = await waitForFile(join(out, 'vr.json'), 20000);
    assert.equal(info.protocol, 'forcebot-vr/1');
    const page = context.pages()[0] || await context.newPage();
    const world = [[0.8, 2.6, 0.05], [3.6, 4.4, 0.03]];  // a raised tile, then a lower one (m above the ground)
    await page.goto(`${info.page}?world=${encodeURIComponent(JSON.stringify(world))}`);
    await page.waitForFunction(() => window.vr && window.vr.states > 10, null, { timeout: 10000 });
    const hello = await page.evaluate(() => window.vr.hello);
    assert.equal(hello.role, 'controller');
    await sleep(5000);
    await page.screenshot({ path: join(out, 'vr-client.png') });
    const moved = await page.evaluate(() => window.vr.xMax.map((x, i) => x - window.vr.xMin[i]));
    assert.ok(moved[0] > 0.2 && moved[1] > 0.2, `platforms moved ${moved.map((m) => m.toFixed(3))} m in x`);
    const code = await rigExit;
    writeFileSync(join(out, 'rig.txt'), rigOut);
    assert.equal(code, 0, `rig exit ${code}:\n${rigOut}`);
    const vr = await page.evaluate(() => { const { latencies, ...rest } = window.vr; return { ...rest, latenciesMs: latencies() }; });
    // The state rate: states received by the browser's link over its whole run (its receipt clock).
    const rate = (vr.recvMs.length - 1) / ((vr.recvMs[vr.recvMs.length - 1] - vr.recvMs[0]) / 1000);
    assert.ok(Math.abs(rate - hello.rate_hz) < 0.1 * hello.rate_hz, `state rate ${rate.toFixed(1)} Hz, set ${hello.rate_hz} Hz`);
    writeFileSync(join(out, 'page_sent.json'), JSON.stringify(vr.sent.filter((x) => x.msg.type !== 'ping' && x.msg.type !== 'heartbeat'), null, 1));

    // Every message both ways against the schemas.
    const { validate } = loadSchemas();
    for (const [type, list] of Object.entries(vr.received)) for (const m of list) {
      const r = validate(m);
      assert.ok(r.ok, `received ${type}: ${r.why}`);
    }
    for (const s of vr.sent) assert.ok(validate(s.msg).ok, `sent ${JSON.stringify(s.msg)}: ${validate(s.msg).why}`);
    assert.equal(vr.received.error.length, 0, `errors: ${JSON.stringify(vr.received.error)}`);

    // Latency, loop publish -> page receipt.
    const lat = vr.latenciesMs;
    const figures = { client: 'chromium', rate_hz: hello.rate_hz, state_rate_hz: rate, latency_ms: {
      median: quantile(lat, 0.5), p99: quantile(lat, 0.99), max: Math.max(...lat), n: lat.length }, best_rtt_ms: vr.bestRttMs };
    assert.ok(lat.length > 500, `latencies measured: ${lat.length}`);
    // A figure, not a timed assertion (speed is measured, not asserted): what is asserted is that the clock
    // alignment holds, i.e. no state arrives before it was published by more than the alignment's uncertainty
    // (half the best round trip).
    figures.latency_ms.min = Math.min(...lat);
    assert.ok(figures.latency_ms.min > -(vr.bestRttMs / 2 + 0.2), `clock alignment: min latency ${figures.latency_ms.min} ms, best rtt ${vr.bestRttMs} ms`);
    figures.load_average = readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).map(Number);

    // The terrain realised: each landing at the height the loop last took for that foot before it (vr_inputs.csv,
    // the loop's own record, at loop time), which is a height the page sent for that foot; raised tile included.
    const replay = JSON.parse(readFileSync(join(out, 'replay.json'), 'utf8'));
    const log = readFileSync(join(out, 'log.csv'), 'utf8').trim().split('\n').map((l) => l.split(','));
    const col = Object.fromEntries(log[0].map((n, i) => [n, i]));
    const ground0 = hello.rig.workspace.ground_z_m;
    const terrain = vr.sent.filter((s) => s.msg.type === 'terrain');
    const taken = readFileSync(join(out, 'vr_inputs.csv'), 'utf8').trim().split('\n').slice(1).map((l) => l.split(','))
      .filter((r) => r[1] === 'step_height_m').map((r) => ({ t_s: Number(r[0]), foot: r[2], h: Number(r[3]) }));
    const pageSent = (foot) => new Set(terrain.filter((s) => s.msg.foot === foot).map((s) => s.msg.step_height_m));
    let checked = 0, raised = 0;
    for (const step of replay.steps) {
      const before = taken.filter((x) => x.foot === step.foot && x.t_s < step.t_s);
      if (!before.length) continue;
      const h = before[before.length - 1].h;
      assert.ok(pageSent(step.foot).has(h), `${step.foot}: the loop took ${h} m, which the page never sent`);
      assert.ok(Math.abs(step.ground_z_m - (ground0 + h)) < 1e-6, `${step.foot} landing at ${step.t_s} s: ground ${step.ground_z_m} m, the loop took ${h} m at ${before[before.length - 1].t_s} s`);
      // log.csv: the platform's height over the middle third of that stance.
      const p = step.foot === 'right' ? 'r_' : 'l_';
      const i0 = log.findIndex((r, i) => i > 0 && Math.abs(Number(r[col.t_s]) - step.t_s) < 5e-4);
      let e = i0;
      while (e < log.length && log[e][col[`${p}phase`]] === '1') e++;
      const a = i0 + Math.floor((e - i0) / 3), b = i0 + Math.floor(2 * (e - i0) / 3);
      let z = 0;
      for (let k = a; k < b; k++) z += Number(log[k][col[`${p}z_m`]]);
      z /= (b - a);
      assert.ok(Math.abs(z - (ground0 + h)) < 0.005, `${step.foot} stance at ${step.t_s} s: platform ${z.toFixed(4)} m, terrain ${ground0 + h} m`);
      checked++;
      if (h === 0.05) raised++;
    }
    assert.ok(checked >= 4 && raised >= 1, `landings checked ${checked}, on the raised tile ${raised}`);
    figures.landings_checked = checked;
    figures.landings_on_raised_tile = raised;
    figures.states_received = vr.recvMs.length;
    writeFileSync(join(out, 'browser_latency.json'), JSON.stringify(figures, null, 2) + '\n');
    writeFileSync(join(out, 'browser_latencies_ms.json'), JSON.stringify(vr.recvMs.slice(-lat.length).map((r, i) => [r, lat[i]])) + '\n');
    console.log(`browser: state ${rate.toFixed(1)} Hz; latency median ${figures.latency_ms.median.toFixed(2)} ms, ` +
      `p99 ${figures.latency_ms.p99.toFixed(2)} ms (n ${lat.length}); landings checked ${checked}, raised ${raised}; ` +
      `screenshot ${join(out, 'vr-client.png')}`);
  } finally {
    await context.close();
    if (rig.exitCode === null) rig.kill('SIGTERM');
    rmSync(userDataDir, { recursive: true, force: true });
  }
});

// vr-play: the log the test above recorded, streamed back over the link for review. The page is a viewer: the
// platforms move as recorded, its STOP is refused with an error naming the role, and the run ends cleanly with
// its --out folder committed (manifest.json complete).
test('vr-play streams a recorded rig log to a viewer', { timeout: 60000 }, async () => {
  const log = join(out, 'log.csv');
  assert.ok(existsSync(log), `${log}: the rig test's log is needed`);
  const playOut = join(out, 'vr-play');
  const userDataDir = mkdtempSync(join(tmpdir(), 'vr-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: '/usr/bin/chromium', headless: true, args: chromiumArgs, viewport: { width: 640, height: 400 },
  });
  const play = spawn(forcebot, ['vr-play', '--log', log, '--vr-listen', '127.0.0.1:0', '--speed', '2', '--out', playOut],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let playOutText = '';
  play.stdout.on('data', (d) => { playOutText += d; });
  play.stderr.on('data', (d) => { playOutText += d; });
  const playExit = new Promise((resolve) => play.on('exit', (code) => resolve(code)));
  try {
    const info = await waitForFile(join(playOut, 'vr.json'), 20000);
    const page = context.pages()[0] || await context.newPage();
    await page.goto(info.page);
    await page.waitForFunction(() => window.vr && window.vr.states > 10, null, { timeout: 10000 });
    assert.equal(await page.evaluate(() => window.vr.hello.role), 'viewer');
    await sleep(2000);
    const moved = await page.evaluate(() => window.vr.xMax.map((x, i) => x - window.vr.xMin[i]));
    assert.ok(moved[0] > 0.1 && moved[1] > 0.1, `platforms moved ${moved.map((m) => m.toFixed(3))} m in x`);
    await page.click('#stop');
    await page.waitForFunction(() => window.vr.received.error.length > 0, null, { timeout: 5000 });
    const err = await page.evaluate(() => window.vr.received.error[0].message);
    assert.match(err, /viewer/, `the viewer's stop: ${err}`);
    const code = await playExit;
    assert.equal(code, 0, `vr-play exit ${code}:\n${playOutText}`);
    const manifest = JSON.parse(readFileSync(join(playOut, 'manifest.json'), 'utf8'));
    assert.equal(manifest.status, 'complete');
    const counts = JSON.parse(readFileSync(join(playOut, 'vr.json'), 'utf8')).counts;
    assert.equal(counts.inputs_to_loop, 0, 'nothing a viewer sends reaches the loop');
  } finally {
    await context.close();
    if (play.exitCode === null) play.kill('SIGTERM');
    rmSync(userDataDir, { recursive: true, force: true });
  }
});
