// app.js: the dampspec serve page. It holds the current setting (vehicle, damper curve, load case), a
// baseline and up to four candidates; every change asks the server's JSON API (the same numbers as the
// CLI's --json) and redraws the uPlot charts and the metrics table. The page computes nothing itself.
// SPDX-License-Identifier: MIT
'use strict';

const COLORS = { current: '#1565c0', baseline: '#5f6368' };
const CANDIDATE_COLORS = ['#e65100', '#2e7d32', '#8e24aa', '#00838f'];
const FREQ = { fmin: 0.1, fmax: 30, points: 300 };
const SIDES = ['rebound', 'compression'];
const KNOBS = [
  { key: 'ls', label: 'LS [N s/m]', min: 0, max: 10000, step: 10 },
  { key: 'hs', label: 'HS [N s/m]', min: 0, max: 6000, step: 10 },
  { key: 'knee', label: 'knee [m/s]', min: 0.005, max: 0.5, step: 0.005 },
];

const state = {
  info: null,
  current: null,     // the setting being edited: {model, params, damper (every mount), mounts {MOUNT: damper}, load}
  editing: '',       // the mount whose curve the editor shows ('' = the curve at every mount)
  baseline: null,    // {name, setting}
  candidates: [],    // [{name, setting, color}]
  results: new Map(),// request text -> answer
  seq: 0,            // updates asked for
  shown: 0,          // updates drawn
  job: null,         // {id, kind, timer}
  sweeps: new Map(), // exact sweep answers (dampspec sweep --json) by setting key
  bandChannel: 'body_acceleration',
  design: null,      // the last design (dampspec design --json)
  doe: null,         // the last DoE (dampspec doe --json)
  doeResponse: null, // the response whose effects are drawn
  charts: {},
  last: null,        // what was drawn last, for the tests: {requests, answers}
};
window.dampspec = state;

// ---------- the API ----------
async function api(path, body) {
  const key = path + ' ' + JSON.stringify(body);
  if (state.results.has(key)) return state.results.get(key);
  const res = await fetch(path, { method: 'POST', body: JSON.stringify(body) });
  const answer = await res.json();
  if (!res.ok) {
    const e = new Error(answer.error || res.statusText);
    e.field = answer.field;
    e.status = res.status;
    throw e;
  }
  if (state.results.size > 200) state.results.clear();
  state.results.set(key, answer);
  return answer;
}

const sideText = (d) => `${d.ls},${d.hs},${d.knee}`;
const specText = (d) => `rebound:${sideText(d.rebound)}/compression:${sideText(d.compression)}`;
// The mounts of a setting with their own curve (only the model's own: a model change drops the others).
function ownMounts(s) {
  const names = (state.info && state.info.mounts[s.model]) || [];
  return Object.keys(s.mounts || {}).filter((m) => names.includes(m));
}
// The curve the editor and the F-v plot show for a setting: the edited mount's own, else the base.
function shownDamper(s) {
  return (state.editing && s.mounts && s.mounts[state.editing] && ownMounts(s).includes(state.editing)) ? s.mounts[state.editing] : s.damper;
}
// The request fields of a setting: the CLI's flag names (numbers as text read back exactly); mounts with
// their own curve as mount-damper MOUNT=SPEC (the CLI's --mount-damper).
function carFields(s) {
  const f = { model: s.model };
  for (const [k, v] of Object.entries(s.params)) f[k] = v;
  if (s.damper.table) {
    f['damper-table'] = s.damper.table;
  } else {
    for (const side of SIDES) {
      const d = s.damper[side];
      f[side] = `${d.ls},${d.hs},${d.knee}`;
    }
  }
  const own = ownMounts(s);
  if (own.length) f['mount-damper'] = own.map((m) => `${m}=${specText(s.mounts[m])}`);
  return f;
}
// The car with the shown curve at every mount: the F-v curve's request.
function curveFields(s) {
  const f = carFields(s);
  delete f['mount-damper'];
  const d = shownDamper(s);
  if (d !== s.damper) { delete f['damper-table']; for (const side of SIDES) f[side] = sideText(d[side]); }
  return f;
}
function requests(s) {
  const car = carFields(s);
  const body = s.model.startsWith('quarter') ? 'body' : 'bounce';
  const channels = ['time', `${body}_displacement`, `${body}_acceleration`];
  return {
    modes: ['/api/modes', car],
    frf: ['/api/frf', { ...car, ...FREQ }],
    curve: ['/api/curve', { ...curveFields(s), vmax: 0.6, points: 241 }],
    step: ['/api/simulate', { ...car, step: s.load.step, duration: s.load.duration }],
    channels: ['/api/channels', { ...car, step: s.load.step, duration: s.load.duration, channels }],
    equiv: ['/api/equiv', { ...car, velocity: s.load.velocity, ...FREQ }],
  };
}
async function evaluate(s) {
  const req = requests(s);
  const names = Object.keys(req);
  const answers = await Promise.all(names.map((n) => api(...req[n]).catch((e) => {
    if (n === 'equiv' && e.status === 404) return null; // a server without the quasi-linear endpoint
    throw e;
  })));
  const out = { requests: req };
  names.forEach((n, i) => { out[n] = answers[i]; });
  return out;
}

// ---------- the controls ----------
const $ = (id) => document.getElementById(id);
function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}
const clone = (x) => JSON.parse(JSON.stringify(x));

