// The replay page of a Strata mission (report/replay_page.h writes the data).
// Plain canvas: the map view, the timeline and the panel are redrawn from the
// decoded data at the current tick; nothing is fetched.
(function () {
  'use strict';

  const scriptStartMs = performance.now();
  const D = JSON.parse(document.getElementById('strata-data').textContent);
  const U = D.units;
  const parsedMs = performance.now();

  // ---- decoding: delta-coded integer series (null: missing, next absolute)
  function undelta(a, unit) {
    const out = new Float64Array(a.length);
    let prev = 0;
    let has = false;
    for (let i = 0; i < a.length; ++i) {
      const v = a[i];
      if (v === null) {
        out[i] = NaN;
        has = false;
      } else {
        prev = has ? prev + v : v;
        has = true;
        out[i] = prev * unit;
      }
    }
    return out;
  }
  function offsets(counts) {
    const off = new Int32Array(counts.length + 1);
    for (let i = 0; i < counts.length; ++i) off[i + 1] = off[i] + counts[i];
    return off;
  }
  function ragged(r) {
    return { off: offsets(r.n), x: undelta(r.x, U.position_m), y: undelta(r.y, U.position_m) };
  }
  function roundMs(t) {
    return Math.round(t / U.time_s);
  }

  const dt = D.dt_s;
  const ticks = D.ticks;
  const N = ticks.n;
  const T = undelta(ticks.t, U.time_s);
  const TMS = Array.from(T, roundMs);
  const RX = undelta(ticks.x, U.position_m);
  const RY = undelta(ticks.y, U.position_m);
  const RPHI = undelta(ticks.phi, U.angle_rad);
  const Z2 = ticks.z2;
  const MODE = new Int32Array(N);
  for (let k = 0; k < ticks.mode_spans.length; k += 2) {
    const from = ticks.mode_spans[k];
    const to = k + 2 < ticks.mode_spans.length ? ticks.mode_spans[k + 2] : N;
    MODE.fill(ticks.mode_spans[k + 1], from, to);
  }
  const PX = ticks.persons.map((p) => undelta(p.x, U.position_m));
  const PY = ticks.persons.map((p) => undelta(p.y, U.position_m));
  const persons = D.persons.slice();
  for (let p = persons.length; p < PX.length; ++p) persons.push({ name: 'person ' + (p + 1), radius_m: 0.25 });

  // The tick of a time in ms (records are stamped with their tick's time).
  function tickOfMs(ms) {
    let lo = 0;
    let hi = N - 1;
    if (N === 0) return -1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (TMS[mid] <= ms) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }
  // [first, end) of the records stamped at each tick.
  function byTick(timesMs) {
    const first = new Int32Array(N).fill(-1);
    const end = new Int32Array(N).fill(-1);
    for (let i = 0; i < timesMs.length; ++i) {
      const k = tickOfMs(timesMs[i]);
      if (k < 0 || TMS[k] !== timesMs[i]) continue;
      if (first[k] < 0) first[k] = i;
      end[k] = i + 1;
    }
    return { first, end };
  }

  const M = D.mpc;
  const MT = Array.from(undelta(M.t, U.time_s), roundMs);
  const mpcAt = byTick(MT);
  const mpcPred = ragged(M.predicted);
  const mpcRef = ragged(M.reference);
  const forbOff = offsets(M.forbidden_count);
  const forb = ragged(M.forbidden);

  const F = D.forecasts;
  const FT = Array.from(undelta(F.t, U.time_s), roundMs);
  const fcAt = byTick(FT);
  const fcOff = offsets(F.count);
  const fcPts = ragged(F.points);

  const plans = D.plans.list;
  const planRef = ragged(D.plans.reference);
  const planSigma = ragged(D.plans.sigma);

  const events = D.events.map((e) => ({ ms: e[0], kind: e[1], detail: e[2] }));
  const switches = D.switches.map((s) => ({ ms: s[0], from: s[1], to: s[2], predicate: s[3], values: s[4] }));

  // ---- colours
  const ROBOT_Z1 = '#1f6fd1';
  const ROBOT_Z2 = '#f08a0c';
  const PERSON_COLOURS = ['#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
  const MODE_COLOURS = {
    drive: '#4c8fe0', handle: '#2e8540', wait: '#d98a00', yield: '#c4312a', done: '#8a8f98',
  };
  const SPARE_MODE_COLOURS = ['#6f5bd6', '#1aa3a3', '#b05a2a', '#a0469c', '#5a7d1f', '#3d5a80'];
  function personColour(p) {
    return PERSON_COLOURS[p % PERSON_COLOURS.length];
  }
  const modeColour = D.modes.map((m, i) => MODE_COLOURS[m] || SPARE_MODE_COLOURS[i % SPARE_MODE_COLOURS.length]);

  function esc(s) {
    return String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
  }
  // (−π, π]: the trace's heading is continuous and winds up over a run.
  function wrapAngle(a) {
    const w = a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
    return w === -Math.PI ? Math.PI : w;
  }
  function fmt(v, digits) {
    return v === null || v === undefined || !isFinite(v) ? '–' : Number(v).toFixed(digits);
  }

  // ---- the map as an image, one pixel per cell (row 0 at the bottom)
  const map = D.map;
  const mapImage = document.createElement('canvas');
  mapImage.width = Math.max(1, map.width);
  mapImage.height = Math.max(1, map.height);
  {
    const g = mapImage.getContext('2d');
    const img = g.createImageData(mapImage.width, mapImage.height);
    const colours = [[255, 255, 255], [43, 47, 54], [200, 204, 210]];
    let cell = 0;
    for (let k = 0; k < map.rle.length; k += 2) {
      const c = colours[map.rle[k]] || colours[2];
      for (let n = 0; n < map.rle[k + 1]; ++n, ++cell) {
        const ix = cell % map.width;
        const iy = Math.floor(cell / map.width);
        const o = ((map.height - 1 - iy) * map.width + ix) * 4;
        img.data[o] = c[0];
        img.data[o + 1] = c[1];
        img.data[o + 2] = c[2];
        img.data[o + 3] = 255;
      }
    }
    g.putImageData(img, 0, 0);
  }
  const widthM = map.width * map.resolution;
  const heightM = map.height * map.resolution;
  const cosYaw = Math.cos(map.origin[2]);
  const sinYaw = Math.sin(map.origin[2]);

  // ---- view: world → canvas (CSS pixels)
  const canvas = document.getElementById('map');
  const ctx = canvas.getContext('2d');
  const view = { scale: 1, x0: 0, y0: 0, dpr: 1 };
  function layout() {
    const r = canvas.getBoundingClientRect();
    view.dpr = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.round(r.width * view.dpr));
    canvas.height = Math.max(1, Math.round(r.height * view.dpr));
    const margin = 14;
    view.scale = Math.max(1e-6, Math.min((r.width - 2 * margin) / widthM, (r.height - 2 * margin) / heightM));
    view.x0 = (r.width - widthM * view.scale) / 2;
    view.y0 = (r.height - heightM * view.scale) / 2;
    view.cssWidth = r.width;
    view.cssHeight = r.height;
  }
  function toCanvas(x, y) {
    const dx = x - map.origin[0];
    const dy = y - map.origin[1];
    const gx = cosYaw * dx + sinYaw * dy;
    const gy = -sinYaw * dx + cosYaw * dy;
    return [view.x0 + gx * view.scale, view.y0 + (heightM - gy) * view.scale];
  }
  // Paper heading φ: from +y towards +x; the canvas's own direction of it.
  function headingVector(phi) {
    const wx = Math.sin(phi);
    const wy = Math.cos(phi);
    const gx = cosYaw * wx + sinYaw * wy;
    const gy = -sinYaw * wx + cosYaw * wy;
    return [gx, -gy];
  }

  function polyline(xs, ys, from, to, stroke, width, dash) {
    ctx.beginPath();
    let started = false;
    for (let i = from; i < to; ++i) {
      if (!isFinite(xs[i]) || !isFinite(ys[i])) {
        started = false;
        continue;
      }
      const [cx, cy] = toCanvas(xs[i], ys[i]);
      if (started) ctx.lineTo(cx, cy);
      else ctx.moveTo(cx, cy);
      started = true;
    }
    ctx.strokeStyle = stroke;
    ctx.lineWidth = width;
    ctx.setLineDash(dash || []);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  function disc(x, y, radiusM, fill, stroke, width) {
    const [cx, cy] = toCanvas(x, y);
    ctx.beginPath();
    ctx.arc(cx, cy, Math.max(1, radiusM * view.scale), 0, 2 * Math.PI);
    if (fill) {
      ctx.fillStyle = fill;
      ctx.fill();
    }
    if (stroke) {
      ctx.strokeStyle = stroke;
      ctx.lineWidth = width || 1;
      ctx.stroke();
    }
  }
  function label(text, x, y, colour, dx, dy) {
    const [cx, cy] = toCanvas(x, y);
    ctx.font = '12px system-ui, sans-serif';
    ctx.lineWidth = 3;
    ctx.strokeStyle = 'rgba(255,255,255,0.85)';
    ctx.strokeText(text, cx + dx, cy + dy);
    ctx.fillStyle = colour;
    ctx.fillText(text, cx + dx, cy + dy);
  }

  // ---- state
  const state = { tick: 0, playing: false, speed: 1, simTime: 0, lastFrame: 0 };
  let drawn = null; // what the last frame drew, for the debug hook

  function currentPlan(k) {
    let best = -1;
    for (let i = 0; i < plans.length; ++i) {
      if (plans[i].t <= TMS[k]) best = i;
      else break;
    }
    return best;
  }
  // The solve whose command was applied at tick k: the last one (the safety
  // solve follows an infeasible one).
  function mpcRecords(k) {
    const out = [];
    if (k < 0 || mpcAt.first[k] < 0) return out;
    for (let i = mpcAt.first[k]; i < mpcAt.end[k]; ++i) out.push(i);
    return out;
  }

  function drawFrame() {
    const k = state.tick;
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    ctx.fillStyle = '#e4e7ec';
    ctx.fillRect(0, 0, view.cssWidth, view.cssHeight);
    // The map: a grid with a yaw is drawn in its own frame (rows horizontal).
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapImage, view.x0, view.y0, widthM * view.scale, heightM * view.scale);
    drawn = { tick: k, robot: null, persons: [] };
    if (N === 0) {
      label('no samples in this run', 0, 0, '#000', 10, 20);
      return;
    }

    // Places and their names.
    for (const p of D.places) {
      const [cx, cy] = toCanvas(p.x, p.y);
      const s = 5;
      ctx.beginPath();
      ctx.moveTo(cx, cy - s);
      ctx.lineTo(cx + s, cy);
      ctx.lineTo(cx, cy + s);
      ctx.lineTo(cx - s, cy);
      ctx.closePath();
      ctx.fillStyle = '#394150';
      ctx.fill();
      label(p.name, p.x, p.y, '#394150', 7, -6);
    }

    // The plan of the current leg: reference y (thin), Σ plan (nodes).
    const pi = currentPlan(k);
    if (pi >= 0 && plans[pi].status === 'ok') {
      polyline(planRef.x, planRef.y, planRef.off[pi], planRef.off[pi + 1], 'rgba(196,49,42,0.55)', 1.5);
      const a = planSigma.off[pi];
      const b = planSigma.off[pi + 1];
      polyline(planSigma.x, planSigma.y, a, b, 'rgba(120,60,160,0.65)', 1, [4, 4]);
      for (let i = a; i < b; ++i) {
        const [cx, cy] = toCanvas(planSigma.x[i], planSigma.y[i]);
        ctx.beginPath();
        ctx.arc(cx, cy, 2.5, 0, 2 * Math.PI);
        ctx.fillStyle = 'rgba(120,60,160,0.8)';
        ctx.fill();
      }
    }

    // Trails: the robot's last 10 s, each person's last 5 s.
    const trailFrom = (s) => Math.max(0, k - Math.round(s / dt));
    for (let p = 0; p < PX.length; ++p) {
      polyline(PX[p], PY[p], trailFrom(5), k + 1, personColour(p) + '88', 2);
    }
    polyline(RX, RY, trailFrom(10), k + 1, 'rgba(31,111,209,0.55)', 2);

    // Forecast hypotheses of the tracked persons at this tick.
    if (fcAt.first[k] >= 0) {
      const f = fcAt.first[k];
      for (let h = fcOff[f]; h < fcOff[f + 1]; ++h) {
        const p = F.person[h];
        const primary = (F.flags[h] & 2) !== 0;
        polyline(fcPts.x, fcPts.y, fcPts.off[h], fcPts.off[h + 1], personColour(p) + (primary ? 'dd' : '88'),
          primary ? 1.8 : 1.2, primary ? [] : [5, 4]);
        const e = fcPts.off[h + 1] - 1;
        if (e >= fcPts.off[h]) disc(fcPts.x[e], fcPts.y[e], 0.04, personColour(p), null);
      }
    }

    // MPC at this tick: forbidden circles, reference window, predicted horizon.
    const recs = mpcRecords(k);
    if (recs.length > 0) {
      const m = recs[recs.length - 1];
      for (let j = forbOff[m]; j < forbOff[m + 1]; ++j) {
        const p = M.forbidden_person[j];
        const r = M.forbidden_radius[j] * U.position_m;
        // The first step's circle strong, the horizon's last dashed, the
        // steps between faint: where the robot's centre may not go.
        for (let s = forb.off[j]; s < forb.off[j + 1]; ++s) {
          const step = s - forb.off[j];
          const last = s + 1 === forb.off[j + 1];
          if (last) ctx.setLineDash([4, 3]);
          disc(forb.x[s], forb.y[s], r, step === 0 ? 'rgba(196,49,42,0.07)' : null,
            step === 0 ? 'rgba(196,49,42,0.85)' : last ? 'rgba(196,49,42,0.6)' : 'rgba(196,49,42,0.16)',
            step === 0 ? 1.5 : 1);
          ctx.setLineDash([]);
        }
      }
      const first = recs[0];
      for (let s = mpcRef.off[first]; s < mpcRef.off[first + 1]; ++s) {
        const [cx, cy] = toCanvas(mpcRef.x[s], mpcRef.y[s]);
        ctx.beginPath();
        ctx.moveTo(cx - 3, cy - 3);
        ctx.lineTo(cx + 3, cy + 3);
        ctx.moveTo(cx - 3, cy + 3);
        ctx.lineTo(cx + 3, cy - 3);
        ctx.strokeStyle = 'rgba(196,49,42,0.9)';
        ctx.lineWidth = 1.2;
        ctx.stroke();
      }
      const a = mpcPred.off[m];
      const b = mpcPred.off[m + 1];
      const ok = M.statuses[M.status[m]] === 'optimal' || M.statuses[M.status[m]] === 'feasible';
      polyline(mpcPred.x, mpcPred.y, a, b, ok ? '#0b3d91' : '#c4312a', 2.2);
      for (let s = a; s < b; ++s) {
        const [cx, cy] = toCanvas(mpcPred.x[s], mpcPred.y[s]);
        ctx.beginPath();
        ctx.arc(cx, cy, 2, 0, 2 * Math.PI);
        ctx.fillStyle = ok ? '#0b3d91' : '#c4312a';
        ctx.fill();
      }
    }

    // Persons: disc and name.
    for (let p = 0; p < PX.length; ++p) {
      const x = PX[p][k];
      const y = PY[p][k];
      if (!isFinite(x) || !isFinite(y)) continue;
      const c = personColour(p);
      disc(x, y, persons[p].radius_m, c + '55', c, 2);
      label(persons[p].name, x, y, c, persons[p].radius_m * view.scale + 3, -persons[p].radius_m * view.scale);
      drawn.persons.push({ x, y });
    }

    // The robot: disc coloured by its location, heading.
    const z2 = Z2[k] === '1';
    const colour = z2 ? ROBOT_Z2 : ROBOT_Z1;
    const rr = D.robot.radius_m;
    disc(RX[k], RY[k], rr, colour + '99', colour, 2.5);
    const [cx, cy] = toCanvas(RX[k], RY[k]);
    const [hx, hy] = headingVector(RPHI[k]);
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(cx + hx * rr * 1.6 * view.scale, cy + hy * rr * 1.6 * view.scale);
    ctx.strokeStyle = '#0d1b33';
    ctx.lineWidth = 2.5;
    ctx.stroke();
    drawn.robot = { x: RX[k], y: RY[k], phi: RPHI[k], radius_m: rr, canvasX: cx, canvasY: cy, location: z2 ? 'z2' : 'z1' };

    // Scale bar (1 m) and the time.
    const [sx, sy] = [view.x0 + 8, view.y0 + heightM * view.scale - 10];
    ctx.fillStyle = 'rgba(255,255,255,0.8)';
    ctx.fillRect(sx - 4, sy - 14, view.scale + 30, 20);
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(sx, sy);
    ctx.lineTo(sx + view.scale, sy);
    ctx.stroke();
    ctx.fillStyle = '#000';
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillText('1 m', sx + view.scale + 4, sy + 4);
  }

  // ---- timeline
  const tl = document.getElementById('timeline');
  const tctx = tl.getContext('2d');
  const tlView = { left: 8, right: 8, width: 1, dpr: 1 };
  const endMs = N > 0 ? TMS[N - 1] : 1;
  function tlX(ms) {
    return tlView.left + (ms / Math.max(1, endMs)) * (tlView.width - tlView.left - tlView.right);
  }
  const MARKS = [
    { test: (e) => e.kind === 'pick', colour: '#2e8540', row: 0, shape: 'up', name: 'pick' },
    { test: (e) => e.kind === 'place' || e.kind === 'delivery_done', colour: '#1b5e2b', row: 0, shape: 'down', name: 'place / delivery' },
    { test: (e) => e.kind === 'replan', colour: '#7b3fb5', row: 1, shape: 'tick', name: 'replan' },
    { test: (e) => e.kind === 'mpc_infeasible', colour: '#d98a00', row: 2, shape: 'dot', name: 'MPC infeasible' },
    { test: (e) => e.kind === 'no_plan', colour: '#555', row: 2, shape: 'dot', name: 'no plan' },
    { test: (e) => /^(collision|contact)/.test(e.kind), colour: '#e0001b', row: -1, shape: 'bar', name: 'contact' },
  ];
  function drawTimeline() {
    const r = tl.getBoundingClientRect();
    tlView.dpr = window.devicePixelRatio || 1;
    tlView.width = r.width;
    if (tl.width !== Math.round(r.width * tlView.dpr) || tl.height !== Math.round(r.height * tlView.dpr)) {
      tl.width = Math.max(1, Math.round(r.width * tlView.dpr));
      tl.height = Math.max(1, Math.round(r.height * tlView.dpr));
    }
    const h = r.height;
    tctx.setTransform(tlView.dpr, 0, 0, tlView.dpr, 0, 0);
    tctx.fillStyle = '#fff';
    tctx.fillRect(0, 0, r.width, h);
    // Mode bands.
    const spans = ticks.mode_spans;
    for (let s = 0; s < spans.length; s += 2) {
      const a = TMS[spans[s]];
      const b = s + 2 < spans.length ? TMS[spans[s + 2]] : endMs;
      tctx.fillStyle = modeColour[spans[s + 1]];
      tctx.fillRect(tlX(a), 2, Math.max(1, tlX(b) - tlX(a)), 18);
    }
    // Marks.
    const rowY = [30, 40, 50];
    for (const e of events) {
      const mark = MARKS.find((m) => m.test(e));
      if (!mark) continue;
      const x = tlX(e.ms);
      tctx.fillStyle = mark.colour;
      tctx.strokeStyle = mark.colour;
      if (mark.shape === 'bar') {
        tctx.fillRect(x - 1, 0, 3, h);
      } else if (mark.shape === 'tick') {
        tctx.fillRect(x - 0.5, rowY[mark.row] - 4, 1.5, 8);
      } else if (mark.shape === 'dot') {
        tctx.beginPath();
        tctx.arc(x, rowY[mark.row], 2, 0, 2 * Math.PI);
        tctx.fill();
      } else {
        const y = rowY[mark.row];
        const d = mark.shape === 'up' ? -1 : 1;
        tctx.beginPath();
        tctx.moveTo(x, y + 4 * d);
        tctx.lineTo(x - 4, y - 4 * d);
        tctx.lineTo(x + 4, y - 4 * d);
        tctx.closePath();
        tctx.fill();
      }
    }
    // Time axis.
    tctx.fillStyle = '#667085';
    tctx.font = '10px system-ui, sans-serif';
    const total = endMs / 1000;
    const step = [1, 2, 5, 10, 20, 30, 60, 120, 300, 600].find((s) => total / s <= 12) || 1200;
    for (let s = 0; s <= total; s += step) {
      const x = tlX(s * 1000);
      const text = s + ' s';
      const w = tctx.measureText(text).width;
      tctx.fillText(text, Math.min(Math.max(0, x - w / 2), tlView.width - w), h - 1);
    }
    // Cursor.
    if (N > 0) {
      const x = tlX(TMS[state.tick]);
      tctx.fillStyle = '#000';
      tctx.fillRect(x - 1, 0, 2, h);
    }
  }

  // ---- panel
  const panel = document.getElementById('panel');
  function row(k, v) {
    return '<tr><td>' + esc(k) + '</td><td>' + v + '</td></tr>';
  }
  function lastSwitch(ms) {
    let s = null;
    for (const w of switches) {
      if (w.ms <= ms) s = w;
      else break;
    }
    return s;
  }
  function statusClass(status) {
    if (status === 'optimal' || status === 'feasible') return 'good';
    if (status === 'infeasible') return 'bad';
    return 'warn';
  }
  function drawPanel() {
    const k = state.tick;
    if (N === 0) {
      panel.innerHTML = '<p>This run kept no samples.</p>';
      return;
    }
    const ms = TMS[k];
    const mode = D.modes[MODE[k]];
    let html = '<h2>Tick</h2><table>';
    html += row('time', fmt(T[k], 1) + ' s (tick ' + k + ' of ' + (N - 1) + ')');
    const v = k + 1 < N ? Math.hypot(RX[k + 1] - RX[k], RY[k + 1] - RY[k]) / dt : 0;
    html += row('robot', '(' + fmt(RX[k], 2) + ', ' + fmt(RY[k], 2) + ') m, φ ' + fmt(wrapAngle(RPHI[k]), 2) + ' rad, ' +
      fmt(v, 2) + ' m/s, location <b>' + (Z2[k] === '1' ? 'z2 (slow)' : 'z1') + '</b>');
    html += '</table><h2>Mode</h2><table>';
    html += row('mode', '<span class="mode" id="panel-mode" style="background:' + modeColour[MODE[k]] + '">' + esc(mode) + '</span>');
    const sw = lastSwitch(ms);
    if (sw) {
      html += row('last switch', esc(sw.from) + ' → ' + esc(sw.to) + ' at ' + fmt(sw.ms / 1000, 1) + ' s');
      html += row('predicate', '<code id="panel-predicate">' + esc(sw.predicate) + '</code>');
      const vals = Object.entries(sw.values || {}).map(([n, x]) => esc(n) + ' = ' + (x === null ? '–' : esc(+x.toPrecision(4))));
      if (vals.length) html += row('it read', vals.join(', '));
    } else {
      html += row('last switch', 'none yet (initial mode)');
    }
    html += '</table><h2>Control</h2><table>';
    const recs = mpcRecords(k);
    if (recs.length === 0) html += row('MPC', 'no solve this tick (' + esc(mode) + ')');
    for (const m of recs) {
      const status = M.statuses[M.status[m]];
      const cause = M.causes[M.cause[m]];
      let s = '<span class="' + statusClass(status) + '">' + esc(status) + '</span>';
      if (cause) s += ', cause ' + esc(cause) + (M.cause_person[m] >= 0 ? ' (' + esc(persons[M.cause_person[m]] ? persons[M.cause_person[m]].name : 'person ' + M.cause_person[m]) + ')' : '');
      if (M.fallback[m]) s += ', braking fallback';
      html += row(M.components[M.component[m]] + ' (' + M.solvers[M.solver[m]] + ')', s);
      html += row('cost', fmt(M.cost[m], 3));
      html += row('iterations', String(M.iterations[m]));
      html += row('solve time', fmt(M.us_tenths[m] / 10, 1) + ' µs');
      const kb = M.kbs[M.kb[m]];
      html += row('knowledge base', kb ? esc(kb) : '–');
    }
    const pi = currentPlan(k);
    html += '</table><h2>Plan</h2><table>';
    if (pi >= 0) {
      const p = plans[pi];
      html += row('leg', (p.leg + 1) + ': to ' + esc(p.goal));
      html += row('plan', esc(p.trigger) + ' at ' + fmt(p.t / 1000, 1) + ' s: <span class="' + (p.status === 'ok' ? 'good' : 'bad') + '">' + esc(p.status) + '</span>' +
        (p.status === 'ok' ? ', ' + p.actions + ' primitives, ' + p.episodes + ' episodes' : ' — ' + esc(p.message)));
      let replans = 0;
      for (let i = 0; i <= pi; ++i) if (plans[i].trigger !== 'new_goal') ++replans;
      html += row('replans so far', String(replans));
    } else {
      html += row('plan', 'none yet');
    }
    html += '</table><h2>Persons</h2><table>';
    // A recorded crowd has many persons away at any tick: count them, list
    // the ones in the scene.
    let away = 0;
    for (let p = 0; p < PX.length; ++p) {
      const x = PX[p][k];
      const y = PY[p][k];
      if (!isFinite(x) || !isFinite(y)) {
        ++away;
        continue;
      }
      const c = Math.hypot(x - RX[k], y - RY[k]) - D.robot.radius_m - persons[p].radius_m;
      const cls = c < 0 ? 'bad' : c < 0.45 ? 'warn' : '';
      html += row(persons[p].name, 'clearance <span class="' + cls + '">' + fmt(c, 2) + ' m</span>');
    }
    if (away > 0) html += row(away === PX.length ? 'persons' : 'others', away + ' not in the scene');
    let done = 0;
    for (const d of D.deliveries) if (d.placed_t !== null && d.placed_t <= ms) ++done;
    html += '</table><h2>Deliveries</h2><table>';
    html += row('done', done + ' of ' + D.deliveries.length);
    for (const d of D.deliveries) {
      let s = 'waiting';
      if (d.placed_t !== null && d.placed_t <= ms) s = '<span class="good">placed at ' + fmt(d.placed_t / 1000, 1) + ' s</span>';
      else if (d.picked_t !== null && d.picked_t <= ms) s = 'carried (picked ' + fmt(d.picked_t / 1000, 1) + ' s)';
      html += row(d.object, esc(d.from) + ' → ' + esc(d.to) + ': ' + s);
    }
    const here = events.filter((e) => Math.abs(e.ms - ms) < (dt * 500));
    if (here.length) {
      html += '</table><h2>Events at this tick</h2><table>';
      for (const e of here) html += row(e.kind, esc(e.detail));
    }
    html += '</table>';
    panel.innerHTML = html;
  }

  // ---- header, legend
  document.getElementById('title').textContent = D.scenario + ' — seed ' + D.seed;
  {
    const s = D.summary;
    const parts = [
      '<b>' + s.deliveries_done + '/' + s.deliveries_total + '</b> deliveries',
      '<b>' + fmt(s.sim_time_s, 1) + ' s</b> simulated',
      '<b>' + (s.success ? 'success' : 'not a success') + '</b>',
      'contacts <b>' + (s.collisions_person + s.collisions_static) + '</b>',
      'min clearance <b>' + fmt(s.min_person_clearance_m, 2) + ' m</b>',
      'replans <b>' + s.replans + '</b>',
      'MPC median <b>' + fmt(s.mpc_median_us, 1) + ' µs</b>',
    ];
    document.getElementById('summary').innerHTML = parts.join(' · ');
  }
  {
    const items = D.modes.map((m, i) => '<span><i style="background:' + modeColour[i] + '"></i>' + esc(m) + '</span>');
    items.push('<span><i style="background:' + ROBOT_Z1 + '"></i>robot z1</span>');
    items.push('<span><i style="background:' + ROBOT_Z2 + '"></i>robot z2 (near a person)</span>');
    items.push('<span><i style="background:#0b3d91"></i>MPC predicted horizon</span>');
    items.push('<span><i style="background:#c4312a"></i>reference y (× the MPC window), forbidden circles of the robot centre (MPC)</span>');
    items.push('<span><i style="background:#7b3fb5"></i>Σ plan</span>');
    for (const m of MARKS) items.push('<span><i style="background:' + m.colour + '"></i>' + esc(m.name) + '</span>');
    document.getElementById('legend').innerHTML = items.join('');
  }

  // ---- controls
  const slider = document.getElementById('slider');
  const playButton = document.getElementById('play');
  const speedSelect = document.getElementById('speed');
  const clock = document.getElementById('clock');
  slider.max = String(Math.max(0, N - 1));

  function render() {
    drawFrame();
    drawTimeline();
    drawPanel();
    slider.value = String(state.tick);
    clock.textContent = N > 0 ? fmt(T[state.tick], 1) + ' / ' + fmt(T[N - 1], 1) + ' s · ' + state.speed + 'x' : '';
    playButton.innerHTML = state.playing ? '&#10074;&#10074;' : '&#9654;';
  }
  function seekTick(k) {
    state.tick = Math.max(0, Math.min(N - 1, Math.round(k)));
    state.simTime = N > 0 ? T[state.tick] : 0;
    render();
  }
  function setPlaying(on) {
    if (on && state.tick >= N - 1) seekTick(0);
    state.playing = on && N > 1;
    state.lastFrame = performance.now();
    render();
    if (state.playing) requestAnimationFrame(frame);
  }
  function frame(now) {
    if (!state.playing) return;
    const elapsed = Math.min(0.25, (now - state.lastFrame) / 1000);
    state.lastFrame = now;
    state.simTime += elapsed * state.speed;
    let k = state.tick;
    while (k + 1 < N && T[k + 1] <= state.simTime) ++k;
    if (k !== state.tick) {
      state.tick = k;
      render();
    }
    if (state.tick >= N - 1) {
      state.playing = false;
      render();
      return;
    }
    requestAnimationFrame(frame);
  }
  slider.addEventListener('input', () => seekTick(Number(slider.value)));
  // Buttons give the focus back, so that space (play/pause) is not also
  // the focused button's click.
  playButton.addEventListener('click', (e) => {
    e.currentTarget.blur();
    setPlaying(!state.playing);
  });
  document.getElementById('back').addEventListener('click', (e) => {
    e.currentTarget.blur();
    seekTick(state.tick - 1);
  });
  document.getElementById('step').addEventListener('click', (e) => {
    e.currentTarget.blur();
    seekTick(state.tick + 1);
  });
  speedSelect.addEventListener('change', () => {
    state.speed = Number(speedSelect.value);
    render();
  });
  window.addEventListener('keydown', (e) => {
    if (e.target && e.target.tagName === 'SELECT' && e.key !== ' ') return;
    if (e.key === ' ' || e.code === 'Space') {
      e.preventDefault();
      setPlaying(!state.playing);
    } else if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      e.preventDefault();
      const d = (e.key === 'ArrowRight' ? 1 : -1) * (e.shiftKey ? 10 : 1);
      state.playing = false;
      seekTick(state.tick + d);
    } else if (e.key === 'Home') {
      e.preventDefault();
      seekTick(0);
    } else if (e.key === 'End') {
      e.preventDefault();
      seekTick(N - 1);
    }
  });
  let dragging = false;
  function seekFromTimeline(e) {
    const r = tl.getBoundingClientRect();
    const f = (e.clientX - r.left - tlView.left) / Math.max(1, r.width - tlView.left - tlView.right);
    const ms = Math.max(0, Math.min(1, f)) * endMs;
    seekTick(tickOfMs(ms));
  }
  tl.addEventListener('mousedown', (e) => {
    dragging = true;
    seekFromTimeline(e);
  });
  window.addEventListener('mousemove', (e) => {
    if (dragging) seekFromTimeline(e);
  });
  window.addEventListener('mouseup', () => {
    dragging = false;
  });
  window.addEventListener('resize', () => {
    layout();
    render();
  });

  layout();
  seekTick(0);
  const firstPaintMs = performance.now();

  // A read-only view for tests and the console.
  window.strataReplay = Object.freeze({
    ticks: N,
    firstPaintMs,
    // Where the first paint's time went: up to the script (the document's
    // parse), the data's JSON.parse, then decoding and drawing.
    timing: Object.freeze({ scriptStartMs, parsedMs, firstPaintMs }),
    state() {
      return {
        tick: state.tick,
        time_s: N > 0 ? T[state.tick] : 0,
        playing: state.playing,
        speed: state.speed,
        mode: N > 0 ? D.modes[MODE[state.tick]] : '',
        panelMode: (document.getElementById('panel-mode') || {}).textContent || '',
        robot: drawn && drawn.robot ? Object.assign({}, drawn.robot) : null,
        persons: drawn ? drawn.persons.map((p) => Object.assign({}, p)) : [],
      };
    },
    tickAt(t_s) {
      return tickOfMs(roundMs(t_s));
    },
    toCanvas(x, y) {
      return toCanvas(x, y);
    },
  });
})();
