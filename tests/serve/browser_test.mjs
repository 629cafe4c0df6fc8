// browser_test.mjs: the page of `dampspec serve` in a real browser (Debian's Chromium driven by
// playwright-core; it never downloads a browser). Loads the page from a server on a free loopback port,
// moves the rebound low-speed slider with the mouse and drags a knee point on the F-v plot, and checks
// that the metrics table and the plots changed to the numbers the API gives for the new setting, that
// the change from the baseline is coloured; runs a DoE on the current setting and watches its progress
// bar count the runs, checks its Pareto chart against the API's DoE; starts a long design and cancels it
// (the server's job stops within a few evaluations); checks that nothing was fetched from anywhere else
// and that the console stayed free of errors; saves a screenshot.
// usage: node browser_test.mjs DAMPSPEC SCRATCH_DIR [CHROMIUM]   (exit 0 pass, 1 fail, 77 skipped)
// DS_BREAK_PAGE=1 serves a page whose metrics table is never filled: the test must then fail (the twin).
// SPDX-License-Identifier: MIT
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import { startServer } from './server.mjs';

const [dampspec, scratch, chromiumArg] = process.argv.slice(2);
const here = path.dirname(fileURLToPath(import.meta.url));
const web = path.join(here, '..', '..', 'serve', 'web');
const chromium = chromiumArg || '/usr/bin/chromium';
// How long to wait for the page to get ready or to redraw. Not a speed bar (speed is measured in
// bench/bench_serve): generous, so a loaded machine (2 cores running the whole suite) does not fail it.
// The twin (DS_BREAK_PAGE) is meant to fail, so it need not wait as long.
const WAIT_MS = process.env.DS_BREAK_PAGE === '1' ? 30000 : 120000;
let playwright;
try {
  playwright = createRequire(path.join(web, 'package.json'))('playwright-core');
} catch {
  console.log('skipped: playwright-core is not installed (scripts/setup runs npm ci in serve/web)');
  process.exit(77);
}
if (!fs.existsSync(chromium)) {
  console.log(`skipped: ${chromium} not found (scripts/setup installs chromium)`);
  process.exit(77);
}
fs.rmSync(scratch, { recursive: true, force: true });
fs.mkdirSync(path.join(scratch, 'tmp'), { recursive: true });

let passed = 0, failed = 0;
function check(ok, name, detail) {
  if (ok) passed++; else failed++;
  console.log(`${ok ? 'ok' : 'not ok'} ${passed + failed} ${name}${!ok && detail ? `\n  ${detail}` : ''}`);
}