function sideFromFields(text) {
  const p = String(text).split(',').map(Number);
  return p.length === 3 ? { ls: p[0], hs: p[1], knee: p[2] } : { ls: p[0], hs: p[0], knee: 0.1 };
}
function damperFromFields(f) {
  if (f['damper-table']) return { table: f['damper-table'], rebound: { ls: 0, hs: 0, knee: 0.1 }, compression: { ls: 0, hs: 0, knee: 0.1 } };
  if (f.cs !== undefined) return { table: null, rebound: { ls: f.cs, hs: f.cs, knee: 0.1 }, compression: { ls: f.cs, hs: f.cs, knee: 0.1 } };
  return { table: null, rebound: sideFromFields(f.rebound), compression: sideFromFields(f.compression) };
}

function buildVehicle() {
  const sel = $('model');
  sel.innerHTML = '';
  for (const m of Object.keys(state.info.models)) sel.append(el('option', { value: m }, m));
  sel.value = state.current.model;
  sel.onchange = () => {
    const m = sel.value;
    const study = state.info.study.vehicle;
    state.current.model = m;
    state.current.mounts = {};
    state.editing = '';
    buildMounts();
    state.current.params = {};
    for (const p of state.info.models[m]) state.current.params[p.name] = m === study.model ? study[p.name] : p.default;
    buildParams();
    changed();
  };
  buildParams();
}
function buildParams() {
  const box = $('params');
  box.innerHTML = '';
  for (const p of state.info.models[state.current.model]) {
    const input = el('input', { type: 'number', id: `param-${p.name}`, step: 'any', value: String(state.current.params[p.name]) });
    input.addEventListener('input', () => {
      const x = Number(input.value);
      if (input.value !== '' && Number.isFinite(x)) { state.current.params[p.name] = x; changed(); }
    });
    box.append(el('label', { class: 'row' }, `${p.name} [${p.unit}]`, input));
  }
}

function buildDamper() {
  const src = $('damper-source');
  src.innerHTML = '';
  state.info.study.dampers.forEach((d, i) => src.append(el('option', { value: String(i) }, d.name)));
  src.onchange = () => {
    const d = damperFromFields(state.info.study.dampers[Number(src.value)].fields);
    const s = state.current;
    if (state.editing && s.mounts[state.editing] && !d.table) s.mounts[state.editing] = { rebound: d.rebound, compression: d.compression };
    else s.damper = d;
    syncDamper();
    changed();
  };
  const box = $('sides');
  box.innerHTML = '';
  for (const side of SIDES) {
    const div = el('div', { class: 'side' }, el('h3', {}, side));
    for (const k of KNOBS) {
      const range = el('input', { type: 'range', id: `${side}-${k.key}`, min: k.min, max: k.max, step: k.step });
      const num = el('input', { type: 'number', id: `${side}-${k.key}-value`, min: k.min, max: k.max, step: 'any' });
      const set = (x, from) => {
        if (!Number.isFinite(x)) return;
        shownDamper(state.current)[side][k.key] = x;
        if (from !== range) range.value = String(x);
        if (from !== num) num.value = String(x);
        changed();
      };
      range.addEventListener('input', () => set(Number(range.value), range));
      num.addEventListener('input', () => { if (num.value !== '') set(Number(num.value), num); });
      div.append(el('div', { class: 'slider' }, el('span', {}, k.label), range, num));
    }
    box.append(div);
  }
  $('table-file').addEventListener('change', async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    try {
      const res = await fetch('/api/table', { method: 'POST', body: await file.text() });
      const a = await res.json();
      if (!res.ok) throw new Error(a.error);
      state.current.damper.table = a.name;
      $('table-note').textContent = `${file.name}: ${a.damper}`;
      syncDamper();
      changed();
    } catch (e) {
      showError(`dyno table: ${e.message}`);
    }
  });
  syncDamper();
}
// The mount editor: which curve the sliders edit (every mount, or one mount's own curve, made from the
// base curve the first time that mount is chosen) and a reset of the mounts' own curves.
function buildMounts() {
  const sel = $('damper-mount');
  const names = state.info.mounts[state.current.model] || [];
  sel.innerHTML = '';
  sel.append(el('option', { value: '' }, 'every mount'));
  if (names.length > 1) for (const m of names) sel.append(el('option', { value: m }, `mount ${m}`));
  sel.disabled = names.length < 2;
  sel.value = state.editing;
  sel.onchange = () => {
    state.editing = sel.value;
    const s = state.current;
    if (state.editing && !s.mounts[state.editing]) {
      if (s.damper.table) { showError('a mount curve starts from a knee curve: choose one first, not a dyno table'); state.editing = ''; sel.value = ''; return; }
      s.mounts[state.editing] = clone({ rebound: s.damper.rebound, compression: s.damper.compression });
    }
    syncDamper();
    changed();
  };
  $('reset-mounts').onclick = () => {
    state.current.mounts = {};
    state.editing = '';
    sel.value = '';
    syncDamper();
    changed();
  };
}
function mountNote() {
  const own = ownMounts(state.current);
  $('mount-note').textContent = own.length ? `own curves: ${own.map((m) => `${m} ${specText(state.current.mounts[m])}`).join('; ')}` : '';
}
function syncDamper() {
  const d = shownDamper(state.current);
  mountNote();
  for (const side of SIDES) {
    for (const k of KNOBS) {
      $(`${side}-${k.key}`).value = String(d[side][k.key]);
      $(`${side}-${k.key}-value`).value = String(d[side][k.key]);
      $(`${side}-${k.key}`).disabled = !!d.table;
      $(`${side}-${k.key}-value`).disabled = !!d.table;
    }
  }
  if (!d.table) $('table-note').textContent = '';
}

