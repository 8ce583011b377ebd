// The link's latency in Chromium without the page's rendering (a diagnostic figure, not a test): starts
// `forcebot rig --backend sim --vr-listen 127.0.0.1:0` (subject01 at 0.4 m/s) for SECONDS of loop time, runs only
// the client's link worker (link-worker.js, served by the rig) on a page that draws nothing, and prints the latency
// from the loop's publish to the worker's receipt (ping-aligned clock, as the browser test): median, p99, max.
// Beside the browser test's figure it separates the link's own latency from the cost of rendering on the machine.
//   FORCEBOT=build/forcebot node tools/vr-client/test/worker_latency.mjs [SECONDS=30] [OUT=folder]
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { chromiumArgs, quantile, waitForFile } from './browser.mjs';

const seconds = Number(process.argv[2] || 30);
const out = process.argv[3] || mkdtempSync(join(tmpdir(), 'vr-worker-'));
if (!(seconds >= 5)) throw new Error(`SECONDS: ${process.argv[2]} is not a number of seconds >= 5`);
const userDataDir = mkdtempSync(join(tmpdir(), 'vr-chromium-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: '/usr/bin/chromium', headless: true, args: chromiumArgs,
});
const rig = spawn(process.env.FORCEBOT, ['rig', '--backend', 'sim', '--vr-listen', '127.0.0.1:0', '--time-scale', '2.8',
  '--cycles', String(Math.max(6, Math.ceil(seconds / 3))), '--duration', String(seconds), '--out', out, '--no-report'],
{ stdio: 'ignore' });
const rigExit = new Promise((resolve) => rig.on('exit', resolve));
try {
  const info = await waitForFile(join(out, 'vr.json'), 20000);
  const page = context.pages()[0] || await context.newPage();
  await page.goto(`${info.page}rig.urdf`);  // same origin as the worker, nothing drawn
  await page.evaluate(() => {
    window.raw = [];
    window.offset = null;
    const w = new Worker('/link-worker.js');
    w.onmessage = (e) => {
      const m = e.data;
      if (m.kind !== 'message' || m.msg.type !== 'state') return;
      window.raw.push(m.rawMs);
      if (m.offsetMs !== null) window.offset = m.offsetMs;
    };
    w.postMessage({ cmd: 'connect', url: `ws://${location.host}/ws` });
  });
  await rigExit;
  const { raw, offset } = await page.evaluate(() => ({ raw: window.raw, offset: window.offset }));
  if (offset === null || raw.length < 10) throw new Error(`too few states (${raw.length}) or no clock alignment`);
  const lat = raw.map((r) => r + offset);
  console.log(`link worker alone, 90 Hz: latency median ${quantile(lat, 0.5).toFixed(2)} ms, p99 ` +
    `${quantile(lat, 0.99).toFixed(2)} ms, max ${Math.max(...lat).toFixed(2)} ms (n ${lat.length}); load average ` +
    readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' '));
} finally {
  await context.close();
  if (rig.exitCode === null) rig.kill('SIGTERM');
  rmSync(userDataDir, { recursive: true, force: true });
}
