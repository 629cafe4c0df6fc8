// api_test.mjs: the JSON API of `dampspec serve` against the CLI (issue 14). Starts the server on a free
// loopback port and checks every endpoint's answer against `dampspec CMD --json` for the same flags, byte
// for byte; then the requests it must refuse (400 naming the field: over 1 MiB, bad JSON, unknown
// fields, out-of-range values, oversized runs), the upload of dyno tables (a bad one leaves no file),
// jobs (progress, result, cancel), many clients at once, and a clean shutdown that removes the scratch
// folder. usage: node api_test.mjs DAMPSPEC SCRATCH_DIR   (exit 0 pass, 1 fail)
// SPDX-License-Identifier: MIT
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { startServer } from './server.mjs';

const [dampspec, scratch] = process.argv.slice(2);
fs.rmSync(scratch, { recursive: true, force: true });
fs.mkdirSync(scratch, { recursive: true });
const tmp = path.join(scratch, 'tmp');
fs.mkdirSync(tmp);

let passed = 0, failed = 0;
function check(ok, name, detail) {
  if (ok) {
    passed++;
    console.log(`ok ${passed + failed} ${name}`);
  } else {
    failed++;
    console.log(`not ok ${passed + failed} ${name}${detail ? `\n  ${detail}` : ''}`);
  }
}

// The CLI flags of a request: each key is the flag's name; a list is comma-joined; numbers are written as
// JSON writes them (the shortest text that reads back exactly), so both front ends read the same doubles.
function flags(req) {
  const out = [];
  for (const [k, v] of Object.entries(req)) {
    if (k === 'factor' || k === 'response' || k === 'mount-damper') v.forEach((x) => out.push(`--${k}`, x));
    else if (v === true) out.push(`--${k}`);
    else out.push(`--${k}`, Array.isArray(v) ? v.map(String).join(',') : String(v));
  }
  return out;
}
function cli(cmd, args) {
  return execFileSync(dampspec, [cmd, '--json', ...args], { encoding: 'utf8' });
}
async function post(server, endpoint, body) {
  const res = await fetch(server.url + endpoint, { method: 'POST', body: typeof body === 'string' ? body : JSON.stringify(body) });
  return { status: res.status, text: await res.text() };
}