function buildLoad() {
  for (const id of ['step', 'duration', 'velocity']) {
    const input = $(id);
    input.value = String(state.current.load[id]);
    input.addEventListener('input', () => {
      const x = Number(input.value);
      if (input.value !== '' && Number.isFinite(x)) { state.current.load[id] = x; changed(); }
    });
  }
}

function buildCompare() {
  $('set-baseline').onclick = () => {
    state.baseline = { name: 'baseline', setting: clone(state.current) };
    renderCandidates();
    changed();
  };
  $('add-candidate').onclick = () => {
    if (state.candidates.length >= 4) { showError('at most four candidates: remove one first'); return; }
    const used = new Set(state.candidates.map((c) => c.color));
    const color = CANDIDATE_COLORS.find((c) => !used.has(c));
    state.candidates.push({ name: `candidate ${state.candidates.length + 1}`, setting: clone(state.current), color });
    renderCandidates();
    changed();
  };
}
function describe(s) {
  const own = ownMounts(s).map((m) => ` | ${m}: R ${s.mounts[m].rebound.ls}/${s.mounts[m].rebound.hs}@${s.mounts[m].rebound.knee}`).join('');
  if (s.damper.table) return `table ${s.damper.table}${own}`;
  const r = s.damper.rebound, c = s.damper.compression;
  return `R ${r.ls}/${r.hs}@${r.knee} C ${c.ls}/${c.hs}@${c.knee}${own}`;
}
function renderCandidates() {
  const ul = $('candidates');
  ul.innerHTML = '';
  const rows = [];
  if (state.baseline) rows.push({ ...state.baseline, color: COLORS.baseline, base: true });
  rows.push(...state.candidates);
  for (const c of rows) {
    const li = el('li', {}, el('span', { class: 'swatch', style: `background:${c.color}` }),
                  el('span', { class: 'name', title: describe(c.setting) }, `${c.name}: ${describe(c.setting)}`));
    if (!c.base) {
      li.append(el('button', { type: 'button', onclick: () => {
        state.candidates = state.candidates.filter((x) => x !== c);
        renderCandidates();
        changed();
      } }, 'remove'));
    }
    ul.append(li);
  }
}

// ---------- updates ----------
let pending = false;
function changed() {
  state.seq++;
  if (state.info) mountNote();
  if (pending) return;
  pending = true;
  requestAnimationFrame(() => { pending = false; update(); });
}
function showError(msg) {
  const s = $('status');
  s.textContent = msg;
  s.className = 'error';
}

async function update() {
  const seq = state.seq;
  document.body.dataset.state = 'busy';
  const settings = [{ name: 'current', setting: state.current, color: COLORS.current, main: true }];
  if (state.baseline) settings.push({ ...state.baseline, color: COLORS.baseline, dash: [6, 4] });
  for (const c of state.candidates) settings.push(c);
  const t0 = performance.now();
  let answers;
  try {
    answers = await Promise.all(settings.map((x) => evaluate(x.setting)));
  } catch (e) {
    if (seq === state.seq) {
      showError(`${e.field ? e.field + ': ' : ''}${e.message}`);
      document.body.dataset.state = 'error';
    }
    return;
  }
  if (seq !== state.seq) return; // a newer change is on its way
  const shown = settings.map((x, i) => ({ ...x, res: answers[i] }));
  draw(shown);
  state.last = { seq, shown };
  state.shown = seq;
  const s = $('status');
  s.className = '';
  s.textContent = `updated in ${(performance.now() - t0).toFixed(0)} ms`;
  document.body.dataset.state = 'ready';
  document.body.dataset.seq = String(seq);
}

// ---------- charts (uPlot) ----------
function chart(id, opts, data) {
  const box = $(id);
  const width = Math.max(300, box.clientWidth || 420);
  const key = opts.series.map((s) => s.label).join('|');
  let c = state.charts[id];
  if (c && c.key === key) {
    c.u.setData(data);
    return c.u;
  }
  if (c) c.u.destroy();
  const u = new uPlot({ width, height: 240, legend: { show: true, live: false }, cursor: { drag: { x: false, y: false } }, ...opts }, data, box);
  state.charts[id] = { u, key };
  return u;
}
function series(x, extra = {}) {
  return { label: x.name, stroke: x.color, width: x.main ? 2 : 1.5, dash: x.dash, points: { show: false }, ...extra };
}
const logX = { x: { distr: 3, log: 10, time: false } };

function wheelKey(frf) {
  for (const k of ['wheel', 'left_wheel', 'front_wheel']) if (frf[k]) return k;
  return null;
}

