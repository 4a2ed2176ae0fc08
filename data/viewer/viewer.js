// dqmotion view: the page's script (docs/viewer.md). Reads the JSON block written by
// dqm::io::viewerJson (include/dqm/io/viewer.hpp: times in s, positions in the data's units,
// "p" = translation d, "r" = rotation quaternion x, y, z, w, scalar last as design §3) and draws it
// with three.js as the seed's 3D canvas (docs/seed_app.md): coordinate frames (x blue,
// y green, z purple), the hand object, limb cylinders from the parent joint along the limb, joint
// points, trajectories through the translations; plus the body skeleton, a time slider, a legend
// and canvas-2D plots of coordinates and angles over time with a cursor at the current time.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/OrbitControls.js';

const data = JSON.parse(document.getElementById('dqm-data').textContent);
const $ = (id) => document.getElementById(id);

// ---------------------------------------------------------------- time
// Tracks with times play in seconds; a track without times (a paper table's key positions and
// the motions designed from them) plays its parameter u = k/(N-1) over the same span.
let hasTime = false;
let tMin = Infinity, tMax = -Infinity;
const extend = (ts) => { for (const t of ts) if (t !== null) { tMin = Math.min(tMin, t); tMax = Math.max(tMax, t); hasTime = true; } };
for (const input of data.inputs) {
  for (const tr of input.tracks) if (tr.t) extend(tr.t);
  if (input.skeleton) extend(input.skeleton.t);
}
if (!hasTime || !(tMax > tMin)) { if (!hasTime) { tMin = 0; tMax = 1; } else { tMax = tMin + 1; } }
const timeUnit = hasTime ? 's' : 'u';
function timesOf(tr) {
  if (tr.t) return tr.t;
  const n = tr.poses.length;
  return tr.poses.map((_, k) => tMin + (n > 1 ? k / (n - 1) : 0) * (tMax - tMin));
}
/// Index of the last sample at or before time tau holding a pose (-1: none yet).
function indexAt(times, present, tau) {
  let lo = 0, hi = times.length - 1, best = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] !== null && times[mid] <= tau + 1e-12) { best = mid; lo = mid + 1; } else hi = mid - 1;
  }
  while (best >= 0 && !present[best]) best--;
  return best;
}

// ---------------------------------------------------------------- header, problems
const unitOf = (input) => input.unit;
$('title').textContent = data.title;
const units = [...new Set(data.inputs.map(unitOf))];
$('subtitle').textContent = data.inputs.length + ' input(s); frame ' +
  (data.frame === 'camera' ? 'C (m)' : data.frame === 'pixels' ? 'W (px)' : 'mixed: ' + units.join(' and ')) +
  '; time in ' + (hasTime ? 'seconds' : 'the motion parameter u (the data has no times)');
$('problems').textContent = data.problems.join(' ');
$('notes').textContent = data.inputs.flatMap((i) => i.notes.map((n) => i.name + ': ' + n)).join('\n') || 'none';
$('notes').style.whiteSpace = 'pre-wrap';

// ---------------------------------------------------------------- scene
const canvas = $('scene');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(45, 1, 0.001, 1e7);
const controls = new OrbitControls(camera, canvas);  // orbit (left), pan (right), zoom (wheel)

// Bounds of everything drawn, in the data's units.
const box = new THREE.Box3();
for (const input of data.inputs) {
  for (const tr of input.tracks) for (const p of tr.p) if (p) box.expandByPoint(new THREE.Vector3(...p));
  if (input.skeleton) for (const f of input.skeleton.points) for (const p of f) if (p) box.expandByPoint(new THREE.Vector3(...p));
}
if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
const centre = box.getCenter(new THREE.Vector3());
const extent = Math.max(box.getSize(new THREE.Vector3()).length(), 1e-6);
const sceneUnit = units.length === 1 ? units[0] : '';