const server = await startServer(dampspec, [], { TMPDIR: path.join(scratch, 'tmp') });
const browser = await playwright.chromium.launch({
  executablePath: chromium,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const outside = [], consoleErrors = [];
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.route('**/*', async (route) => {
    const url = route.request().url();
    if (!url.startsWith(server.url + '/')) {
      outside.push(url);
      return route.abort();
    }
    if (process.env.DS_BREAK_PAGE === '1' && url === `${server.url}/app.js`) {
      const res = await route.fetch();
      const body = (await res.text()).replace('metricsTable(shown);', '');
      return route.fulfill({ response: res, body });
    }
    return route.continue();
  });
  await page.goto(server.url + '/');
  await page.waitForSelector('body[data-state=ready]', { timeout: WAIT_MS });

  // What the page shows, and what the API says for the setting the page drew.
  const shown = () => page.evaluate(() => {
    const st = window.dampspec;
    const cur = st.last.shown.find((x) => x.name === 'current');
    const cell = (m) => document.querySelector(`#metrics tr[data-metric="${m}"] td[data-col=current]`);
    return {
      seq: st.last.seq,
      requests: cur.res.requests,
      zeta: cell('body zeta')?.dataset.value,
      overshoot: cell('body overshoot_pct')?.dataset.value,
      zetaEq: cell('body zeta (equivalent)')?.dataset.value,
      colored: !!cell('body overshoot_pct')?.className.match(/better|worse/),
      body: Array.from(st.charts['plot-body'].u.data[1]),
      step: Array.from(st.charts['plot-step'].u.data[1]),
      fv: Array.from(st.charts['plot-fv'].u.data[1]),
      ls: document.getElementById('rebound-ls-value').value,
      knee: document.getElementById('rebound-knee-value').value,
    };
  });
  async function agrees(s, what) {
    const ask = async (name) => {
      const [p, body] = s.requests[name];
      const r = await fetch(server.url + p, { method: 'POST', body: JSON.stringify(body) });
      return r.json();
    };
    const modes = await ask('modes'), frf = await ask('frf'), step = await ask('step'), ch = await ask('channels');
    const curve = await ask('curve'), equiv = await ask('equiv');
    const body = modes.modes.find((m) => m.label === 'body');
    check(s.zeta === String(body.zeta), `${what}: the metrics table's body zeta is the API's`, `${s.zeta} vs ${body.zeta}`);
    check(s.overshoot === String(step.metrics.body.overshoot_pct), `${what}: the step overshoot is the API's`);
    check(s.zetaEq === String(equiv.zeta.body.zeta), `${what}: the equivalent zeta is the API's`);
    check(s.body.length === frf.frequency_hz.length && s.body.every((x, i) => x === frf.transmissibility.mag[i]),
          `${what}: the body transmissibility plot holds the API's numbers`);
    check(s.step.every((x, i) => x === ch.channels.body_displacement.data[i]), `${what}: the step plot holds the API's numbers`);
    check(s.fv.every((x, i) => x === curve.force[i]), `${what}: the F-v plot holds the API's curve`);
  }
  const before = await shown();
  await agrees(before, 'at start');
  const shotBefore = await page.locator('#plot-body').screenshot();

  // Move the rebound LS slider with the mouse: from its thumb 20 px to the right.
  const slider = page.locator('#rebound-ls');
  const box = await slider.boundingBox();
  const [min, max, value] = await slider.evaluate((e) => [Number(e.min), Number(e.max), Number(e.value)]);
  const x0 = box.x + 8 + (box.width - 16) * (value - min) / (max - min);
  await page.mouse.move(x0, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(x0 + 10, box.y + box.height / 2, { steps: 4 });
  await page.mouse.move(x0 + 20, box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  await page.waitForFunction((seq) => document.body.dataset.state === 'ready' && window.dampspec.last.seq > seq &&
                                      window.dampspec.last.seq === window.dampspec.seq, before.seq, { timeout: WAIT_MS });
  const after = await shown();
  check(Number(after.ls) > Number(before.ls), `the slider moved LS from ${before.ls} to ${after.ls}`);
  check(after.zeta !== before.zeta && after.body.some((x, i) => x !== before.body[i]), 'the metrics and the plot changed');
  await agrees(after, 'after the slider');
  const shotAfter = await page.locator('#plot-body').screenshot();
  check(!shotBefore.equals(shotAfter), 'the transmissibility chart was redrawn');
  check(after.colored, 'the change from the baseline is coloured');

  // Drag the rebound knee point on the F-v plot 30 px to the right: a larger knee velocity.
  const knee = page.locator('.knee[data-side=rebound]');
  const kb = await knee.boundingBox();
  await page.mouse.move(kb.x + kb.width / 2, kb.y + kb.height / 2);
  await page.mouse.down();
  await page.mouse.move(kb.x + kb.width / 2 + 30, kb.y + kb.height / 2, { steps: 5 });
  await page.mouse.up();
  await page.waitForFunction((seq) => document.body.dataset.state === 'ready' && window.dampspec.last.seq > seq &&
                                      window.dampspec.last.seq === window.dampspec.seq, after.seq, { timeout: WAIT_MS });
  const dragged = await shown();
  check(Number(dragged.knee) > Number(after.knee), `the knee point dragged the knee from ${after.knee} to ${dragged.knee} m/s`);
  await agrees(dragged, 'after the knee drag');

  // A DoE on the current setting: the progress bar counts its 8 runs; the Pareto chart holds the API's effects.
  await page.click('#run-doe');
  const seen = new Set();
  let bar = null;
  for (let i = 0; i < WAIT_MS / 20 && !(bar && bar.doe); i++) {
    bar = await page.evaluate(() => ({ value: document.getElementById('job-progress').value, max: document.getElementById('job-progress').max,
                                       note: document.getElementById('job-note').textContent, doe: !!window.dampspec.doe }));
    seen.add(`${bar.value}/${bar.max}`);
    if (!bar.doe) await page.waitForTimeout(20);
  }
  await page.waitForFunction(() => document.body.dataset.state === 'ready' && window.dampspec.charts['plot-doe'], null, { timeout: WAIT_MS });
  const doe = await page.evaluate(() => ({ req: window.dampspec.doeRequest, res: window.dampspec.doe,
                                           chart: window.dampspec.charts['plot-doe'].u.data.map((a) => Array.from(a)),
                                           response: document.getElementById('doe-response').value,
                                           shown: getComputedStyle(document.getElementById('fig-doe')).display }));
  const apiDoe = await (await fetch(server.url + '/api/doe', { method: 'POST', body: JSON.stringify(doe.req) })).json();
  const eff = apiDoe.effects[doe.response].slice().sort((a, b) => a.rank - b.rank);
  check(bar.doe && seen.has('8/8') && bar.max === 8 && /doe done: 8 runs/.test(bar.note),
        `the DoE's progress bar counted its runs to 8 of 8 (${[...seen].join(' ')})`, bar.note);
  check(JSON.stringify(doe.res) === JSON.stringify(apiDoe) && doe.shown !== 'none' &&
        eff.every((e, i) => (e.effect > 0 ? doe.chart[1][i] : doe.chart[2][i]) === e.magnitude),
        `the DoE's Pareto chart holds the API's effects on ${doe.response}`);

  // A long design, cancelled from the page: the server's job stops within a few evaluations.
  await page.fill('#design-budget', '5000');
  await page.click('#run-design');
  await page.waitForFunction(() => document.getElementById('job-progress').value > 0, null, { timeout: WAIT_MS });
  await page.click('#cancel-job');
  await page.waitForFunction(() => document.body.dataset.job === 'cancelled', null, { timeout: WAIT_MS });
  const jobId = await page.evaluate(() => window.dampspec.lastJob);
  let job = {};
  for (let i = 0; i < WAIT_MS / 50 && !job.stopped; i++) {
    job = await (await fetch(`${server.url}/api/jobs/${jobId}`)).json();
    if (!job.stopped) await new Promise((r) => setTimeout(r, 50));
  }
  const note = await page.evaluate(() => document.getElementById('job-note').textContent);
  check(job.state === 'cancelled' && job.stopped === true && job.done < 200 && /design cancelled after \d+ of \d+/.test(note),
        `the cancelled design stopped after ${job.done} of its ${job.total} evaluations; the page says "${note}"`, JSON.stringify(job));

  // Any model, a curve per mount: the half-pitch car with its own rear curve; the table holds the API's modes.
  {
    const seq0 = await page.evaluate(() => window.dampspec.seq);
    await page.selectOption('#model', 'half-pitch');
    await page.selectOption('#damper-mount', 'rear');
    await page.fill('#rebound-ls-value', '4500');
    await page.waitForFunction((seq) => document.body.dataset.state === 'ready' && window.dampspec.last.seq > seq &&
                                        window.dampspec.last.seq === window.dampspec.seq, seq0, { timeout: WAIT_MS });
    const m = await page.evaluate(() => {
      const cur = window.dampspec.last.shown.find((x) => x.name === 'current');
      const cell = (k) => document.querySelector(`#metrics tr[data-metric="${k}"] td[data-col=current]`)?.dataset.value;
      return { req: cur.res.requests.modes[1], pitch: cell('pitch zeta'), bounce: cell('bounce zeta') };
    });
    const api = await (await fetch(server.url + '/api/modes', { method: 'POST', body: JSON.stringify(m.req) })).json();
    const z = (label) => String(api.modes.find((x) => x.label === label).zeta);
    check(m.req.model === 'half-pitch' && m.req['mount-damper'].length === 1 && m.req['mount-damper'][0].startsWith('rear=rebound:4500,') &&
          api.mount_dampers && m.pitch === z('pitch') && m.bounce === z('bounce'),
          'a half-pitch car with its own rear curve: the request names the mount, the table holds the API\'s zetas',
          JSON.stringify(m));
  }

  await page.screenshot({ path: path.join(scratch, 'serve.png'), fullPage: false });
  await page.screenshot({ path: path.join(scratch, 'serve-full.png'), fullPage: true });
  check(outside.length === 0, 'nothing was fetched from outside the server', outside.join(' '));
  check(consoleErrors.length === 0, 'no console errors', consoleErrors.join(' | '));
} catch (e) {
  check(false, 'the page test ran to its end', String(e && e.stack ? e.stack : e));
} finally {
  await browser.close();
  await server.stop();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