function draw(shown) {
  // F-v: every curve on one velocity grid; the current one's equivalent damping line dotted.
  const v = shown[0].res.curve.velocity;
  const fvSeries = [{ label: 'v [m/s]' }];
  const fvData = [v];
  for (const x of shown) { fvSeries.push(series(x)); fvData.push(x.res.curve.force); }
  const eq = shown[0].res.equiv;
  if (eq && eq.c_eq_body !== undefined && eq.c_eq_body !== null) {
    fvSeries.push({ label: `c_eq ${eq.c_eq_body.toFixed(0)} N s/m`, stroke: COLORS.current, dash: [2, 3], width: 1, points: { show: false } });
    fvData.push(v.map((s) => eq.c_eq_body * s));
  }
  chart('plot-fv', {
    series: fvSeries, scales: { x: { time: false } }, axes: [{ label: 'v [m/s]' }, { label: 'F [N]', size: 60 }],
    hooks: { draw: [(u) => placeKnees(u)] },
  }, fvData);

  // Transmissibility: linear at v = 0 (solid) and quasi-linear (dashed) per setting.
  for (const [id, pick] of [['plot-body', (f) => f.transmissibility], ['plot-wheel', (f) => (wheelKey(f) ? f[wheelKey(f)] : null)]]) {
    const f = shown[0].res.frf.frequency_hz;
    const s = [{ label: 'f [Hz]' }];
    const d = [f];
    for (const x of shown) {
      const lin = pick(x.res.frf);
      if (!lin) continue;
      s.push(series(x, { label: `${x.name} v=0` }));
      d.push(lin.mag);
      if (x.res.equiv && pick(x.res.equiv.frf)) {
        s.push(series(x, { label: `${x.name} quasi-linear`, dash: [5, 3] }));
        d.push(pick(x.res.equiv.frf).mag);
      }
    }
    // The exact swept-sine estimate of each setting whose sweep has run, as points (every few bins).
    let data = d, ser = s;
    const chOf = (x) => (id === 'plot-body' ? `${x.setting.model.startsWith('quarter') ? 'body' : 'bounce'}_displacement` : wheelChannel(x.setting.model));
    const extra = [];
    for (const x of shown) {
      const sw = state.sweeps.get(sweepKey(x.setting));
      const est = sw && chOf(x) && sw.tfestimate[chOf(x)];
      if (!est) continue;
      const fx = sw.tfestimate.frequency_hz;
      const keep = [];
      let last = 0;
      fx.forEach((fv, i) => { if (fv >= 1.02 * last && fv <= FREQ.fmax) { keep.push(i); last = fv; } });
      extra.push([keep.map((i) => fx[i]), keep.map((i) => est.mag[i])]);
      ser = [...ser, { label: `${x.name} exact sweep`, stroke: x.color, paths: () => null, points: { show: true, size: 4, stroke: x.color, fill: '#fff' } }];
    }
    if (extra.length) {
      data = uPlot.join([d, ...extra]);
    }
    chart(id, { series: ser, scales: logX, axes: [{ label: 'f [Hz]' }, { label: '|H| [m/m]', size: 50 }] }, data);
  }

  // Step time histories.
  // Each setting's own body channel (the baseline may be another model: body for quarter cars, bounce else).
  const bodyOf = (x) => (x.setting.model.startsWith('quarter') ? 'body' : 'bounce');
  for (const [id, what, unit] of [['plot-step', 'displacement', 'm'], ['plot-acc', 'acceleration', 'm/s²']]) {
    const t = shown[0].res.channels.channels.time.data;
    const s = [{ label: 't [s]' }];
    const d = [t];
    const tables = [];
    for (const x of shown) {
      s.push(series(x));
      tables.push([x.res.channels.channels.time.data, x.res.channels.channels[`${bodyOf(x)}_${what}`].data]);
    }
    const joined = tables.every((tb) => tb[0].length === t.length) ? [t, ...tables.map((tb) => tb[1])] : uPlot.join(tables);
    chart(id, { series: s, scales: { x: { time: false } }, axes: [{ label: 't [s]' }, { label: unit, size: 60 }] }, joined.length ? joined : d);
  }

  // Pole map: the upper half plane, one point per mode.
  const tables = shown.map((x) => {
    const pts = x.res.modes.modes.filter((m) => m.pole.im >= 0).map((m) => [m.pole.re, m.pole.im]).sort((a, b) => a[0] - b[0]);
    return [pts.map((p) => p[0]), pts.map((p) => p[1])];
  });
  const poles = uPlot.join(tables, tables.map(() => [1]));
  chart('plot-poles', {
    series: [{ label: 'Re p' }, ...shown.map((x) => series(x, { paths: () => null, points: { show: true, size: 8, stroke: x.color, fill: x.color } }))],
    scales: { x: { time: false } }, axes: [{ label: 'Re p [rad/s]' }, { label: 'Im p [rad/s]', size: 50 }],
  }, poles);

  drawBands(shown);
  drawDoe();
  drawPareto();
  drawDesign();
  metricsTable(shown);
}

// Knee points on the F-v plot: HTML handles over the chart, dragged with the pointer; a drag sets the knee
// velocity and the low-speed slope (force at the knee / knee velocity) of that side.
function placeKnees(u) {
  const over = u.over;
  for (const side of SIDES) {
    let h = over.querySelector(`.knee[data-side=${side}]`);
    const d = shownDamper(state.current);
    if (d.table) { if (h) h.remove(); continue; }
    if (!h) {
      h = el('div', { class: 'knee', 'data-side': side, title: `${side} knee: drag` });
      over.append(h);
      h.addEventListener('pointerdown', (ev) => {
        h.setPointerCapture(ev.pointerId);
        h.classList.add('dragging');
      });
      h.addEventListener('pointermove', (ev) => {
        if (!h.classList.contains('dragging')) return;
        const r = over.getBoundingClientRect();
        const vel = Math.abs(u.posToVal(ev.clientX - r.left, 'x'));
        const force = Math.abs(u.posToVal(ev.clientY - r.top, 'y'));
        if (!(vel > 0.005)) return;
        const s = shownDamper(state.current)[side];
        s.knee = Number(vel.toPrecision(4));
        s.ls = Number((force / s.knee).toPrecision(5));
        syncDamper();
        changed();
      });
      const end = () => h.classList.remove('dragging');
      h.addEventListener('pointerup', end);
      h.addEventListener('pointercancel', end);
    }
    const s = d[side];
    const sign = side === 'rebound' ? 1 : -1;
    h.style.left = `${u.valToPos(sign * s.knee, 'x')}px`;
    h.style.top = `${u.valToPos(sign * s.ls * s.knee, 'y')}px`;
  }
}

