// A plaza run's replay.html (issue 19) in headless Chromium: the recorded
// crowd's persons come and go, and at every tick looked at the page draws
// exactly the persons that trajectory.csv has in the scene, where it has
// them; an absent person is drawn nowhere.
//
//   STRATA_RUN_DIR=<a plaza run folder> node crowd.test.mjs
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launch, open } from './browser_harness.mjs';

const runDir = process.env.STRATA_RUN_DIR;
if (!runDir) throw new Error('STRATA_RUN_DIR must name a run folder (strata run --out DIR)');

// trajectory.csv: the present persons' positions of each row (away: empty x, y).
const lines = fs.readFileSync(path.join(runDir, 'trajectory.csv'), 'utf8').trim().split('\n');
const head = lines[0].split(',');
const rows = lines.slice(1).map((line) => {
  const f = line.split(',');
  const persons = [];
  for (let i = 6; i + 2 < head.length; i += 3) {
    if (f[i + 2] !== 'away') persons.push({ x: Number(f[i]), y: Number(f[i + 1]) });
  }
  return { t: Number(f[0]), persons };
});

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

test('persons come and go in the run', () => {
  const counts = rows.map((r) => r.persons.length);
  assert.ok(head.length > 6 + 3 * 10, 'a crowd of more than ten persons');
  assert.ok(Math.max(...counts) > Math.min(...counts), 'the number in the scene changes');
  assert.ok(Math.max(...counts) < (head.length - 6) / 3, 'never all of them at once');
});

test('every tick looked at draws the persons in the scene, and only them', async () => {
  const page = opened.page;
  const step = Math.max(1, Math.floor(rows.length / 40));
  for (let k = 0; k < rows.length; k += step) {
    const row = rows[k];
    await page.evaluate((t) => {
      const slider = document.getElementById('slider');
      slider.value = String(window.strataReplay.tickAt(t));
      slider.dispatchEvent(new Event('input'));
    }, row.t);
    const s = await page.evaluate(() => window.strataReplay.state());
    assert.ok(Math.abs(s.time_s - row.t) < 1e-6, `at ${s.time_s} s, not ${row.t} s`);
    assert.equal(s.persons.length, row.persons.length, `persons drawn at ${row.t} s`);
    for (const p of row.persons) {
      const near = s.persons.some((d) => Math.hypot(d.x - p.x, d.y - p.y) < 0.01);  // the page keeps 0.01 m
      assert.ok(near, `no person drawn at (${p.x}, ${p.y}) at ${row.t} s`);
    }
  }
  assert.deepEqual(opened.problems.errors, [], 'page errors');
  assert.deepEqual(opened.problems.console, [], 'console errors');
});
