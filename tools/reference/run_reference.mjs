// Runs Google's own JavaScript MediaPipe Holistic (npm @mediapipe/holistic@0.5.1675471629, the same
// package dqmotion's models come from) in Debian's headless Chromium via playwright-core, on a
// folder of frames, and writes its landmarks in dqmotion's landmark JSONL format (design §7) with an
// extra "latency_ms" key per line (readers ignore unknown keys). design §5, §6; issue 5.
//
//   node run_reference.mjs --frames DIR --out REF.jsonl [--fps 30] [--complexity 1]
//                          [--static] [--chromium /usr/bin/chromium]
//
// Frames: DIR/*.png|jpg sorted by name, one sequence; frame k is sent at round(k·1000/fps) ms after
// reset() (bit-for-bit reproducible, design §5). CPU inference (useCpuInference: true), smoothing as
// for video unless --static. Files are served on 127.0.0.1 only.
import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : dflt;
};
const framesDir = opt('--frames');
const outPath = opt('--out');
const fps = Number(opt('--fps', '30'));
const complexity = Number(opt('--complexity', '1'));
const isStatic = args.includes('--static');
const chromiumPath = opt('--chromium', '/usr/bin/chromium');
if (!framesDir || !outPath) {
  console.error('usage: node run_reference.mjs --frames DIR --out REF.jsonl [--fps 30] [--complexity 1] [--static]');
  process.exit(1);
}
const pkgDir = path.join(here, 'node_modules', '@mediapipe', 'holistic');
if (!fs.existsSync(path.join(pkgDir, 'holistic.js'))) {
  console.error(`run_reference: ${pkgDir} missing; run: (cd ${here} && npm install)`);
  process.exit(3);
}
if (!fs.existsSync(chromiumPath)) {
  console.error(`run_reference: ${chromiumPath} missing; run: apt-get install chromium`);
  process.exit(3);
}
const frames = fs.readdirSync(framesDir).filter((f) => /\.(png|jpe?g)$/i.test(f)).sort();
if (frames.length === 0) {
  console.error(`run_reference: no frames in ${framesDir}`);
  process.exit(2);
}

const types = { '.js': 'text/javascript', '.wasm': 'application/wasm', '.html': 'text/html', '.png': 'image/png',
  '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg', '.data': 'application/octet-stream', '.tflite': 'application/octet-stream',
  '.binarypb': 'application/octet-stream' };
const page = `<!doctype html><html><body><script src="/holistic/holistic.js"></script></body></html>`;
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://127.0.0.1').pathname);
  let file = null;
  if (url === '/' || url === '/index.html') {
    res.writeHead(200, { 'Content-Type': 'text/html' });
    return res.end(page);
  }
  if (url.startsWith('/holistic/')) file = path.join(pkgDir, path.basename(url));
  else if (url.startsWith('/frames/')) file = path.join(framesDir, path.basename(url));
  if (!file || !fs.existsSync(file)) {
    res.writeHead(404);
    return res.end();
  }
  res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
    '--disable-component-update', '--no-first-run'],
});
let code = 0;
try {
  const tab = await browser.newPage();
  tab.on('pageerror', (e) => console.error('page error:', e.message));
  await tab.goto(`http://127.0.0.1:${port}/`);
  await tab.waitForFunction(() => typeof window.Holistic === 'function');
  const lines = await tab.evaluate(async ({ frames, fps, complexity, isStatic }) => {
    const holistic = new window.Holistic({ locateFile: (f) => `/holistic/${f}` });
    holistic.setOptions({ modelComplexity: complexity, smoothLandmarks: !isStatic, enableSegmentation: false,
      refineFaceLandmarks: false, selfieMode: false, useCpuInference: true });
    let last = null;
    holistic.onResults((r) => { last = r; });
    await holistic.initialize();
    const load = (src) => new Promise((ok, fail) => {
      const img = new Image();
      img.onload = () => ok(img);
      img.onerror = () => fail(new Error('cannot load ' + src));
      img.src = src;
    });
    const pose = (l) => (l ? l.map((p) => [p.x, p.y, p.z, p.visibility ?? 0]) : null);
    const hand = (l) => (l ? l.map((p) => [p.x, p.y, p.z]) : null);
    const out = [];
    holistic.reset();
    for (let k = 0; k < frames.length; ++k) {
      const img = await load(`/frames/${frames[k]}`);
      if (isStatic) holistic.reset();
      const ms = Math.round(k * 1000 / fps);
      last = null;
      const t0 = performance.now();
      await holistic.send({ image: img }, ms);
      const dt = performance.now() - t0;
      const r = last || {};
      out.push(JSON.stringify({ t: ms / 1000, frame: k, width: img.naturalWidth, height: img.naturalHeight,
        pose: pose(r.poseLandmarks), left_hand: hand(r.leftHandLandmarks), right_hand: hand(r.rightHandLandmarks),
        latency_ms: dt }));
    }
    await holistic.close();
    return out;
  }, { frames, fps, complexity, isStatic });
  fs.writeFileSync(outPath, lines.join('\n') + '\n');
  console.log(`run_reference: ${lines.length} frames -> ${outPath}`);
} catch (e) {
  console.error('run_reference:', e.message);
  code = 3;
} finally {
  await browser.close();
  server.close();
}
process.exit(code);
