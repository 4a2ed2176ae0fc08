// Opens `dqmotion view` pages in Debian's headless Chromium (playwright-core) and checks them:
//   node viewer_test.mjs OUTDIR PAGE.html [PAGE.html ...] [--mixed MIXED.html]
// For each page: it loads from file:// with no console error, no page error and no request other
// than file: and data: URLs; the WebGL canvas is not blank; every track of the data block (and
// each skeleton) is in the legend; moving the time slider changes the 3D picture (two screenshots
// differ) and moves the plot cursor; play runs the time on; a drag orbits the camera. A page given with --mixed must show its frame problem.
// Screenshots go to OUTDIR (one PNG per page). Prints each page's size and load time.
// Exit 0 pass, 1 fail, 77 skip (no chromium or no node_modules: tests/apps/view.cmake).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const chromium = '/usr/bin/chromium';
if (!fs.existsSync(chromium)) {
  console.log('SKIP: ' + chromium + ' is missing (apt-get install chromium; scripts/setup installs it)');
  process.exit(77);
}
let playwright;
try {
  playwright = await import('playwright-core');
} catch {
  console.log('SKIP: playwright-core is not installed in ' + here + '/node_modules (scripts/setup installs it)');
  process.exit(77);
}

const args = process.argv.slice(2);
const outdir = args.shift();
const pages = [], mixed = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--mixed') mixed.push(args[++i]); else pages.push(args[i]);
}
fs.mkdirSync(outdir, { recursive: true });

let failures = 0;
const fail = (page, msg) => { failures++; console.log('FAIL ' + page + ': ' + msg); };

const browser = await playwright.chromium.launch({
  executablePath: chromium,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
    '--disable-component-update', '--no-first-run'],
});

async function open(file) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 860 } });
  const page = await context.newPage();
  const errors = [], requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push('console: ' + m.text()); });
  page.on('pageerror', (e) => errors.push('page error: ' + e.message));
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith('file:') && !u.startsWith('data:')) requests.push(u);
  });
  const t0 = Date.now();
  await page.goto(pathToFileURL(path.resolve(file)).href);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 120000 });
  const loadMs = Date.now() - t0;
  return { context, page, errors, requests, loadMs };
}

/// Share of canvas pixels that differ from the background, and the number of distinct colors.
async function canvasStats(page) {
  return page.evaluate(() => {
    const c = document.getElementById('scene');
    const w = 200, h = Math.max(1, Math.round(200 * c.height / c.width));
    const off = document.createElement('canvas');
    off.width = w; off.height = h;
    const g = off.getContext('2d');
    g.drawImage(c, 0, 0, w, h);
    const d = g.getImageData(0, 0, w, h).data;
    const bg = [d[0], d[1], d[2]];
    let differ = 0;
    const colors = new Set();
    for (let i = 0; i < d.length; i += 4) {
      colors.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) differ++;
    }
    return { share: differ / (w * h), colors: colors.size };
  });
}

async function setSlider(page, value) {
  await page.evaluate((v) => {
    const s = document.getElementById('time');
    s.value = String(v);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

for (const file of pages) {
  const size = fs.statSync(file).size;
  const { context, page, errors, requests, loadMs } = await open(file);
  const name = path.basename(path.dirname(file)) + '-' + path.basename(file, '.html');
  console.log(file + ': ' + (size / 1048576).toFixed(2) + ' MiB, loaded in ' + loadMs + ' ms');
  for (const e of errors) fail(file, e);
  for (const u of requests) fail(file, 'network request ' + u);

  const stats = await canvasStats(page);
  console.log('  canvas: ' + (stats.share * 100).toFixed(1) + ' % drawn, ' + stats.colors + ' colors');
  if (stats.share < 0.005 || stats.colors < 4) fail(file, 'the WebGL canvas is blank');

  // the legend lists every track of the data (and each skeleton)
  const check = await page.evaluate(() => {
    const data = JSON.parse(document.getElementById('dqm-data').textContent);
    const want = data.inputs.flatMap((i) => i.tracks.map((t) => t.name).concat(i.skeleton ? ['skeleton'] : []));
    const have = [...document.querySelectorAll('#legend .legend-item')].map((e) => e.dataset.track);
    return { want, have, problems: document.getElementById('problems').textContent, tracks: want.length };
  });
  const missing = check.want.filter((n) => !check.have.includes(n));
  if (missing.length) fail(file, 'not in the legend: ' + missing.join(', '));
  if (check.have.length !== check.want.length) fail(file, 'legend has ' + check.have.length + ' rows for ' + check.want.length + ' tracks');
  console.log('  legend: ' + check.have.length + ' rows');
  if (check.problems) fail(file, 'unexpected problem shown: ' + check.problems);

  // moving the slider changes the picture and moves the plot cursor
  await setSlider(page, 0);
  const view = page.locator('#view');
  const a = await view.screenshot();
  const cursorA = await page.locator('#plot-position').getAttribute('data-cursor-x');
  await setSlider(page, 700);
  const b = await view.screenshot({ path: path.join(outdir, name + '.png') });
  const cursorB = await page.locator('#plot-position').getAttribute('data-cursor-x');
  await page.screenshot({ path: path.join(outdir, name + '-page.png') });
  if (a.equals(b)) fail(file, 'moving the time slider did not change the 3D picture');
  if (!(Number(cursorB) > Number(cursorA))) fail(file, 'the plot cursor did not move (' + cursorA + ' -> ' + cursorB + ')');
  console.log('  slider: picture changed ' + !a.equals(b) + ', plot cursor ' + cursorA + ' -> ' + cursorB + ' px');
  // play runs the time on (waits for the time to move, no fixed sleep), pause stops it
  const t0 = await page.evaluate(() => window.dqmViewer.time);
  await page.click('#play');
  await page.waitForFunction((t) => window.dqmViewer.time !== t, t0, { timeout: 60000 });
  await page.click('#play');
  if ((await page.textContent('#play')) !== 'Play') fail(file, 'the play button did not return to Play');
  // orbit: a drag on the 3D view turns the camera
  await setSlider(page, 700);
  const before = await view.screenshot();
  const bb = await page.locator('#scene').boundingBox();
  await page.mouse.move(bb.x + bb.width / 2, bb.y + bb.height / 2);
  await page.mouse.down();
  await page.mouse.move(bb.x + bb.width / 2 + 120, bb.y + bb.height / 2 + 30, { steps: 5 });
  await page.mouse.up();
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  if (before.equals(await view.screenshot())) fail(file, 'dragging the 3D view did not orbit the camera');
  console.log('  play/pause and orbit: ok');
  await context.close();
}

for (const file of mixed) {
  const { context, page, errors } = await open(file);
  for (const e of errors) fail(file, e);
  const problems = await page.locator('#problems').textContent();
  if (!/different frames/.test(problems) || !/C \(m\)/.test(problems) || !/W \(px\)/.test(problems))
    fail(file, 'the frame problem is not shown: "' + problems + '"');
  else console.log(file + ': shows "' + problems.slice(0, 90) + '..."');
  await context.close();
}

await browser.close();
console.log(failures ? failures + ' failure(s)' : 'all viewer checks passed');
process.exit(failures ? 1 : 0);