// A grid "nice" step: 1, 2 or 5 times a power of ten, about a tenth of the extent.
function niceStep(x) {
  const e = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / e;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * e;
}
const cell = niceStep(extent / 10);
const gridGroup = new THREE.Group();
{
  const n = Math.ceil(extent * 1.2 / cell);
  const grid = new THREE.GridHelper(n * cell, n, 0x888888, 0xcccccc);
  grid.position.set(Math.round(centre.x / cell) * cell, box.min.y, Math.round(centre.z / cell) * cell);
  gridGroup.add(grid);
  const axes = new THREE.AxesHelper(cell * 2);  // W / C axes: x red, y green, z blue
  axes.position.set(box.min.x, box.min.y, box.min.z);
  gridGroup.add(axes);
}
scene.add(gridGroup);
$('scale').textContent = 'grid cell ' + Number(cell.toPrecision(2)) + ' ' + sceneUnit +
  ' · axes at the corner: x red, y green, z blue · drag to orbit, right-drag to pan, wheel to zoom';
scene.add(new THREE.AmbientLight(0xffffff, 0.6));
const sun = new THREE.DirectionalLight(0xffffff, 0.9);
sun.position.set(1, 2, 3);
scene.add(sun);

function resetView() {
  // the seed's view: from +z (toward the viewer), the whole scene in view
  camera.position.set(centre.x, centre.y, centre.z + extent * 1.3);
  camera.near = extent / 1000; camera.far = extent * 100; camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}
resetView();

const rgb = (c) => new THREE.Color(c[0] / 255, c[1] / 255, c[2] / 255);
const css = (c) => 'rgb(' + c.join(',') + ')';

// ---------------------------------------------------------------- objects
let objectScale = 0.7;  // seed: object size 70 %
const baseLen = extent * 0.06;  // the seed's "20 x size" px frame, scaled to the scene
const frameColors = [0x0000ff, 0x00a000, 0x800080];  // seed: x blue, y green, z purple

function makeFrame() {
  const g = new THREE.Group();
  const dirs = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
  dirs.forEach((d, i) => {
    const geo = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), d]);
    g.add(new THREE.Line(geo, new THREE.LineBasicMaterial({ color: frameColors[i] })));
  });
  return g;
}
function makeHand(color) {
  // a flat hand in M: palm centred on the origin (d = P9, the middle-finger MCP), fingers along +y,
  // palm normal +z (design §3 hand frame)
  const g = new THREE.Group();
  const mat = new THREE.MeshLambertMaterial({ color: color, transparent: true, opacity: 0.75 });
  const palm = new THREE.Mesh(new THREE.BoxGeometry(0.9, 0.9, 0.2), mat);
  palm.position.set(0, -0.45, 0);
  g.add(palm);
  [-0.33, -0.11, 0.11, 0.33].forEach((x, i) => {
    const len = [0.55, 0.7, 0.65, 0.45][i];
    const f = new THREE.Mesh(new THREE.BoxGeometry(0.17, len, 0.15), mat);
    f.position.set(x, len / 2 + 0.02, 0);
    g.add(f);
  });
  const thumb = new THREE.Mesh(new THREE.BoxGeometry(0.17, 0.5, 0.15), mat);
  thumb.position.set(0.58, -0.45, 0); thumb.rotation.z = -0.7;
  g.add(thumb);
  return g;
}
function makeCylinder(color, length) {
  // seed: a cylinder from the parent joint along the limb, the limb's (0, -1, 0) in M (design §3)
  const g = new THREE.Group();
  const m = new THREE.Mesh(new THREE.CylinderGeometry(0.06 * length, 0.06 * length, length, 16),
    new THREE.MeshLambertMaterial({ color: color }));
  m.position.set(0, -length / 2, 0);
  g.add(m);
  return g;
}
function makePoint(color) {
  return new THREE.Mesh(new THREE.SphereGeometry(0.12, 16, 12), new THREE.MeshLambertMaterial({ color: color }));
}
function place(obj, p, r, scale) {
  obj.position.set(p[0], p[1], p[2]);
  obj.quaternion.set(r[0], r[1], r[2], r[3]);  // x, y, z, w (scalar last)
  obj.scale.setScalar(scale);
}