const pct = (x) => (Number.isFinite(x) ? (100 * x).toFixed(1) : '–');
// The design's specification: the nominal force at each spec velocity and its band, both directions.
function drawDesign() {
  const fig = $('fig-design');
  const r = state.design;
  if (!r || !r.spec) { fig.style.display = 'none'; return; }
  fig.style.display = '';
  const rows = [];
  for (const x of r.spec.slice().reverse()) rows.push([-x.velocity, x.compression.force, x.compression.min, x.compression.max]);
  rows.push([0, 0, 0, 0]);
  for (const x of r.spec) rows.push([x.velocity, x.rebound.force, x.rebound.min, x.rebound.max]);
  const d = [rows.map((q) => q[0]), rows.map((q) => q[1]), rows.map((q) => q[2]), rows.map((q) => q[3])];
  chart('plot-design', {
    series: [{ label: 'v [m/s]' },
      { label: 'designed', stroke: CANDIDATE_COLORS[1], width: 2, points: { show: true, size: 5 } },
      { label: 'band min', stroke: CANDIDATE_COLORS[1], dash: [4, 3], width: 1, points: { show: false } },
      { label: 'band max', stroke: CANDIDATE_COLORS[1], dash: [4, 3], width: 1, points: { show: false } }],
    scales: { x: { time: false } }, axes: [{ label: 'v [m/s]' }, { label: 'F [N]', size: 60 }],
  }, d);
  const t = (r.targets || []).map((x) => `${x.metric} ${x.op} ${x.value}: ${fmt(x.achieved)}`).join('; ');
  $('design-note').textContent = `${r.damper.spec} | ${t} | band rebound -${pct(r.band.rebound_softer_rel)} / +${pct(r.band.rebound_harder_rel)} %, compression -${pct(r.band.compression_softer_rel)} / +${pct(r.band.compression_harder_rel)} %${r.infeasible ? ' | the targets cannot all be met' : ''}`;
}

// The DoE's Pareto of effects for one response: the columns by rank, bar height |effect|, orange when
// raising the column raises the response, blue when it lowers it (the CLI's reading says which).
function drawDoe() {
  const fig = $('fig-doe');
  const r = state.doe;
  if (!r || !r.effects) { fig.style.display = 'none'; return; }
  fig.style.display = '';
  const names = Object.keys(r.effects);
  const sel = $('doe-response');
  if (sel.dataset.key !== names.join('|')) {
    sel.innerHTML = '';
    for (const n of names) sel.append(el('option', { value: n }, n));
    sel.dataset.key = names.join('|');
    sel.onchange = () => { state.doeResponse = sel.value; drawDoe(); };
  }
  if (!names.includes(state.doeResponse)) state.doeResponse = names[0];
  sel.value = state.doeResponse;
  const eff = r.effects[state.doeResponse].slice().sort((a, b) => a.rank - b.rank);
  const x = eff.map((_, i) => i + 1);
  const bars = uPlot.paths.bars({ size: [0.7, 60] });
  const up = eff.map((e) => (e.effect > 0 ? e.magnitude : null));
  const down = eff.map((e) => (e.effect > 0 ? null : e.magnitude));
  chart('plot-doe', {
    series: [{ label: 'column' },
      { label: 'raises', stroke: CANDIDATE_COLORS[0], fill: CANDIDATE_COLORS[0] + 'aa', paths: bars, points: { show: false } },
      { label: 'lowers', stroke: COLORS.current, fill: COLORS.current + 'aa', paths: bars, points: { show: false } }],
    scales: { x: { time: false, range: [0.3, eff.length + 0.7] }, y: { range: (u, lo, hi) => [0, (hi || 1) * 1.08] } },
    axes: [{ label: 'column (by rank)', splits: () => x, values: () => eff.map((e) => e.column) }, { label: '|effect|', size: 60 }],
  }, [x, up, down]);
  const top = eff.filter((e) => e.state === 'significant').slice(0, 3).map((e) => e.reading);
  $('doe-note').textContent = `${r.runs.length} runs on ${r.base_damper}${top.length ? ' | ' + top.join('; ') : ''}`;
}

// The design's Pareto front (pareto objective): objective 1 against objective 0, the design itself larger.
function drawPareto() {
  const fig = $('fig-pareto');
  const r = state.design;
  if (!r || !r.pareto || r.pareto.length < 2) { fig.style.display = 'none'; return; }
  fig.style.display = '';
  const pts = r.pareto.slice().sort((a, b) => a.objectives[0] - b.objectives[0]);
  const chosen = pts.map((p) => (p.damper === r.damper.spec ? p.objectives[1] : null));
  const [m0, m1] = r.objective.metric;
  chart('plot-pareto', {
    series: [{ label: m0 },
      { label: 'front', stroke: CANDIDATE_COLORS[1], width: 1.5, points: { show: true, size: 6, stroke: CANDIDATE_COLORS[1], fill: '#fff' } },
      { label: 'design', stroke: CANDIDATE_COLORS[1], paths: () => null, points: { show: true, size: 12, stroke: CANDIDATE_COLORS[1], fill: CANDIDATE_COLORS[1] } }],
    scales: { x: { time: false } }, axes: [{ label: m0 }, { label: m1, size: 60 }],
  }, [pts.map((p) => p.objectives[0]), pts.map((p) => p.objectives[1]), chosen]);
}

function sweepKey(setting) {
  return JSON.stringify([carFields(setting), setting.load.velocity]);
}
function wheelChannel(m = state.current.model) {
  return m === 'quarter1' ? null : m === 'quarter2' ? 'wheel_displacement' : m === 'half-roll' ? 'left_wheel_displacement' : 'front_wheel_displacement';
}
function bandLabel(b) { return `${b.lo_hz}-${b.hi_hz} Hz`; }

