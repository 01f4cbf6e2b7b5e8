// The kitchen's replay.html in headless Chromium: opened from file://, no
// console error and no request; the map is drawn; seeking to the first
// `handle` tick shows `handle` in the panel and draws the robot's disc where
// trajectory.csv has it; space starts playback; a screenshot has the
// viewport's size and is not blank. Prints the first paint time.
//
//   STRATA_RUN_DIR=<a kitchen run folder> node replay.test.mjs
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launch, open, readPng, colourStats } from './browser_harness.mjs';

const runDir = process.env.STRATA_RUN_DIR;
if (!runDir) throw new Error('STRATA_RUN_DIR must name a run folder (strata run --out DIR)');
const screenshot = process.env.STRATA_SCREENSHOT || path.join(runDir, 'replay-test.png');
const run = JSON.parse(fs.readFileSync(path.join(runDir, 'run.json'), 'utf8'));

// trajectory.csv: the pose at each time (rows at t_k, 3 decimals).
function poseAt(t) {
  const lines = fs.readFileSync(path.join(runDir, 'trajectory.csv'), 'utf8').trim().split('\n');
  const head = lines[0].split(',');
  const [it, ix, iy] = ['t', 'robot_x', 'robot_y'].map((k) => head.indexOf(k));
  for (const line of lines.slice(1)) {
    const f = line.split(',');
    if (Math.abs(Number(f[it]) - t) < 5e-4) return { x: Number(f[ix]), y: Number(f[iy]) };
  }
  throw new Error(`trajectory.csv has no row at t = ${t}`);
}

let session;
let opened;
before(async () => {
  session = await launch();
  opened = await open(session.browser, path.join(runDir, 'replay.html'));
  await opened.page.waitForFunction(() => window.strataReplay !== undefined, { timeout: 10000 });
});
after(async () => {
  if (session) await session.close();
});

test('opens with no console error and no request', async () => {
  const paint = await opened.page.evaluate(() => {
    const fcp = performance.getEntriesByName('first-contentful-paint')[0];
    return { hook: window.strataReplay.firstPaintMs, fcp: fcp ? fcp.startTime : null };
  });
  console.log(`first paint: ${paint.hook.toFixed(0)} ms after navigation start (first contentful paint ${paint.fcp === null ? 'n/a' : paint.fcp.toFixed(0) + ' ms'}; target <= 1000 ms)`);
  assert.deepEqual(opened.problems.errors, [], 'page errors');
  assert.deepEqual(opened.problems.console, [], 'console errors');
  assert.deepEqual(opened.problems.requests, [], 'requests besides the page itself');
  assert.deepEqual(opened.problems.failed, [], 'failed requests');
});

test('the map canvas is not blank', async () => {
  const stats = await opened.page.evaluate(() => {
    const c = document.getElementById('map');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = ((d[i] >> 4) << 8) | ((d[i + 1] >> 4) << 4) | (d[i + 2] >> 4);
      counts.set(k, (counts.get(k) || 0) + 1);
    }
    let top = 0;
    for (const v of counts.values()) top = Math.max(top, v);
    return { width: c.width, height: c.height, colours: counts.size, dominant: top / (d.length / 4) };
  });
  assert.ok(stats.width > 200 && stats.height > 200, `canvas ${stats.width}x${stats.height}`);
  assert.ok(stats.colours >= 8, `only ${stats.colours} colours on the map canvas`);
  assert.ok(stats.dominant < 0.9, `one colour covers ${(100 * stats.dominant).toFixed(0)} % of the canvas`);
});

test('seeking to the first handle tick shows handle and the robot where the trace has it', async () => {
  const sw = run.mode_switches.find((s) => s.to === 'handle');
  assert.ok(sw, 'the kitchen run has a handle mode');
  const page = opened.page;
  await page.evaluate((t) => {
    const slider = document.getElementById('slider');
    slider.value = String(window.strataReplay.tickAt(t));
    slider.dispatchEvent(new Event('input'));
  }, sw.time_s);
  const s = await page.evaluate(() => window.strataReplay.state());
  assert.ok(Math.abs(s.time_s - sw.time_s) < 1e-6, `at ${s.time_s} s, not ${sw.time_s} s`);
  assert.equal(s.mode, 'handle');
  const panel = await page.$eval('#panel-mode', (e) => e.textContent);
  assert.equal(panel, 'handle');
  const pose = poseAt(sw.time_s);
  const off = Math.hypot(s.robot.x - pose.x, s.robot.y - pose.y);
  assert.ok(off <= 0.1, `robot disc ${off.toFixed(3)} m from the trace's pose`);
  // And the disc is on the canvas there: most points of a ring at 60 % of
  // the radius have the robot's colour (blue in z1, orange in z2).
  const ring = await page.evaluate((loc) => {
    const c = document.getElementById('map');
    const g = c.getContext('2d');
    const st = window.strataReplay.state();
    const dpr = window.devicePixelRatio || 1;
    const [ex, ey] = window.strataReplay.toCanvas(st.robot.x + st.robot.radius_m * 0.6, st.robot.y);
    const rpx = Math.hypot(ex - st.robot.canvasX, ey - st.robot.canvasY);
    let hits = 0;
    for (let i = 0; i < 16; ++i) {
      const a = (2 * Math.PI * i) / 16;
      const x = Math.round((st.robot.canvasX + rpx * Math.cos(a)) * dpr);
      const y = Math.round((st.robot.canvasY + rpx * Math.sin(a)) * dpr);
      const [r, gr, b] = g.getImageData(x, y, 1, 1).data;
      if (loc === 'z1' ? b > r + 40 && b > gr : r > b + 40 && gr > b) ++hits;
    }
    return hits;
  }, s.robot.location);
  assert.ok(ring >= 10, `only ${ring} of 16 points around the robot have its colour`);
});

test('space starts playback', async () => {
  const page = opened.page;
  const before = await page.evaluate(() => window.strataReplay.state());
  assert.equal(before.playing, false);
  await page.focus('body');
  await page.keyboard.press('Space');
  const playing = await page.evaluate(() => window.strataReplay.state().playing);
  assert.equal(playing, true);
  await page.waitForFunction((k) => window.strataReplay.state().tick > k, { timeout: 5000 }, before.tick);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.strataReplay.state().playing), false);
});

test('a screenshot has the viewport size and is not blank', async () => {
  await opened.page.screenshot({ path: screenshot });
  const img = readPng(screenshot);
  assert.equal(img.width, 1280);
  assert.equal(img.height, 800);
  const size = fs.statSync(screenshot).size;
  assert.ok(size > 20000, `screenshot is ${size} bytes`);
  const stats = colourStats(img);
  assert.ok(stats.colours >= 16, `screenshot has ${stats.colours} colours`);
  assert.ok(stats.dominantShare < 0.85, `one colour covers ${(100 * stats.dominantShare).toFixed(0)} %`);
  console.log(`screenshot: ${screenshot} (${size} bytes, ${stats.colours} colours)`);
  assert.deepEqual(opened.problems.console, [], 'console errors while playing');
  assert.deepEqual(opened.problems.requests, [], 'requests while playing');
});