// ---------------------------------------------------------------- tracks
const tracks = [];  // {input, tr, times, present, group, traj, frames, keys, current, ...}
for (const input of data.inputs) {
  for (const tr of input.tracks) {
    const color = rgb(tr.color);
    const times = timesOf(tr);
    const present = tr.p.map((p, k) => p !== null && tr.r[k] !== null);
    const group = new THREE.Group();
    scene.add(group);
    const item = { input, tr, times, present, color, group };
    const pts = tr.p.filter((p) => p).map((p) => new THREE.Vector3(...p));
    if (pts.length > 1) {
      item.traj = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: color }));
      group.add(item.traj);
    }
    // the poses drawn along a motion (density) or at every key position
    item.statics = new THREE.Group();
    group.add(item.statics);
    // the pose at the current time: a frame and the part's object
    item.current = new THREE.Group();
    item.currentFrame = makeFrame();
    item.current.add(item.currentFrame);
    const limbLen = tr.length || baseLen * 3;
    item.objLen = limbLen;
    if (tr.kind === 'limb') item.object = makeCylinder(color, 1);
    else if (tr.kind === 'joint') item.object = makePoint(color);
    else item.object = makeHand(color);
    item.current.add(item.object);
    group.add(item.current);
    tracks.push(item);
  }
}

function objectSize(item) {
  return item.tr.kind === 'limb' ? item.objLen : baseLen * 1.5 * objectScale;
}
function makeLimbLine(color, length) {
  // a limb pose along a motion: the segment from the parent joint along the limb (0, -1, 0) in M
  const geo = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3(0, -length, 0)]);
  return new THREE.Line(geo, new THREE.LineBasicMaterial({ color: color }));
}
function rebuildStatics() {
  const density = Number($('density').value) / 100;
  const showFrames = $('layer-frames').checked, showKeys = $('layer-keys').checked;
  for (const item of tracks) {
    item.statics.clear();
    const { tr, present } = item;
    const isKeys = tr.key_positions;
    if (isKeys ? !showKeys : !showFrames) continue;
    // captured joints and limbs: their trajectory and current pose only (every frame would hide it)
    if (!isKeys && !tr.motion && tr.kind !== 'hand') continue;
    const idx = [];
    for (let k = 0; k < tr.p.length; k++) if (present[k]) idx.push(k);
    // key positions: every one; captured and designed poses: the density's share of them
    const step = isKeys ? 1 : Math.max(1, Math.round(1 / density));
    for (let j = 0; j < idx.length; j += step) {
      const k = idx[j];
      let o;
      if (tr.kind === 'limb') { o = makeLimbLine(item.color, 1); place(o, tr.p[k], tr.r[k], item.objLen); }
      else if (tr.kind === 'joint') { o = makePoint(item.color); place(o, tr.p[k], tr.r[k], baseLen * objectScale * 0.25); }
      else { o = makeFrame(); place(o, tr.p[k], tr.r[k], baseLen * objectScale * (isKeys ? 1.2 : 0.7)); }
      item.statics.add(o);
      if (isKeys) {
        const s = makePoint(item.color);
        place(s, tr.p[k], tr.r[k], baseLen * objectScale * 0.5);
        item.statics.add(s);
      }
    }
  }
}

// ---------------------------------------------------------------- skeleton
// docs/seed_app.md "Skeleton pane": polylines 15-13-11-23-25-27, 16-14-12-24-26-28, 11-12, 23-24,
// 7-2-0-5-8
const skeletonLines = [[15, 13, 11, 23, 25, 27], [16, 14, 12, 24, 26, 28], [11, 12], [23, 24], [7, 2, 0, 5, 8]];
const skeletonPairs = skeletonLines.flatMap((l) => l.slice(1).map((b, i) => [l[i], b]));
const skeletonJoints = [0, 2, 5, 7, 8, 11, 12, 13, 14, 15, 16, 23, 24, 25, 26, 27, 28];
const skeletons = [];
for (const input of data.inputs) {
  if (!input.skeleton) continue;
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(skeletonPairs.length * 6), 3));
  const lines = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ color: 0x555555 }));
  const pgeo = new THREE.BufferGeometry();
  pgeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(skeletonJoints.length * 3), 3));
  const points = new THREE.Points(pgeo, new THREE.PointsMaterial({ color: 0x333333, size: 6, sizeAttenuation: false }));
  const g = new THREE.Group();
  g.add(lines, points);
  scene.add(g);
  const present = input.skeleton.points.map((f) => f.some((p) => p !== null));
  skeletons.push({ input, group: g, lines, points, present });
}