// Band RMS per sector as bars: one group per sector, one bar per setting whose exact sweep has run.
function drawBands(shown) {
  const fig = $('fig-bands');
  const have = shown.filter((x) => state.sweeps.has(sweepKey(x.setting)));
  if (!have.length) { fig.style.display = 'none'; return; }
  fig.style.display = '';
  const first = state.sweeps.get(sweepKey(have[0].setting));
  const chSel = $('band-channel');
  const names = Object.keys(first.bands[0].time_rms);
  if (chSel.options.length !== names.length) {
    chSel.innerHTML = '';
    for (const n of names) chSel.append(el('option', { value: n }, n));
    chSel.onchange = () => { state.bandChannel = chSel.value; changed(); };
  }
  if (!names.includes(state.bandChannel)) state.bandChannel = names[0];
  chSel.value = state.bandChannel;
  // Grouped bars: sector i, setting k at x = i (m + 1) + k + 1; each setting's series is null elsewhere.
  const labels = first.bands.map(bandLabel);
  const m = have.length;
  const x = [];
  for (let i = 0; i < labels.length; i++) for (let k = 0; k < m; k++) x.push(i * (m + 1) + k + 1);
  const bars = uPlot.paths.bars({ size: [0.9, 60] });
  const s = [{ label: 'sector' }];
  const d = [x];
  have.forEach((h, k) => {
    const sw = state.sweeps.get(sweepKey(h.setting));
    s.push({ label: h.name, stroke: h.color, fill: h.color + 'aa', paths: bars, points: { show: false } });
    d.push(x.map((_, j) => (j % m === k ? sw.bands[Math.floor(j / m)].time_rms[state.bandChannel] : null)));
  });
  const centers = labels.map((_, i) => i * (m + 1) + (m + 1) / 2);
  chart('plot-bands', {
    series: s, scales: { x: { time: false, range: [0, labels.length * (m + 1)] }, y: { range: (u, lo, hi) => [0, hi * 1.05] } },
    axes: [{ label: 'sector', splits: () => centers, values: () => labels }, { label: 'time RMS [SI]', size: 70 }],
  }, d);
}

// ---------- the metrics table ----------
// Each row: label, unit, value of an answer, and whether lower is better (the change is coloured green
// when it improves, red when it worsens; rows with no better direction show up/down colours).
function metricRows(res) {
  const rows = [];
  rows.push({ group: 'modes at v = 0 (slope of the curve)' });
  for (const m of res.modes.modes) {
    rows.push({ label: `${m.label} f_n`, unit: 'Hz', get: (r) => r.modes.modes.find((x) => x.label === m.label)?.f_n });
    rows.push({ label: `${m.label} zeta`, unit: '-', get: (r) => r.modes.modes.find((x) => x.label === m.label)?.zeta });
  }
  if (res.equiv) {
    rows.push({ group: 'equivalent damping at the sweep road velocity' });
    for (const w of ['body', 'wheel_hop']) {
      if (res.equiv.zeta && res.equiv.zeta[w]) {
        rows.push({ label: `${w} zeta (equivalent)`, unit: '-', get: (r) => r.equiv?.zeta?.[w]?.zeta });
        rows.push({ label: `${w} peak frequency`, unit: 'Hz', get: (r) => r.equiv?.zeta?.[w]?.f_peak_hz });
      }
    }
  }
  rows.push({ group: 'step' });
  const metrics = res.step.metrics;
  for (const [name, m] of Object.entries(metrics)) {
    if (m.overshoot_pct === undefined) continue;
    for (const [key, unit, better] of [['peak', 'm', 'lower'], ['overshoot_pct', '%', 'lower'], ['settling_time', 's', 'lower'],
      ['rise_time', 's', null], ['peak_acceleration', 'm/s²', 'lower'], ['rms_acceleration', 'm/s²', 'lower']]) {
      rows.push({ label: `${name} ${key}`, unit, better, get: (r) => r.step.metrics[name]?.[key], abs: true });
    }
  }
  if (metrics.travel && metrics.travel.min !== undefined) {
    rows.push({ label: 'travel min', unit: 'm', get: (r) => r.step.metrics.travel?.min });
    rows.push({ label: 'travel max', unit: 'm', get: (r) => r.step.metrics.travel?.max });
    rows.push({ label: 'damper force max', unit: 'N', get: (r) => r.step.metrics.damper_force?.max });
  }
  const sw = state.sweeps.get(sweepKey(state.current));
  if (sw) {
    rows.push({ group: 'band time RMS (exact sweep)' });
    for (const [ci, ch] of Object.keys(sw.bands[0].time_rms).entries()) {
      if (ci > 3) break; // displacements and accelerations of body and wheel; the CSV of dampspec sweep has all
      sw.bands.forEach((b, bi) => {
        rows.push({ label: `${ch} ${bandLabel(b)}`, unit: '', better: 'lower',
                    get: (r, setting) => state.sweeps.get(sweepKey(setting))?.bands[bi]?.time_rms[ch] });
      });
    }
  }
  return rows;
}
function fmt(x) {
  if (x === null || x === undefined || !Number.isFinite(x)) return '–';
  const a = Math.abs(x);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(4) : Number(x.toPrecision(5)).toString();
}
function metricsTable(shown) {
  const thead = $('metrics').tHead, tbody = $('metrics').tBodies[0];
  const cols = shown.slice().sort((a, b) => (a.name === 'baseline' ? -1 : b.name === 'baseline' ? 1 : 0));
  thead.innerHTML = '';
  tbody.innerHTML = '';
  thead.append(el('tr', {}, el('th', {}, 'metric'), el('th', {}, 'unit'), ...cols.map((c) => el('th', { style: `color:${c.color}` }, c.name))));
  const base = shown.find((x) => x.name === 'baseline');
  const rows = metricRows(shown[0].res);
  const csv = [['metric', 'unit', ...cols.map((c) => c.name)]];
  for (const r of rows) {
    if (r.group) {
      tbody.append(el('tr', { class: 'group' }, el('td', { colspan: String(cols.length + 2) }, r.group)));
      continue;
    }
    const tr = el('tr', { 'data-metric': r.label }, el('td', {}, r.label), el('td', {}, r.unit));
    const line = [r.label, r.unit];
    for (const c of cols) {
      const val = r.get(c.res, c.setting);
      const td = el('td', { 'data-col': c.name, 'data-value': val === undefined || val === null ? '' : String(val) }, fmt(val));
      line.push(val === undefined || val === null ? '' : String(val));
      if (base && c !== base && r.get && Number.isFinite(val)) {
        const b = r.get(base.res, base.setting);
        if (Number.isFinite(b) && b !== 0 && val !== b) {
          const change = r.abs ? (Math.abs(val) - Math.abs(b)) / Math.abs(b) : (val - b) / Math.abs(b);
          td.className = r.better === 'lower' ? (change < 0 ? 'better' : 'worse') : (change > 0 ? 'up' : 'down');
          td.append(el('span', { class: 'delta' }, `${change > 0 ? '+' : ''}${(100 * change).toFixed(1)}%`));
        }
      }
      tr.append(td);
    }
    tbody.append(tr);
    csv.push(line);
  }
  state.metricsCsv = csv;
}

