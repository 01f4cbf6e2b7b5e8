// The campaign report (report/campaign_report.h writes the data).
(function () {
  'use strict';
  const D = JSON.parse(document.getElementById('strata-data').textContent);
  const COLOURS = ['#1f6fd1', '#f08a0c', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#17becf'];
  function esc(s) {
    return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
  }
  function cell(v) {
    if (v === null || v === undefined) return '–';
    if (typeof v === 'number') return Number.isInteger(v) ? String(v) : String(+v.toPrecision(4));
    return esc(v);
  }
  document.getElementById('title').textContent = D.title;

  // Metrics: one row per scenario (and the totals), one column per key.
  const keys = [];
  const rows = D.scenarios.map((s) => ({ name: s.name, metrics: s.metrics, totals: false }));
  if (D.totals) rows.push({ name: 'totals', metrics: D.totals, totals: true });
  for (const r of rows) for (const k of Object.keys(r.metrics)) if (!keys.includes(k)) keys.push(k);
  let html = '<thead><tr><th>scenario</th>' + keys.map((k) => '<th>' + esc(k) + '</th>').join('') + '</tr></thead><tbody>';
  for (const r of rows) {
    html += '<tr' + (r.totals ? ' class="totals"' : '') + '><td>' + esc(r.name) + '</td>' +
      keys.map((k) => '<td>' + cell(r.metrics[k]) + '</td>').join('') + '</tr>';
  }
  document.getElementById('metrics').innerHTML = html + '</tbody>';

  // Histogram of each mission's smallest clearance, stacked by scenario.
  const canvas = document.getElementById('histogram');
  const g = canvas.getContext('2d');
  const values = D.scenarios.map((s) => s.per_seed.map((r) => r.min_clearance_m).filter((v) => typeof v === 'number' && isFinite(v)));
  const all = values.flat();
  const W = canvas.width;
  const H = canvas.height;
  const left = 50, right = 170, top = 10, bottom = 36;
  g.fillStyle = '#fff';
  g.fillRect(0, 0, W, H);
  if (all.length > 0) {
    const lo = Math.min(0, Math.floor(Math.min(...all) * 10) / 10);
    const hi = Math.max(lo + 0.1, Math.ceil(Math.max(...all) * 10) / 10);
    const bins = Math.max(5, Math.min(40, Math.round((hi - lo) / 0.05)));
    const width = (hi - lo) / bins;
    const counts = values.map((vs) => {
      const c = new Array(bins).fill(0);
      for (const v of vs) c[Math.min(bins - 1, Math.max(0, Math.floor((v - lo) / width)))] += 1;
      return c;
    });
    let peak = 1;
    for (let b = 0; b < bins; ++b) peak = Math.max(peak, counts.reduce((a, c) => a + c[b], 0));
    const px = (x) => left + ((x - lo) / (hi - lo)) * (W - left - right);
    const py = (n) => H - bottom - (n / peak) * (H - top - bottom);
    for (let b = 0; b < bins; ++b) {
      let base = 0;
      counts.forEach((c, s) => {
        if (c[b] === 0) return;
        g.fillStyle = COLOURS[s % COLOURS.length];
        g.fillRect(px(lo + b * width) + 0.5, py(base + c[b]), Math.max(1, px(lo + (b + 1) * width) - px(lo + b * width) - 1), py(base) - py(base + c[b]));
        base += c[b];
      });
    }
    g.strokeStyle = '#1d2330';
    g.beginPath();
    g.moveTo(left, top);
    g.lineTo(left, H - bottom);
    g.lineTo(W - right, H - bottom);
    g.stroke();
    g.fillStyle = '#1d2330';
    g.font = '11px system-ui, sans-serif';
    for (let i = 0; i <= 5; ++i) {
      const x = lo + ((hi - lo) * i) / 5;
      g.fillText(x.toFixed(2), px(x) - 10, H - bottom + 14);
      const n = Math.round((peak * i) / 5);
      g.fillText(String(n), left - 8 - g.measureText(String(n)).width, py(n) + 4);
    }
    g.fillText('smallest clearance to a person in the mission, m (below 0: contact)', left, H - 4);
    if (lo < 0) {
      g.strokeStyle = '#c4312a';
      g.beginPath();
      g.moveTo(px(0), top);
      g.lineTo(px(0), H - bottom);
      g.stroke();
    }
    D.scenarios.forEach((s, i) => {
      g.fillStyle = COLOURS[i % COLOURS.length];
      g.fillRect(W - right + 12, top + 4 + 16 * i, 10, 10);
      g.fillStyle = '#1d2330';
      g.fillText(s.name, W - right + 26, top + 13 + 16 * i);
    });
  } else {
    g.fillStyle = '#667085';
    g.fillText('no clearances in this campaign', 20, 30);
  }

  // Success per seed.
  let strips = '';
  for (const s of D.scenarios) {
    strips += '<div class="strip"><span class="name" title="' + esc(s.name) + '">' + esc(s.name) + '</span><div class="cells">';
    for (const r of s.per_seed) {
      const cls = r.success === true ? 'ok' : r.success === false ? 'fail' : 'unknown';
      const title = 'seed ' + r.seed + ': ' + (r.success ? 'success' : 'not a success') +
        (typeof r.min_clearance_m === 'number' ? ', min clearance ' + r.min_clearance_m.toFixed(2) + ' m' : '');
      strips += r.href
        ? '<a class="' + cls + '" href="' + esc(r.href) + '" title="' + esc(title) + '" data-seed="' + esc(r.seed) + '"></a>'
        : '<span class="' + cls + '" title="' + esc(title + ' (no replay)') + '" data-seed="' + esc(r.seed) + '"></span>';
    }
    strips += '</div></div>';
  }
  document.getElementById('strips').innerHTML = strips;
  window.strataReport = Object.freeze({ scenarios: D.scenarios.length, rows: rows.length, columns: keys.length });
})();