// ---------------------------------------------------------------- legend
const legend = $('legend');
for (const input of data.inputs) {
  const head = document.createElement('div');
  head.className = 'legend-input';
  head.textContent = input.name + ' (' + (input.frame === 'camera' ? 'C, m' : 'W, px') + ')';
  legend.appendChild(head);
  const add = (name, what, color, onToggle, kind) => {
    const row = document.createElement('label');
    row.className = 'legend-item';
    row.dataset.track = name;
    row.dataset.kind = kind;
    const cb = document.createElement('input');
    cb.type = 'checkbox'; cb.checked = true;
    cb.addEventListener('change', () => onToggle(cb.checked));
    const sw = document.createElement('span');
    sw.className = 'sw'; sw.style.background = color;
    const tx = document.createElement('span');
    tx.append(document.createTextNode(name + ' '));
    const w = document.createElement('span');
    w.className = 'what'; w.textContent = what;
    tx.append(w);
    row.append(cb, sw, tx);
    legend.appendChild(row);
    return { cb, kind };
  };
  // show all, none, or only the captured tracks and key positions of this input
  const rows = [];
  const group = document.createElement('div');
  group.className = 'legend-group';
  for (const [label, keep] of [['all', () => true], ['none', () => false],
    ['captured', (kind) => kind !== 'motion']]) {
    const b = document.createElement('button');
    b.type = 'button'; b.textContent = label;
    b.addEventListener('click', () => {
      for (const r of rows) { r.cb.checked = keep(r.kind); r.cb.dispatchEvent(new Event('change')); }
    });
    group.appendChild(b);
  }
  legend.appendChild(group);
  const addRow = (...a) => rows.push(add(...a));
  for (const item of tracks.filter((x) => x.input === input)) {
    const n = item.present.filter(Boolean).length;
    addRow(item.tr.name, item.tr.what + ', ' + n + ' pose' + (n === 1 ? '' : 's'), css(item.tr.color),
      (on) => { item.group.visible = on; renderNow(); }, item.tr.motion ? 'motion' : item.tr.key_positions ? 'keys' : 'track');
  }
  for (const s of skeletons.filter((x) => x.input === input))
    addRow('skeleton', '33 body landmarks, ' + s.present.filter(Boolean).length + ' frames', '#555',
      (on) => { s.group.userData.hidden = !on; setTime(current); }, 'skeleton');
}

// ---------------------------------------------------------------- plots
const plotSelect = $('plot-track');
tracks.forEach((item, i) => {
  const o = document.createElement('option');
  o.value = String(i);
  o.textContent = (data.inputs.length > 1 ? item.input.name + ': ' : '') + item.tr.name;
  plotSelect.appendChild(o);
});
// default: a captured hand, else a captured limb, else any captured track, else the first
{
  const captured = (x) => !x.tr.motion && !x.tr.key_positions;
  const order = [(x) => captured(x) && x.tr.kind === 'hand', (x) => captured(x) && x.tr.kind === 'limb', captured];
  let pick = 0;
  for (const f of order) { const i = tracks.findIndex(f); if (i >= 0) { pick = i; break; } }
  plotSelect.value = String(pick);
}