// ---------- runs in the background (jobs) ----------
async function startJob(kind, request, done) {
  if (state.job) return;
  const res = await fetch('/api/jobs', { method: 'POST', body: JSON.stringify({ kind, request }) });
  const a = await res.json();
  if (!res.ok) { showError(`${a.field ? a.field + ': ' : ''}${a.error}`); return; }
  state.job = { id: a.id, kind };
  state.lastJob = a.id;
  $('cancel-job').disabled = false;
  $('job-note').textContent = `${kind} running`;
  const poll = async () => {
    if (!state.job || state.job.id !== a.id) return;
    const st = await (await fetch(`/api/jobs/${a.id}`)).json();
    if (!state.job || state.job.id !== a.id) return; // cancelled while asking
    $('job-progress').max = st.total || 1;
    $('job-progress').value = st.done || 0;
    if (st.state === 'running') {
      $('job-note').textContent = `${kind} running: ${st.done} of ${st.total} ${kind === 'design' ? 'evaluations' : kind === 'doe' ? 'runs' : ''}`;
      state.job.timer = setTimeout(poll, 100);
      return;
    }
    state.job = null;
    $('cancel-job').disabled = true;
    if (st.state === 'done') {
      const result = await (await fetch(`/api/jobs/${a.id}/result`)).json();
      await fetch(`/api/jobs/${a.id}`, { method: 'DELETE' });
      $('job-note').textContent = `${kind} done: ${st.done} ${kind === 'design' ? 'evaluations' : kind === 'doe' ? 'runs' : 'of ' + st.total}`;
      done(result);
    } else {
      $('job-note').textContent = `${kind} ${st.state}${st.error ? ': ' + st.error : ''}`;
    }
  };
  poll();
}
function buildJobs() {
  $('cancel-job').onclick = async () => {
    if (!state.job) return;
    const id = state.job.id;
    clearTimeout(state.job.timer);
    state.job = null;
    const st = await (await fetch(`/api/jobs/${id}`, { method: 'DELETE' })).json();
    $('cancel-job').disabled = true;
    $('job-progress').value = 0;
    $('job-note').textContent = `${st.kind || 'job'} cancelled after ${st.done} of ${st.total}`;
    document.body.dataset.job = 'cancelled';
  };
  $('run-sweep').onclick = () => {
    const todo = [{ setting: state.current }];
    if (state.baseline) todo.push(state.baseline);
    todo.push(...state.candidates);
    const next = () => {
      const item = todo.shift();
      if (!item) { changed(); return; }
      const key = sweepKey(item.setting);
      if (state.sweeps.has(key)) { next(); return; }
      const sw = state.info.study.load_cases.find((c) => c.fields.sweep !== undefined);
      const law = sw ? { sweep: sw.fields.sweep, 'sweep-law': sw.fields['sweep-law'] } : { sweep: '0.1:20:100' };
      startJob('sweep', { ...carFields(item.setting), ...law, velocity: item.setting.load.velocity }, (r) => {
        state.sweeps.set(key, r);
        next();
      });
    };
    next();
  };
  $('run-doe').onclick = () => {
    const factor = $('doe-factors').value.split(/[,;]\s*(?=[a-z_]+=)/i).map((x) => x.trim()).filter(Boolean);
    const req = { ...carFields(state.current), step: state.current.load.step, duration: state.current.load.duration, factor };
    startJob('doe', req, (r) => { state.doe = r; state.doeRequest = req; changed(); });
  };
  $('run-design').onclick = () => {
    const list = (id) => $(id).value.split(/[,;]\s*(?=[a-z_]+[=.])/i).map((x) => x.trim()).filter(Boolean);
    const car = carFields(state.current);
    delete car['mount-damper']; // a design keeps one curve at every mount
    const req = { ...car, step: state.current.load.step, duration: state.current.load.duration,
                  free: list('design-free'), target: $('design-target').value.split(';').map((x) => x.trim()).filter(Boolean),
                  budget: 200 };
    req.budget = Number($('design-budget').value) || 200;
    if ($('design-objective').value.trim()) req[$('design-goal').value] = $('design-objective').value.trim();
    startJob('design', req, (r) => {
      state.design = r;
      $('export-spec').disabled = false;
      // The designed curve joins the comparison as a candidate.
      const m = /^rebound:([^/]+)\/compression:(.+)$/.exec(r.damper.spec);
      if (m && state.candidates.length < 4) {
        const setting = clone(state.current);
        setting.damper = damperFromFields({ rebound: m[1], compression: m[2] });
        const used = new Set(state.candidates.map((c) => c.color));
        state.candidates.push({ name: 'design', setting, color: CANDIDATE_COLORS.find((c) => !used.has(c)) });
        renderCandidates();
      }
      changed();
    });
  };
}

