// What the browser tests share: Debian's Chromium's flags for a headless run here, waiting for a JSON file the rig
// writes (vr.json), and quantiles.
import { existsSync, readFileSync } from 'node:fs';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export const chromiumArgs = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader'];

export async function waitForFile(path, ms) {
  for (const end = Date.now() + ms; Date.now() < end; await sleep(50)) if (existsSync(path)) {
    try { return JSON.parse(readFileSync(path, 'utf8')); } catch { /* being written */ }
  }
  throw new Error(`${path} did not appear in ${ms} ms`);
}

// The q-quantile of xs (the sample at floor(q n) of the sorted values).
export const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
