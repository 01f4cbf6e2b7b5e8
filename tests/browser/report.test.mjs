// A campaign's report.html in headless Chromium: no console error and no
// request; the metrics table has a row per scenario and the campaign's
// metrics as columns; the success strip has a cell per mission, each linking
// to a replay.html that exists and opens.
//
//   STRATA_CAMPAIGN_DIR=<strata campaign --out DIR> STRATA_CAMPAIGN_SEEDS=N node report.test.mjs
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launch, open } from './browser_harness.mjs';

const dir = process.env.STRATA_CAMPAIGN_DIR;
if (!dir) throw new Error('STRATA_CAMPAIGN_DIR must name a campaign folder (strata campaign --out DIR)');
const seeds = Number(process.env.STRATA_CAMPAIGN_SEEDS || '0');

let session;
let opened;
before(async () => {
  session = await launch();
  opened = await open(session.browser, path.join(dir, 'report.html'));
  await opened.page.waitForFunction(() => window.strataReport !== undefined, { timeout: 10000 });
});
after(async () => {
  if (session) await session.close();
});

test('opens with no console error and no request', () => {
  assert.deepEqual(opened.problems.errors, []);
  assert.deepEqual(opened.problems.console, []);
  assert.deepEqual(opened.problems.requests, []);
});

test('the metrics table has the campaign metrics', async () => {
  const table = await opened.page.evaluate(() => {
    const t = document.getElementById('metrics');
    return {
      head: [...t.querySelectorAll('thead th')].map((e) => e.textContent),
      rows: [...t.querySelectorAll('tbody tr')].map((r) => [...r.cells].map((c) => c.textContent)),
    };
  });
  assert.equal(table.head[0], 'scenario');
  for (const k of ['success_rate', 'collisions', 'min_clearance_m']) {
    assert.ok(table.head.includes(k), `no column ${k} in ${table.head.join(', ')}`);
  }
  assert.ok(table.rows.length >= 1);
  const episodes = table.head.indexOf('episodes');
  if (episodes >= 0 && seeds > 0) assert.equal(Number(table.rows[table.rows.length - 1][episodes]), seeds);
  const rate = Number(table.rows[0][table.head.indexOf('success_rate')]);
  assert.ok(rate >= 0 && rate <= 1, `success_rate ${rate}`);
});

test('a cell per mission links to its replay, which opens', async () => {
  const links = await opened.page.$$eval('#strips .cells a', (as) => as.map((a) => ({ href: a.href, seed: a.dataset.seed })));
  const cells = await opened.page.$$eval('#strips .cells > *', (cs) => cs.length);
  if (seeds > 0) assert.equal(cells, seeds);
  assert.equal(links.length, cells, 'every mission has a replay');
  for (const l of links) {
    assert.ok(l.href.startsWith('file://'), l.href);
    assert.ok(fs.existsSync(fileURLToPath(l.href)), `${l.href} does not exist`);
    assert.ok(l.href.includes(`seed-${l.seed}/`), `${l.href} is not the folder of seed ${l.seed}`);
  }
  const page = opened.page;
  await Promise.all([page.waitForNavigation({ waitUntil: 'load' }), page.click('#strips .cells a')]);
  await page.waitForFunction(() => window.strataReplay !== undefined, { timeout: 10000 });
  assert.ok(page.url().endsWith('/replay.html'));
  assert.deepEqual(opened.problems.errors, []);
  assert.deepEqual(opened.problems.console, []);
});