const plotColors = ['#d62728', '#2ca02c', '#1f77b4', '#444444'];
function seriesOf(item) {
  const { tr, times, present } = item;
  const pos = [[], [], []], ang = [[], [], [], []];
  const e = new THREE.Euler(), q = new THREE.Quaternion();
  for (let k = 0; k < tr.p.length; k++) {
    if (!present[k] || times[k] === null) continue;
    for (let a = 0; a < 3; a++) pos[a].push([times[k], tr.p[k][a]]);
    // Euler angles XYZ of R (three.js's Euler from a quaternion, R = Rx Ry Rz), degrees
    q.set(...tr.r[k]);
    e.setFromQuaternion(q, 'XYZ');
    [e.x, e.y, e.z].forEach((v, a) => {
      // unwrapped: a step of more than 180 deg from the previous value is the same angle +- 360
      let d = v * 180 / Math.PI;
      const prev = ang[a].length ? ang[a][ang[a].length - 1][1] : null;
      if (prev !== null) d += 360 * Math.round((prev - d) / 360);
      ang[a].push([times[k], d]);
    });
    // the rotation angle of R, 2 acos |w| (for a limb: its angle from hanging down, design §3 limb pose)
    ang[3].push([times[k], 2 * Math.acos(Math.min(1, Math.abs(tr.r[k][3]))) * 180 / Math.PI]);
  }
  return { pos, ang };
}
const plots = {};
function drawPlot(canvasEl, title, yUnit, series, names, tau) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvasEl.clientWidth, h = canvasEl.clientHeight;
  if (canvasEl.width !== Math.round(w * dpr)) canvasEl.width = Math.round(w * dpr);
  if (canvasEl.height !== Math.round(h * dpr)) canvasEl.height = Math.round(h * dpr);
  const g = canvasEl.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  g.fillStyle = '#fff'; g.fillRect(0, 0, w, h);
  const L = 62, R = 80, T = 22, B = 34;
  let yMin = Infinity, yMax = -Infinity;
  for (const s of series) for (const [, y] of s) { yMin = Math.min(yMin, y); yMax = Math.max(yMax, y); }
  if (!(yMax >= yMin)) { yMin = 0; yMax = 1; }
  if (yMax - yMin < 1e-9) { yMin -= 1; yMax += 1; }
  const pad = (yMax - yMin) * 0.05; yMin -= pad; yMax += pad;
  const X = (t) => L + (t - tMin) / (tMax - tMin) * (w - L - R);
  const Y = (y) => T + (yMax - y) / (yMax - yMin) * (h - T - B);
  g.font = '11px system-ui, sans-serif';
  g.strokeStyle = '#e3e3e3'; g.fillStyle = '#444'; g.lineWidth = 1;
  const ys = niceStep((yMax - yMin) / 5);
  g.textAlign = 'right'; g.textBaseline = 'middle';
  for (let y = Math.ceil(yMin / ys) * ys; y <= yMax; y += ys) {
    g.beginPath(); g.moveTo(L, Y(y)); g.lineTo(w - R, Y(y)); g.stroke();
    g.fillText(Number(y.toPrecision(6)).toString(), L - 4, Y(y));
  }
  const xs = niceStep((tMax - tMin) / 6);
  g.textAlign = 'center'; g.textBaseline = 'top';
  for (let t = Math.ceil(tMin / xs) * xs; t <= tMax + 1e-12; t += xs) {
    g.beginPath(); g.moveTo(X(t), T); g.lineTo(X(t), h - B); g.stroke();
    g.fillText(Number(t.toPrecision(6)).toString(), X(t), h - B + 3);
  }
  g.strokeStyle = '#888'; g.strokeRect(L, T, w - L - R, h - T - B);
  g.fillText(hasTime ? 'time (s)' : 'motion parameter u (no times in the data)', L + (w - L - R) / 2, h - 14);
  g.textAlign = 'left'; g.textBaseline = 'alphabetic';
  g.font = 'bold 12px system-ui, sans-serif';
  g.fillText(title + ' (' + yUnit + ')', L, 15);
  g.font = '11px system-ui, sans-serif';
  series.forEach((s, i) => {
    g.strokeStyle = plotColors[i]; g.lineWidth = 1.5; g.beginPath();
    s.forEach(([t, y], k) => (k ? g.lineTo(X(t), Y(y)) : g.moveTo(X(t), Y(y))));
    g.stroke();
    g.fillStyle = plotColors[i];
    g.fillRect(w - R + 8, T + 4 + i * 16, 12, 3);
    g.fillText(names[i], w - R + 24, T + 9 + i * 16);
  });
  const cx = X(Math.min(Math.max(tau, tMin), tMax));  // the cursor at the current time
  g.strokeStyle = '#000'; g.lineWidth = 1.5; g.setLineDash([4, 3]);
  g.beginPath(); g.moveTo(cx, T); g.lineTo(cx, h - B); g.stroke(); g.setLineDash([]);
  canvasEl.dataset.cursorX = cx.toFixed(2);
}
function drawPlots(tau) {
  const item = tracks[Number(plotSelect.value)];
  if (!item) return;
  if (!plots.item || plots.item !== item) { plots.item = item; plots.series = seriesOf(item); }
  const u = item.input.unit;
  drawPlot($('plot-position'), item.tr.name + ': position', u, plots.series.pos, ['x', 'y', 'z'], tau);
  drawPlot($('plot-angles'), item.tr.name + ': Euler angles XYZ, rotation angle', 'deg', plots.series.ang,
    ['about x', 'about y', 'about z', 'rotation'], tau);
}
plotSelect.addEventListener('change', () => drawPlots(current));