// ---------- export ----------
function download(name, type, text) {
  const a = el('a', { href: URL.createObjectURL(new Blob([text], { type })), download: name });
  document.body.append(a);
  a.click();
  a.remove();
}
function studyYaml() {
  const all = [{ name: 'current', setting: state.current }];
  if (state.baseline) all.unshift({ name: 'baseline', setting: state.baseline.setting });
  state.candidates.forEach((c, i) => all.push({ name: `candidate_${i + 1}`, setting: c.setting }));
  const s = state.current;
  const lines = ['# dampspec study exported by dampspec serve', 'title: dampspec serve export', 'vehicle:', `  model: ${s.model}`];
  for (const [k, v] of Object.entries(s.params)) lines.push(`  ${k}: ${v}`);
  lines.push('dampers:');
  for (const d of all) {
    if (d.setting.damper.table) continue; // uploaded tables live in the server's scratch folder only
    lines.push(`  ${d.name}:`);
    for (const side of SIDES) {
      const x = d.setting.damper[side];
      lines.push(`    ${side}: {ls: ${x.ls}, hs: ${x.hs}, knee: ${x.knee}}`);
    }
  }
  for (const d of all) {
    const own = ownMounts(d.setting);
    // Study files take one curve at every mount; a mount's own curve is the CLI's --mount-damper.
    if (own.length) lines.push(`# ${d.name}: ${own.map((m) => `--mount-damper ${m}=${specText(d.setting.mounts[m])}`).join(' ')}`);
  }
  lines.push('load_cases:', '  step:', `    step: ${s.load.step}`, `    duration: ${s.load.duration}`);
  lines.push('analyses:', '  modes: true', '  frf: {fmin: 0.1, fmax: 30, points: 300}', '  step: {load_case: step}');
  return lines.join('\n') + '\n';
}
function buildExport() {
  $('export-study').onclick = () => download('dampspec-study.yaml', 'text/yaml', studyYaml());
  $('export-table').onclick = () => {
    const last = state.last;
    if (!last) return;
    for (const x of last.shown) {
      const c = x.res.curve;
      const text = 'velocity [m/s],force [N]\n' + c.velocity.map((v, i) => `${v},${c.force[i]}`).join('\n') + '\n';
      download(`dyno-${x.name.replace(/\s+/g, '_')}.csv`, 'text/csv', text);
    }
  };
  // The supplier's table: one row per signed spec velocity, compression first (as spec.csv of dampspec design).
  $('export-spec').onclick = () => {
    const r = state.design;
    if (!r) return;
    const rows = [];
    for (const x of r.spec.slice().reverse()) rows.push([-x.velocity, x.compression.force, x.compression.min, x.compression.max]);
    rows.push([0, 0, 0, 0]);
    for (const x of r.spec) rows.push([x.velocity, x.rebound.force, x.rebound.min, x.rebound.max]);
    download('spec.csv', 'text/csv', '# damper specification from dampspec serve (dampspec design)\n' +
             'velocity [m/s],force [N],force_min [N],force_max [N]\n' + rows.map((q) => q.join(',')).join('\n') + '\n');
  };
  $('export-metrics').onclick = () => {
    if (!state.metricsCsv) return;
    download('dampspec-metrics.csv', 'text/csv', state.metricsCsv.map((r) => r.join(',')).join('\n') + '\n');
  };
}

// ---------- start ----------
async function start() {
  try {
    const res = await fetch('/api/info');
    state.info = await res.json();
  } catch (e) {
    showError(`cannot reach the server: ${e.message}`);
    return;
  }
  const st = state.info.study;
  $('study-title').textContent = `${st.title} (${st.source})`;
  const params = {};
  for (const p of state.info.models[st.vehicle.model]) params[p.name] = st.vehicle[p.name];
  const knee = st.dampers.find((d) => d.fields.rebound && String(d.fields.rebound).includes(',')) || st.dampers[0];
  const step = st.load_cases.find((c) => c.fields.step !== undefined);
  const sweep = st.load_cases.find((c) => c.fields.sweep !== undefined);
  state.current = {
    model: st.vehicle.model, params,
    damper: damperFromFields(knee ? knee.fields : { cs: 2113.62 }),
    mounts: {},
    load: { step: step ? step.fields.step : 0.05, duration: step ? step.fields.duration : 5,
            velocity: sweep && sweep.fields.velocity !== undefined ? sweep.fields.velocity : 0.3 },
  };
  if (st.dampers[0]) state.baseline = { name: 'baseline', setting: { ...clone(state.current), damper: damperFromFields(st.dampers[0].fields) } };
  buildVehicle();
  buildLoad();
  buildDamper();
  buildMounts();
  if (knee) $('damper-source').value = String(st.dampers.indexOf(knee));
  buildCompare();
  buildJobs();
  buildExport();
  renderCandidates();
  changed();
}
start();