const server = await startServer(dampspec, [], { TMPDIR: tmp });
try {
  // Every endpoint against the CLI, bit for bit.
  const knee = { rebound: '3000,1200,0.1', compression: '1500,600,0.1' };
  const cases = [
    ['modes', {}],
    ['modes', { ...knee, ms: 512.5, ks: 25000.25 }],
    ['modes', { model: 'quarter1', ms: 439.38, cs: 1800 }],
    ['modes', { model: 'half-roll', kr: 12000, ...knee }],
    ['modes', { model: 'half-pitch', speed: 17.5, rebound: '2536.344', compression: '1690.896' }],
    ['modes', { model: 'full', 'k-front': 25000, ...knee }],
    ['frf', { model: 'full', points: 20 }],
    ['modes', { ...knee, equivalent: 'harmonic:0.3' }],
    ['modes', { model: 'full', ...knee, equivalent: 'gaussian:0.2' }],
    ['frf', { ...knee, 'quasi-linear': true, velocity: 0.2, points: 30 }],
    ['frf', { model: 'half-roll', ...knee, 'quasi-linear': true, amplitude: 0.01, phase: 'anti', fmin: 0.5, fmax: 12, points: 20 }],
    ['frf', { model: 'full', ...knee, 'quasi-linear': true, velocity: 0.1, points: 12 }],
    ['modes', { model: 'full', ...knee, 'mount-damper': ['front=rebound:3500,1400,0.1/compression:1700,700,0.1', 'rl=2500'] }],
    ['modes', { model: 'half-pitch', 'mount-damper': ['rear=2500'], equivalent: 'harmonic:0.2' }],
    ['frf', { model: 'half-roll', 'mount-damper': ['left=3000'], points: 20 }],
    ['frf', { model: 'half-pitch', ...knee, 'mount-damper': ['rear=1800'], 'quasi-linear': true, velocity: 0.2, points: 15 }],
    ['simulate', { model: 'half-pitch', step: 0.04, duration: 2, 'mount-damper': ['rear=rebound:3000,1200,0.1/compression:1500,600,0.1'] }],
    ['sweep', { model: 'half-roll', sweep: '0.5:10:20', velocity: 0.05, rate: 200, 'mount-damper': ['right=2500'] }],
    ['doe', { model: 'half-pitch', step: 0.04, duration: 2, rebound: '2113.62,1000,0.1', 'mount-damper': ['rear=rebound:2500,1000,0.1/compression:1500,600,0.1'],
              factor: ['ls=1500:3000', 'm=900:1100'] }],
    ['simulate', { model: 'full', step: 0.03, duration: 1 }],
    ['frf', { fmin: 0.5, fmax: 15, points: 37, ...knee }],
    ['frf', { freq: [0.5, 1.1, 10, 11.3] }],
    ['frf', { model: 'half-roll', phase: 'anti', points: 20 }],
    ['simulate', { step: 0.05, ...knee, duration: 3 }],
    ['simulate', { step: -0.03, ramp: 0.02, cs: 2500, duration: 2, rate: 2000 }],
    ['simulate', { sweep: '0.5:15:20', velocity: 0.1, ...knee, duration: 22, rate: 500 }],
    ['simulate', { model: 'half-roll', step: 0.04, phase: 'anti', duration: 2 }],
    ['sweep', { sweep: '0.5:15:30', velocity: 0.1, ...knee, rate: 500 }],
    ['doe', { step: 0.05, duration: 3, rebound: '2113.62,1000,0.1', factor: ['hs=500:2000', 'ls=1500:4000', 'knee=0.05:0.15'] }],
    ['doe', { sweep: '0.5:15:30', velocity: 0.1, rate: 400, rebound: '2113.62,1000,0.1', factor: ['hs=500:2000', 'ms=400:480'],
              response: ['wheel_displacement.time_rms@8:15', 'body_acceleration.time_rms@1:3'], center: true }],
    ['sweep', { sweep: '1:12:20', amplitude: 0.01, cs: 3000, rate: 400, duration: 25, bands: '1:3,3:8,8:12' }],
    ['sweep', { model: 'half-roll', sweep: '0.5:10:20', velocity: 0.05, phase: 'anti', rate: 200, estimator: 'welch', nfft: 1024 }],
  ];
  for (const [cmd, req] of cases) {
    const api = await post(server, `/api/${cmd}`, req);
    const want = cli(cmd, flags(req));
    check(api.status === 200 && api.text === want, `/api/${cmd} ${JSON.stringify(req)} equals dampspec ${cmd} --json`,
          api.status !== 200 ? api.text : `first difference at byte ${[...api.text].findIndex((c, i) => c !== want[i])}`);
  }

  // A design: the CLI's document, every byte but the solver's wall time.
  {
    const req = { step: 0.05, duration: 3, ...knee, free: ['ls=1500:4000', 'knee=0.05:0.15'],
                  target: ['body.overshoot_pct <= 40'], minimize: 'body.peak_acceleration', budget: 40 };
    const args = ['--step', '0.05', '--duration', '3', '--rebound', knee.rebound, '--compression', knee.compression,
                  '--free', 'ls=1500:4000', '--free', 'knee=0.05:0.15', '--target', 'body.overshoot_pct <= 40',
                  '--minimize', 'body.peak_acceleration', '--budget', '40'];
    const wall = (t) => t.replace(/"wall_s": [^,\n]*/, '"wall_s": WALL');
    const api = await post(server, '/api/design', req);
    const want = cli('design', args);
    check(api.status === 200 && wall(api.text) === wall(want) && /"wall_s"/.test(want),
          '/api/design equals dampspec design --json (but the wall time)', api.text.slice(0, 300));
    const job = JSON.parse((await post(server, '/api/jobs', { kind: 'design', request: req })).text);
    let st = 'running';
    for (let i = 0; i < 600 && st === 'running'; i++) {
      st = JSON.parse(await (await fetch(`${server.url}/api/jobs/${job.id}`)).text()).state;
      if (st === 'running') await new Promise((r) => setTimeout(r, 50));
    }
    const res = await (await fetch(`${server.url}/api/jobs/${job.id}/result`)).text();
    check(st === 'done' && wall(res) === wall(want), 'a design job: done, its result equals dampspec design --json');
    const fin = JSON.parse(await (await fetch(`${server.url}/api/jobs/${job.id}`)).text());
    const evals = JSON.parse(want).solver.evaluations;
    check(fin.done === evals && fin.total >= 40 && Number.isInteger(evals) && evals > 1,
          'a design job\'s progress counts its exact evaluations', JSON.stringify(fin) + ` evaluations ${evals}`);
  }

  // A quasi-linear frf as a job: the endpoint's keys, the CLI's answer.
  {
    const req = { ...knee, 'quasi-linear': true, velocity: 0.25, points: 25 };
    const job = JSON.parse((await post(server, '/api/jobs', { kind: 'frf', request: req })).text);
    let st = 'running';
    for (let i = 0; i < 400 && st === 'running'; i++) {
      st = JSON.parse(await (await fetch(`${server.url}/api/jobs/${job.id}`)).text()).state;
      if (st === 'running') await new Promise((r) => setTimeout(r, 10));
    }
    const res = await (await fetch(`${server.url}/api/jobs/${job.id}/result`)).text();
    check(st === 'done' && res === cli('frf', flags(req)), 'a quasi-linear frf job equals dampspec frf --quasi-linear --json');
    await fetch(`${server.url}/api/jobs/${job.id}`, { method: 'DELETE' });
    const bad = await post(server, '/api/jobs', { kind: 'modes', request: { equivalent: 'harmonic:0' } });
    check(bad.status === 400 && JSON.parse(bad.text).field === 'equivalent', 'a modes job with a bad equivalent level: 400 naming it');
  }

  // A DoE job: progress counts its runs; the result equals dampspec doe --json.
  {
    const req = { step: 0.05, duration: 2, rebound: '2113.62,1000,0.1', factor: ['hs=500:2000', 'ls=1500:4000', 'knee=0.05:0.15'] };
    const job = JSON.parse((await post(server, '/api/jobs', { kind: 'doe', request: req })).text);
    const seen = new Set();
    let st = { state: 'running' };
    for (let i = 0; i < 1200 && st.state === 'running'; i++) {
      st = JSON.parse(await (await fetch(`${server.url}/api/jobs/${job.id}`)).text());
      seen.add(st.done);
      if (st.state === 'running') await new Promise((r) => setTimeout(r, 10));
    }
    const res = await (await fetch(`${server.url}/api/jobs/${job.id}/result`)).text();
    check(st.state === 'done' && st.done === 8 && st.total === 8 && res === cli('doe', flags(req)),
          'a DoE job: progress 8 of 8 runs, its result equals dampspec doe --json', `${JSON.stringify(st)} seen ${[...seen]}`);
    await fetch(`${server.url}/api/jobs/${job.id}`, { method: 'DELETE' });
  }

  // Cancelling a long DoE and a long design stops them between runs: the status of the stopped job shows
  // a few more runs than when DELETE was sent (those already under way), far fewer than asked for (a job
  // whose cancel went unheard counts them all: 256 runs, or at least the design's 512 start points),
  // nothing else of it is kept, and DELETE then drops it.
  for (const [kind, req, what] of [
    ['doe', { step: 0.05, duration: 5, rebound: '2113.62,1000,0.1',
              factor: ['hs=500:2000', 'ls=1500:4000', 'knee=0.05:0.15', 'ms=400:480', 'ks=20000:30000', 'mu=40:50',
                       'kt=150000:200000', 'ct=0:50'] },
     '256 runs'],
    ['design', { step: 0.05, duration: 5, rebound: '3000,1200,0.1', compression: '1500,600,0.1',
                 free: ['ls=1500:4000', 'knee=0.05:0.15'], minimize: 'body.peak_acceleration', budget: 5000 },
     '5000 evaluations'],
  ]) {
    const count = () => fs.readdirSync(tmp).map((d) => fs.readdirSync(path.join(tmp, d)).length).reduce((a, b) => a + b, 0);
    const before = count();
    const start = await post(server, '/api/jobs', { kind, request: req });
    const id = start.status === 202 ? JSON.parse(start.text).id : 0;
    let st = { state: 'running', done: 0 };
    for (let i = 0; i < 20000 && st.state === 'running' && !(st.done > 0); i++) {
      st = JSON.parse(await (await fetch(`${server.url}/api/jobs/${id}`)).text());
    }
    const del = JSON.parse(await (await fetch(`${server.url}/api/jobs/${id}`, { method: 'DELETE' })).text());
    let end = del;
    for (let i = 0; i < 20000 && end.state === 'cancelled' && !end.stopped; i++) {
      end = JSON.parse(await (await fetch(`${server.url}/api/jobs/${id}`)).text());
      if (!end.stopped) await new Promise((r) => setTimeout(r, 20));
    }
    const result = await fetch(`${server.url}/api/jobs/${id}/result`);
    await fetch(`${server.url}/api/jobs/${id}`, { method: 'DELETE' });
    const gone = (await fetch(`${server.url}/api/jobs/${id}`)).status === 404;
    const again = await post(server, '/api/jobs', { kind: 'modes', request: {} });
    const files = count();
    check(start.status === 202 && st.state === 'running' && st.done > 0 && del.state === 'cancelled' &&
          end.state === 'cancelled' && end.stopped === true && end.done < st.done + 40 && end.done < 200 && result.status === 409 &&
          gone && again.status === 202 && files === before,
          `a cancelled ${kind} (${what}) stops between runs and leaves nothing behind`,
          `${start.text} ${JSON.stringify(st)} end ${JSON.stringify(end)} result ${result.status} gone ${gone} again ${again.status} files ${before} -> ${files}`);
  }

  // Channels: the numbers simulate --csv writes (every sample).
  {
    const req = { step: 0.05, ...knee, duration: 1 };
    const api = JSON.parse((await post(server, '/api/channels', { ...req, channels: ['time', 'body_acceleration', 'damper_force'] })).text);
    const csvPath = path.join(scratch, 'run.csv');
    execFileSync(dampspec, ['simulate', ...flags(req), '--csv', csvPath]);
    const rows = fs.readFileSync(csvPath, 'utf8').trim().split('\n');
    const head = rows[0].split(',').map((h) => h.replace(/ \[.*\]$/, ''));
    let same = api.samples === rows.length - 1;
    for (const name of ['time', 'body_acceleration', 'damper_force']) {
      const col = head.indexOf(name);
      same = same && api.channels[name].data.every((x, i) => x === Number(rows[i + 1].split(',')[col]));
    }
    check(same, '/api/channels equals dampspec simulate --csv, every sample');
  }

  // The F-v curve: forces of the curve the CLI prints as its SPEC.
  {
    const api = JSON.parse((await post(server, '/api/curve', { ...knee, vmax: 0.5, points: 11 })).text);
    const spec = JSON.parse(cli('modes', flags(knee))).damper;
    const f = (v) => (v >= 0 ? (v <= 0.1 ? 3000 * v : 300 + 1200 * (v - 0.1)) : (v >= -0.1 ? 1500 * v : -150 + 600 * (v + 0.1)));
    check(api.damper === spec && api.velocity.length === 11 &&
          api.force.every((x, i) => Math.abs(x - f(api.velocity[i])) <= 1e-9 * 1000),
          '/api/curve: the knee curve in closed form, named by the CLI\'s SPEC');
  }

  // The quasi-linear response of a linear damper is its linear response, and its effective zeta the modes'.
  {
    const lin = { cs: 2113.62, fmin: 0.5, fmax: 15, points: 40 };
    const eq = JSON.parse((await post(server, '/api/equiv', { ...lin, velocity: 0.2 })).text);
    const frf = JSON.parse(cli('frf', flags(lin)));
    const modes = JSON.parse(cli('modes', ['--cs', '2113.62']));
    const rel = (a, b) => Math.abs(a - b) / Math.abs(b);
    const worst = Math.max(...frf.transmissibility.mag.map((m, i) => rel(eq.frf.transmissibility.mag[i], m)));
    check(worst < 1e-12 && rel(eq.zeta.body.zeta, modes.modes[0].zeta) < 1e-9 && eq.c_eq.every((c) => rel(c, 2113.62) < 1e-12),
          `/api/equiv of a linear damper: its linear response (worst ${worst.toExponential(2)}) and the modes' zeta`);
    const knee = JSON.parse((await post(server, '/api/equiv', { rebound: '3000,1200,0.1', compression: '1500,600,0.1', velocity: 0.3, points: 30 })).text);
    check(knee.zeta.body.zeta < JSON.parse(cli('modes', ['--rebound', '3000,1200,0.1', '--compression', '1500,600,0.1'])).modes[0].zeta,
          '/api/equiv of a knee curve at 0.3 m/s: less body damping than its slope at v = 0');
  }

  // Dyno table upload: the modes of an uploaded table equal the CLI's with --damper-table.
  {
    const table = 'velocity [m/s],force [N]\n-1,-1450\n-0.1,-300\n0,0\n0.1,380\n1,1460\n';
    const file = path.join(scratch, 'dyno.csv');
    fs.writeFileSync(file, table);
    const up = await post(server, '/api/table', table);
    const name = up.status === 200 ? JSON.parse(up.text).name : '';
    const api = await post(server, '/api/modes', { 'damper-table': name });
    check(api.status === 200 && api.text === cli('modes', ['--damper-table', file]),
          '/api/table then damper-table: equals dampspec modes --damper-table');
    const before = fs.readdirSync(tmp).map((d) => fs.readdirSync(path.join(tmp, d)).length).reduce((a, b) => a + b, 0);
    const bad = await post(server, '/api/table', 'velocity,force\n0,0\n0.1,-5\n0.2,3\n');
    const after = fs.readdirSync(tmp).map((d) => fs.readdirSync(path.join(tmp, d)).length).reduce((a, b) => a + b, 0);
    check(bad.status === 400 && JSON.parse(bad.text).field === 'body' && after === before,
          'a bad dyno table: 400, and no file left behind', `${bad.status} ${bad.text} files ${before} -> ${after}`);
  }

  // Refused requests: 400 and a message naming the field.
  const refused = [
    ['/api/modes', '{"ks": 5', 'body', 'bad JSON'],
    ['/api/modes', '[1, 2]', 'body', 'not an object'],
    ['/api/modes', '{"ms": 400, "ms": 500}', 'body', 'a duplicate key'],
    ['/api/modes', { kss: 5 }, 'kss', 'an unknown field'],
    ['/api/modes', { step: 0.05 }, 'step', 'a field the endpoint does not take'],
    ['/api/modes', { ks: -5 }, 'ks', 'an out-of-range value'],
    ['/api/modes', { ms: 'heavy' }, 'ms', 'a string for a number'],
    ['/api/modes', { ix: 800 }, 'ix', 'a parameter of another model'],
    ['/api/modes', { rebound: '3000,1200' }, 'rebound', 'two numbers for a side'],
    ['/api/modes', { cs: 2000, rebound: '3000' }, 'cs', 'two damper forms'],
    ['/api/modes', { 'damper-table': '../../etc/passwd' }, 'damper-table', 'a path for a table name'],
    ['/api/modes', { 'damper-table': 'nosuch' }, 'damper-table', 'an unknown table'],
    ['/api/frf', { points: 1000000 }, 'points', 'too many frequencies'],
    ['/api/frf', { fmin: 10, fmax: 1 }, 'fmin', 'fmin above fmax'],
    ['/api/frf', { phase: 'anti' }, 'phase', 'phase on a quarter car'],
    ['/api/modes', { equivalent: 'harmonic:-1' }, 'equivalent', 'a bad equivalent level'],
    ['/api/modes', { model: 'half-roll', 'mount-damper': ['front=2000'] }, 'mount-damper', 'a mount the model lacks'],
    ['/api/modes', { model: 'half-roll', 'mount-damper': 'left=abc' }, 'mount-damper', 'a bad curve at a mount'],
    ['/api/modes', { model: 'half-roll', 'mount-damper': ['left'] }, 'mount-damper', 'a mount-damper without its curve'],
    ['/api/design', { model: 'half-roll', step: 0.05, 'mount-damper': ['left=2500'], free: 'ls=1500:4000', minimize: 'bounce.peak' }, 'mount-damper', 'a mount-damper in a design'],
    ['/api/modes', { equivalent: 0.3 }, 'equivalent', 'a number for the equivalent level'],
    ['/api/frf', { 'quasi-linear': true }, 'quasi-linear', 'quasi-linear without its road'],
    ['/api/frf', { 'quasi-linear': 'yes', velocity: 0.2 }, 'quasi-linear', 'quasi-linear not a boolean'],
    ['/api/frf', { velocity: 0.2 }, 'velocity', 'a road velocity without quasi-linear'],
    ['/api/simulate', { step: 0.05, duration: 10000 }, 'duration', 'an oversized run'],
    ['/api/simulate', { step: 0.05, rate: -1 }, 'rate', 'a negative rate'],
    ['/api/simulate', {}, 'step', 'no road input'],
    ['/api/simulate', { sweep: '1:0.5:10', velocity: 0.1 }, 'sweep', 'a sweep going down'],
    ['/api/simulate', { sweep: '0.5:15:20' }, 'amplitude', 'a sweep without amplitude'],
    ['/api/channels', { step: 0.05, channels: ['nosuch'] }, 'channels', 'an unknown channel'],
    ['/api/jobs', { kind: 'simulate', request: { step: 0.05, duration: 5000 } }, 'duration', 'an oversized job'],
    ['/api/jobs', { kind: 'format-disk' }, 'kind', 'an unknown job kind'],
    ['/api/jobs', { kind: 'simulate', request: { step: 0.05, duration: 5, 'max-memory': 1e5 } }, 'duration',
     'a job over the shared memory budget (max-memory, as the CLI\'s --max-memory)'],
    ['/api/simulate', { step: 0.05, 'max-memory': -1 }, 'max-memory', 'a negative memory budget'],
    ['/api/equiv', { velocity: -0.3 }, 'velocity', 'a negative road velocity'],
    ['/api/sweep', { step: 0.05 }, 'sweep', 'a sweep analysis of a step'],
    ['/api/design', { step: 0.05, target: ['body.overshoot_pct <= 40'] }, 'free', 'a design without free variables'],
    ['/api/doe', { step: 0.05, factor: ['nosuch=1:2'] }, 'factor', 'a DoE factor that does not exist'],
    ['/api/doe', { step: 0.05, factor: ['ls=1500:4000'], response: ['body.nosuch'] }, 'response', 'a DoE response that does not exist'],
    ['/api/doe', { step: 0.05 }, 'factor', 'a DoE without factors'],
    ['/api/jobs', { kind: 'doe', request: { step: 0.05, factor: ['ls=4000:1500'] } }, 'factor', 'a DoE job with a bad factor'],
    ['/api/jobs', { kind: 'design', request: { step: 0.05, free: 'ls=1500:4000', minimize: 'body.peak', budget: 1e6 } }, 'budget', 'an oversized design job'],
    ['/api/design', { step: 0.05, free: 'ls=1500:4000', target: ['body.overshoot <= 40'] }, 'metric', 'a design target naming no metric'],
    ['/api/design', { step: 0.05, free: 'ls=1500:4000', target: ['body.overshoot_pct < 40'] }, 'target', 'a design target with <'],
    ['/api/design', { step: 0.05, free: 'ls=1500:4000', minimize: 'body.peak', budget: 1e6 }, 'budget', 'an oversized design'],
    ['/api/design', { free: 'ls=1500:4000', minimize: 'body.peak' }, 'step', 'a design without a load case'],
    ['/api/sweep', { sweep: '0.5:15:30', velocity: 0.1, rate: 20 }, 'rate', 'a sweep past the Nyquist frequency'],
    ['/api/sweep', { sweep: '0.5:15:30', velocity: 0.1, duration: 10 }, 'duration', 'a record shorter than the sweep'],
    ['/api/sweep', { sweep: '0.5:15:30', velocity: 0.1, bands: '0:1,x' }, 'bands', 'bad bands'],
    ['/api/sweep', { sweep: '0.5:15:30', velocity: 0.1, nfft: 1024 }, 'nfft', 'nfft for the swept-sine estimate'],
    ['/api/jobs', { kind: 'sweep', request: { sweep: '0.1:20:3000', velocity: 0.1 } }, 'duration', 'an oversized sweep job'],
    ['/api/equiv', { velocity: 0.3, amplitude: 0.01 }, 'amplitude', 'velocity and amplitude together'],
  ];
  for (const [endpoint, body, field, what] of refused) {
    const r = await post(server, endpoint, body);
    let j = {};
    try { j = JSON.parse(r.text); } catch { /* checked below */ }
    check(r.status === 400 && j.field === field && typeof j.error === 'string' && j.error.length > 0,
          `${what}: 400 naming ${field}`, `${r.status} ${r.text}`);
  }
  {
    const big = JSON.stringify({ freq: Array(200000).fill(1.2345678) });
    const r = await post(server, '/api/frf', big);
    check(r.status === 400 && JSON.parse(r.text).field === 'body' && big.length > 1048576, 'a body over 1 MiB: 400', r.text);
    const g = await fetch(server.url + '/api/modes');
    check(g.status === 405, 'GET of a POST endpoint: 405');
    const n = await fetch(server.url + '/api/nosuch', { method: 'POST', body: '{}' });
    check(n.status === 404, 'an unknown endpoint: 404');
    const page = await fetch(server.url + '/');
    const html = await page.text();
    check(page.status === 200 && /<html/i.test(html) && !/https?:\/\//.test(html.replace(/http:\/\/www\.w3\.org[^"']*/g, '')),
          'the page is served and names no outside address');
  }

  // Jobs: a run in a worker thread, progress, the result equal to the CLI's, cancel.
  {
    const req = { sweep: '0.5:15:60', velocity: 0.1, ...knee, duration: 62 };
    const start = await post(server, '/api/jobs', { kind: 'simulate', request: req });
    const id = JSON.parse(start.text).id;
    // Other requests are answered while the job runs.
    const quick = await post(server, '/api/modes', {});
    let state = 'running';
    for (let i = 0; i < 400 && state === 'running'; i++) {
      state = JSON.parse(await (await fetch(`${server.url}/api/jobs/${id}`)).text()).state;
      if (state === 'running') await new Promise((r) => setTimeout(r, 25));
    }
    const result = await (await fetch(`${server.url}/api/jobs/${id}/result`)).text();
    check(start.status === 202 && quick.status === 200 && state === 'done' && result === cli('simulate', flags(req)),
          'a simulate job: 202, done, its result equals dampspec simulate --json', `${start.text} ${state}`);
    const del = await fetch(`${server.url}/api/jobs/${id}`, { method: 'DELETE' });
    const gone = await fetch(`${server.url}/api/jobs/${id}`);
    check(del.status === 200 && gone.status === 404, 'DELETE drops a finished job');
    const s2 = JSON.parse((await post(server, '/api/jobs', { kind: 'simulate', request: req })).text);
    const c2 = JSON.parse(await (await fetch(`${server.url}/api/jobs/${s2.id}`, { method: 'DELETE' })).text());
    const g2 = await fetch(`${server.url}/api/jobs/${s2.id}`);
    check(c2.state === 'cancelled' && (g2.status === 404 || JSON.parse(await g2.text()).state === 'cancelled'),
          'DELETE cancels a running job');
  }

  // Many clients at once: each gets the answer to its own request.
  {
    const reqs = Array.from({ length: 24 }, (_, i) => ({ ms: 300 + 17.25 * i, rebound: `${2000 + 50 * i},900,0.1`, step: 0.05, duration: 2 }));
    const answers = await Promise.all(reqs.map((r) => post(server, '/api/simulate', r)));
    const ok = answers.every((a, i) => a.status === 200 && a.text === cli('simulate', flags(reqs[i])));
    check(ok, '24 clients at once: every answer equals the CLI\'s for its own request');
  }
} finally {
  const { code, signal } = await server.stop();
  check(code === 0 && signal === null, 'SIGTERM: a clean shutdown, exit 0', `code ${code} signal ${signal}`);
  check(/stopping/.test(server.output()) && fs.readdirSync(tmp).length === 0, 'the scratch folder is removed on exit');
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