// ---------------------------------------------------------------- time update
let current = tMin;
function setTime(tau) {
  current = Math.min(Math.max(tau, tMin), tMax);
  $('time').value = String(Math.round((current - tMin) / (tMax - tMin) * 1000));
  $('time-label').textContent = hasTime ? current.toFixed(3) + ' s of ' + tMax.toFixed(3) + ' s'
    : 'u = ' + current.toFixed(3);
  const showObj = $('layer-objects').checked, showFrames = $('layer-frames').checked;
  for (const item of tracks) {
    const k = indexAt(item.times, item.present, current);
    const kk = k >= 0 ? k : item.present.indexOf(true);
    item.current.visible = kk >= 0 && (!item.tr.key_positions || k >= 0);
    if (kk < 0) continue;
    place(item.current, item.tr.p[kk], item.tr.r[kk], 1);
    item.currentFrame.scale.setScalar(baseLen * objectScale);
    item.currentFrame.visible = showFrames && item.tr.kind !== 'joint';  // a joint is a point (seed)
    item.object.scale.setScalar(objectSize(item));
    item.object.visible = showObj;
  }
  for (const s of skeletons) {
    const sk = s.input.skeleton;
    const k = indexAt(sk.t, s.present, current);
    const frame = sk.points[k >= 0 ? k : Math.max(0, s.present.indexOf(true))] || [];
    const lp = s.lines.geometry.attributes.position, pp = s.points.geometry.attributes.position;
    // a landmark the frame lacks collapses onto one it has (a zero-length segment, a hidden point)
    const fallback = frame.find((p) => p) || [centre.x, centre.y, centre.z];
    skeletonPairs.forEach(([a, b], i) => {
      const pa = frame[a] || frame[b] || fallback, pb = frame[b] || pa;
      lp.setXYZ(2 * i, ...pa); lp.setXYZ(2 * i + 1, ...pb);
    });
    skeletonJoints.forEach((j, i) => pp.setXYZ(i, ...(frame[j] || fallback)));
    s.lines.geometry.computeBoundingSphere(); s.points.geometry.computeBoundingSphere();
    lp.needsUpdate = true; pp.needsUpdate = true;
    s.group.visible = $('layer-skeleton').checked && !s.group.userData.hidden && frame.length > 0;
  }
  drawPlots(current);
  renderNow();
}
$('time').addEventListener('input', () => setTime(tMin + Number($('time').value) / 1000 * (tMax - tMin)));

// ---------------------------------------------------------------- layers
function applyLayers() {
  gridGroup.visible = $('layer-grid').checked;
  for (const item of tracks) if (item.traj) item.traj.visible = $('layer-trajectory').checked;
  const black = $('layer-black').checked;
  scene.background = new THREE.Color(black ? 0x000000 : 0xffffff);  // white by default, black on request
  $('view').classList.toggle('dark', black);
  objectScale = Number($('size').value) / 100;
  rebuildStatics();
  setTime(current);
}
for (const id of ['layer-skeleton', 'layer-trajectory', 'layer-frames', 'layer-keys', 'layer-objects',
  'layer-grid', 'layer-black', 'density', 'size']) $(id).addEventListener('input', applyLayers);

// ---------------------------------------------------------------- render loop, play
function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (w && h && (canvas.width !== Math.round(w * renderer.getPixelRatio()) || canvas.height !== Math.round(h * renderer.getPixelRatio()))) {
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
}
let frames = 0;
function renderNow() { resize(); renderer.render(scene, camera); frames++; }
controls.addEventListener('change', renderNow);
window.addEventListener('resize', () => { renderNow(); drawPlots(current); });

let playing = false, last = 0;
const duration = hasTime ? tMax - tMin : 5;  // seconds of playback (u plays over 5 s)
$('play').addEventListener('click', () => {
  playing = !playing;
  $('play').textContent = playing ? 'Pause' : 'Play';
  if (playing) { if (current >= tMax) setTime(tMin); last = performance.now(); requestAnimationFrame(tick); }
});
function tick(now) {
  if (!playing) return;
  const dt = (now - last) / 1000; last = now;
  let t = current + dt * (tMax - tMin) / duration;
  if (t > tMax) t = tMin;  // loop
  setTime(t);
  requestAnimationFrame(tick);
}

applyLayers();
// for tests and scripts: the current time and a way to set it
window.dqmViewer = {
  setTime, get time() { return current; }, tMin, tMax, timeUnit,
  tracks: tracks.map((x) => x.tr.name), frames: () => frames, ready: true,
};
document.body.dataset.ready = 'true';
