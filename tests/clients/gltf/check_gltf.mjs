// Loads a .glb written by dqmotion with three.js's GLTFLoader in Debian's headless Chromium
// (playwright-core), served with three.js from this folder's node_modules by a tiny HTTP server
// on localhost (ES modules do not load from file://). Checks (issue 14 item 4):
//   - the loader reports no error; every glTF node became an object; one clip, "dqmotion" (the
//     file's one animation), and a node under "motions" whose extras name the motion;
//   - the key positions' extras reach userData (t of each key);
//   - an AnimationMixer playing the motion's clip, set to a sample's time, puts the motion's node
//     where dqmotion's session JSON of the same export puts it (its translation d = (Q0 Q* - Q Q0*)
//     / (Q Q*), math (2.8)), and halfway between two samples at their lerp (glTF LINEAR).
// Usage: node check_gltf.mjs --glb X.glb --session X.json --motion NAME [--tolerance 1e-5]
// Prints one JSON line of what it saw; exit 0 when every check passes, 1 otherwise, 2 for usage.
import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
if (!args.glb || !args.session || !args.motion) {
  console.error('usage: node check_gltf.mjs --glb X.glb --session X.json --motion NAME [--tolerance T]');
  process.exit(2);
}
const tol = Number(args.tolerance ?? 1e-5);

// dqmotion's own values: the motion's samples in the session JSON (poses Q1..Q4, Q0_1..Q0_4,
// scalar last, io/session.hpp)
const session = JSON.parse(fs.readFileSync(args.session, 'utf8'));
const cap = session.captures.find((c) => c.name === args.motion);
if (!cap) {
  console.error(`no capture '${args.motion}' in ${args.session}`);
  process.exit(1);
}
const mul = (a, b) => [  // Hamilton product, (x, y, z, w)
  a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
  a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
  a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
  a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
];
const conj = (q) => [-q[0], -q[1], -q[2], q[3]];
const translation = (p) => {  // math (2.8)
  const Q = p.slice(0, 4), Q0 = p.slice(4, 8);
  const a = mul(Q0, conj(Q)), b = mul(Q, conj(Q0));
  const n = Q.reduce((s, x) => s + x * x, 0);
  return [0, 1, 2].map((i) => (a[i] - b[i]) / n);
};
const samples = cap.samples.filter((s) => s.pose);
const k = Math.floor(samples.length / 2);
const s0 = samples[k], s1 = samples[k + 1];
const d0 = translation(s0.pose), d1 = translation(s1.pose);
const expected = [
  { t: s0.t, d: d0 },
  { t: 0.5 * (s0.t + s1.t), d: d0.map((x, i) => 0.5 * (x + d1[i])) },
];

const notFound = [];
const types = { '.js': 'text/javascript', '.html': 'text/html', '.glb': 'model/gltf-binary' };
const page = `<!doctype html><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
<script type="module">
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
window.check = async ({ motion, times }) => {
  const gltf = await new GLTFLoader().loadAsync('/model.glb');
  let nodes = 0;
  gltf.scene.traverse((o) => { const a = gltf.parser.associations.get(o); if (a && a.nodes !== undefined) nodes++; });
  const keyT = [];
  gltf.scene.traverse((o) => { if (/_key_\\d+$|^key_\\d+$/.test(o.name)) keyT.push([o.name, o.userData.t]); });
  const clip = THREE.AnimationClip.findByName(gltf.animations, 'dqmotion');  // the one animation (io/gltf.hpp)
  let obj = null;  // the motion's node: its extras (userData) name the track
  gltf.scene.traverse((o) => { if (!obj && o.userData.track === motion && o.parent && o.parent.name === 'motions') obj = o; });
  const positions = [];
  if (clip && obj) {
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce);
    action.clampWhenFinished = true;
    action.play();
    for (const t of times) {
      mixer.setTime(t);
      gltf.scene.updateMatrixWorld(true);
      const v = obj.getWorldPosition(new THREE.Vector3());
      positions.push([v.x, v.y, v.z]);
    }
  }
  return { nodes, fileNodes: gltf.parser.json.nodes.length, clips: gltf.animations.map((c) => c.name),
           fileAnimations: (gltf.parser.json.animations || []).length, clip: !!clip, object: obj ? obj.name : null,
           positions, keyT, extras: gltf.parser.json.asset.extras };
};
window.ready = true;
</script>`;
const server = http.createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
  let file = null;
  if (url === '/' || url === '/index.html') {
    res.writeHead(200, { 'content-type': 'text/html' });
    return res.end(page);
  }
  if (url === '/favicon.ico') {  // asked by the browser itself
    res.writeHead(204);
    return res.end();
  }
  if (url === '/model.glb') file = path.resolve(args.glb);
  else if (url.startsWith('/three/')) {
    file = path.join(here, 'node_modules', 'three', url.slice('/three/'.length));
    if (!file.startsWith(path.join(here, 'node_modules', 'three'))) file = null;
  }
  if (!file || !fs.existsSync(file)) {
    notFound.push(url);
    res.writeHead(404);
    return res.end();
  }
  res.writeHead(200, { 'content-type': types[path.extname(file)] ?? 'application/octet-stream' });
  fs.createReadStream(file).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const port = server.address().port;

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
         '--disable-component-update', '--no-first-run'],
});
let failures = [];
let seen = {};
try {
  const tab = await browser.newPage();
  const errors = [];
  tab.on('pageerror', (e) => errors.push(String(e)));
  tab.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await tab.goto(`http://127.0.0.1:${port}/`);
  await tab.waitForFunction(() => window.ready === true);
  seen = await tab.evaluate((p) => window.check(p), { motion: args.motion, times: expected.map((e) => e.t) });
  seen.errors = errors;
  seen.notFound = notFound;
  if (errors.length) failures.push('page errors: ' + errors.join('; '));
  if (seen.nodes !== seen.fileNodes) failures.push(`${seen.nodes} objects for ${seen.fileNodes} glTF nodes`);
  if (seen.clips.length !== 1 || seen.fileAnimations !== 1) failures.push(`${seen.clips.length} clips for ${seen.fileAnimations} animations (want 1)`);
  if (!seen.clip || !seen.object) failures.push(`no clip or node for motion '${args.motion}' (clips: ${seen.clips.join(', ')})`);
  if (!seen.keyT.length || seen.keyT.some(([, t]) => typeof t !== 'number')) failures.push('key positions without userData.t');
  expected.forEach((e, i) => {
    const p = seen.positions[i];
    if (!p) return;
    const gap = Math.max(...p.map((x, j) => Math.abs(x - e.d[j])));
    seen[`gap_${i}`] = gap;
    if (!(gap <= tol)) failures.push(`at t = ${e.t} s three.js puts the node at ${p} and dqmotion at ${e.d} (gap ${gap} m > ${tol})`);
  });
} catch (e) {
  failures.push('loader or browser error: ' + (e && e.stack ? e.stack : e));
} finally {
  await browser.close();
  server.close();
}
seen.expected = expected;
console.log(JSON.stringify({ ...seen, failures }));
for (const f of failures) console.error('three.js check: ' + f);
process.exit(failures.length ? 1 : 0);
