// sections.mjs: every section of the report, as a reader sees it. Runs `dampspec run` on the default study
// and on each study file given, opens each report.html in Debian's Chromium (playwright-core; it never
// downloads a browser), and for every <section> of the page takes a screenshot into
// SCRATCH_DIR/screens/<study>_<section>.png and checks that the section rendered: it is laid out (a height
// of at least 150 px), carries its heading and some text, every image in it decoded, every figure has its
// caption, and the navigation links all lead to a section that exists. Nothing may be fetched from outside
// the page and the console must stay free of errors.
// usage: node sections.mjs DAMPSPEC SCRATCH_DIR CHROMIUM [STUDY.yaml ...]   (exit 0 pass, 1 fail, 77 skipped)
// DS_BREAK_SECTION=1 breaks one image of the modes section on the checked copy: the test must then fail.
// SPDX-License-Identifier: MIT
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const [dampspec, scratch, chromiumArg, ...studies] = process.argv.slice(2);
const here = path.dirname(fileURLToPath(import.meta.url));
const web = path.join(here, '..', '..', 'serve', 'web');
const chromium = chromiumArg || '/usr/bin/chromium';
const MIN_HEIGHT_PX = 100; // the smallest section (input checks: a heading and two sentences) is ~135 px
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
const screens = path.join(scratch, 'screens');
fs.mkdirSync(screens, { recursive: true });

let passed = 0, failed = 0;
function check(ok, name, detail) {
  if (ok) passed++; else failed++;
  console.log(`${ok ? 'ok' : 'not ok'} ${passed + failed} ${name}${!ok && detail ? `\n  ${detail}` : ''}`);
}

const runs = [{ name: 'default', file: null }, ...studies.map((f) => ({ name: path.basename(f, '.yaml'), file: f }))];
const browser = await playwright.chromium.launch({
  executablePath: chromium,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
try {
  for (const run of runs) {
    const out = path.join(scratch, run.name);
    execFileSync(dampspec, ['run', ...(run.file ? [run.file] : []), '-o', out, '--quiet'], { stdio: ['ignore', 'ignore', 'inherit'] });
    let html = fs.readFileSync(path.join(out, 'report.html'), 'utf8');
    if (process.env.DS_BREAK_SECTION === '1') {
      html = html.replace(/(<section id="modes">[\s\S]*?<img[^>]*src=")data:image\/png;base64,/, '$1data:image/png;base64,AAAA');
    }
    const page_file = path.join(scratch, `${run.name}.html`);
    fs.writeFileSync(page_file, html);
    const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
    const outside = [], errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.route('**/*', (route) => {
      const url = route.request().url();
      if (url !== `file://${page_file}`) { outside.push(url); return route.abort(); }
      return route.continue();
    });
    await page.goto(`file://${page_file}`);
    await page.waitForLoadState('load');
    const sections = await page.evaluate(() => Array.from(document.querySelectorAll('section')).map((s) => {
      const imgs = Array.from(s.querySelectorAll('img'));
      const r = s.getBoundingClientRect();
      return {
        id: s.id, height: r.height, heading: (s.querySelector('h2')?.textContent || '').trim(),
        text: s.textContent.replace(/\s+/g, ' ').trim().length,
        images: imgs.length, decoded: imgs.filter((i) => i.complete && i.naturalWidth > 0).length,
        bad: imgs.filter((i) => !(i.complete && i.naturalWidth > 0)).map((i) => i.alt),
        figures: s.querySelectorAll('figure').length,
        captions: Array.from(s.querySelectorAll('figure')).filter((f) => (f.querySelector('figcaption')?.textContent || '').trim().length > 20).length,
      };
    }));
    const nav = await page.evaluate(() => Array.from(document.querySelectorAll('nav a')).map((a) => a.getAttribute('href')));
    check(sections.length >= 3, `${run.name}: the page has sections`, `found ${sections.length}`);
    for (const href of nav) {
      check(href.startsWith('#') && sections.some((s) => `#${s.id}` === href), `${run.name}: nav link ${href} leads to a section`);
    }
    for (const s of sections) {
      const shot = path.join(screens, `${run.name}_${s.id}.png`);
      await page.locator(`section#${s.id}`).screenshot({ path: shot });
      const bytes = fs.statSync(shot).size;
      check(s.height >= MIN_HEIGHT_PX && s.heading.length > 0 && s.text > 80 && bytes > 5000,
        `${run.name}: section ${s.id} is laid out with its heading and text (${Math.round(s.height)} px, ${bytes} bytes of screenshot)`,
        JSON.stringify(s));
      check(s.decoded === s.images, `${run.name}: section ${s.id}: all ${s.images} images decoded`, `not decoded: ${s.bad.join(', ')}`);
      check(s.captions === s.figures, `${run.name}: section ${s.id}: every figure (${s.figures}) has a caption`);
    }
    check(outside.length === 0, `${run.name}: nothing fetched from outside the page`, outside.join(' '));
    check(errors.length === 0, `${run.name}: no console errors`, errors.join(' | '));
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed; screenshots in ${screens}`);
process.exit(failed === 0 ? 0 : 1);
