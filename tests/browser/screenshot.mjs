// A screenshot of a run's replay.html in headless Chromium, at a given time
// or, by default, at the tick where a person first forced a replan.
//
//   node tests/browser/screenshot.mjs RUN_DIR OUT.png [--time T] [--width W --height H]
import fs from 'node:fs';
import path from 'node:path';
import { launch, open } from './browser_harness.mjs';

const args = process.argv.slice(2);
const flag = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args.splice(i, 2)[1] : fallback;
};
const time = flag('--time', null);
const width = Number(flag('--width', '1400'));
const height = Number(flag('--height', '860'));
const [runDir, out] = args;
if (!runDir || !out) {
  console.error('usage: node screenshot.mjs RUN_DIR OUT.png [--time T] [--width W --height H]');
  process.exit(2);
}

// The first replan a person forced: one answering an MPC solve that a
// person made infeasible, or the replan on resuming after the robot yielded
// to a person (switched to yield by person_threat).
function personReplanTime(run) {
  for (const p of run.plans) {
    if (p.trigger === 'mpc_infeasible') {
      const cause = run.mpc_solves.filter((m) => m.time_s <= p.time_s && m.status === 'infeasible').pop();
      if (cause && cause.cause === 'person') return p.time_s;
    } else if (p.trigger === 'resume') {
      const entered = run.mode_switches.filter((s) => s.time_s <= p.time_s && s.to === 'yield').pop();
      if (entered && /person_threat/.test(entered.predicate)) return p.time_s;
    }
  }
  return null;
}

const run = JSON.parse(fs.readFileSync(path.join(runDir, 'run.json'), 'utf8'));
const t = time !== null ? Number(time) : personReplanTime(run);
if (t === null) {
  console.error(`${runDir}: no replan forced by a person; give --time`);
  process.exit(1);
}
const { browser, close } = await launch();
try {
  const { page, problems } = await open(browser, path.join(runDir, 'replay.html'));
  await page.setViewport({ width, height, deviceScaleFactor: 1 });
  await page.waitForFunction(() => window.strataReplay !== undefined);
  await page.evaluate((s) => {
    const slider = document.getElementById('slider');
    slider.value = String(window.strataReplay.tickAt(s));
    slider.dispatchEvent(new Event('input'));
  }, t);
  await page.screenshot({ path: out });
  const problemsFound = [...problems.errors, ...problems.console, ...problems.requests];
  if (problemsFound.length) throw new Error(`page problems: ${problemsFound.join('; ')}`);
  console.log(`${out}: replay at t = ${t.toFixed(1)} s`);
} finally {
  await close();
}
