// The rsc strategy viewer (docs/viewer.md): the workcell in 3D (three.js; the robot from its
// URDF through urdf-loader, meshes embedded) and the strategy as a play the user steers. All
// data comes from the rsc-view/1 document `rsc view` inlines into the page; nothing is
// fetched, so the page works from file:// with no network.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import URDFLoader from 'urdf-loader';

const D = JSON.parse(document.getElementById('rsc-data').textContent);
const $ = (id) => document.getElementById(id);

function fail(msg) {
  const e = $('error');
  e.hidden = false;
  e.textContent = msg;
}

function fmt(v) {
  if (v === null || v === undefined || !Number.isFinite(v)) return 'inf';
  return String(Math.round(v * 1000) / 1000);
}

// --- geometry helpers -------------------------------------------------------------------
function poseMatrix(p) {
  const m = new THREE.Matrix4();
  m.compose(new THREE.Vector3(...p.p), new THREE.Quaternion(...p.q), new THREE.Vector3(1, 1, 1));
  return m;
}
function applyPose(obj, p) {
  obj.matrixAutoUpdate = true;
  poseMatrix(p).decompose(obj.position, obj.quaternion, obj.scale);
}
function b64ToBuffer(b64) {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out.buffer;
}
// An Object3D of an embedded mesh (STL, OBJ or DAE), in the file's own coordinates.
function meshObject(key, material) {
  const m = D.meshes[key];
  if (!m) throw new Error(`mesh ${key} is not embedded`);
  const buf = b64ToBuffer(m.b64);
  if (m.ext === 'stl') {
    const geom = new STLLoader().parse(buf);
    geom.computeVertexNormals();
    return new THREE.Mesh(geom, material);
  }
  const text = new TextDecoder().decode(buf);
  if (m.ext === 'obj') {
    const o = new OBJLoader().parse(text);
    o.traverse((c) => { if (c.isMesh) c.material = material; });
    return o;
  }
  if (m.ext === 'dae') return new ColladaLoader().parse(text, '').scene;
  throw new Error(`mesh format .${m.ext} is not supported by the viewer`);
}
// Geometry of a scene shape centred on its frame (cylinders and capsules along z).
function shapeObject(shape, material) {
  let mesh;
  switch (shape.kind) {
    case 'box': mesh = new THREE.Mesh(new THREE.BoxGeometry(...shape.size), material); break;
    case 'sphere': mesh = new THREE.Mesh(new THREE.SphereGeometry(shape.radius, 24, 16), material); break;
    case 'cylinder':
      mesh = new THREE.Mesh(new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 32), material);
      mesh.rotation.x = Math.PI / 2;
      break;
    case 'capsule':
      mesh = new THREE.Mesh(new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 24), material);
      mesh.rotation.x = Math.PI / 2;
      break;
    case 'mesh':
      mesh = meshObject(shape.mesh, material);
      mesh.scale.set(...shape.scale);
      break;
    default: throw new Error(`unknown shape ${shape.kind}`);
  }
  const g = new THREE.Group();
  g.add(mesh);
  return g;
}
function textSprite(text, color = '#223') {
  const c = document.createElement('canvas');
  const ctx = c.getContext('2d');
  ctx.font = '28px sans-serif';
  const w = Math.ceil(ctx.measureText(text).width) + 12;
  c.width = w;
  c.height = 40;
  ctx.font = '28px sans-serif';
  ctx.fillStyle = 'rgba(255,255,255,0.75)';
  ctx.fillRect(0, 0, w, 40);
  ctx.fillStyle = color;
  ctx.fillText(text, 6, 29);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: tex, depthTest: false }));
  s.scale.set(0.03 * w / 40, 0.03, 1);
  s.renderOrder = 10;
  return s;
}

// --- scene ------------------------------------------------------------------------------
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
const canvas = $('canvas');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeef0f3);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 50);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, canvas);
function resetCamera() {
  camera.position.set(1.6, -1.3, 1.2);
  controls.target.set(0.35, 0, 0.15);
  controls.update();
}
resetCamera();
scene.add(new THREE.HemisphereLight(0xffffff, 0x8890a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1, -1, 2);
scene.add(sun);
const grid = new THREE.GridHelper(2, 20, 0xbbbbbb, 0xdddddd);
grid.rotation.x = Math.PI / 2;
grid.position.z = -0.001;
scene.add(grid);

const W = D.world;
const labels = new THREE.Group();
scene.add(labels);
for (const o of W.obstacles) {
  const g = shapeObject(o.shape, new THREE.MeshStandardMaterial({ color: 0xc8b89a, roughness: 0.9 }));
  applyPose(g, o.pose);
  scene.add(g);
}
// Locations (blue rings), Else samples (orange rings), the Else region, pre-grasp frames.
const pregraspGroup = new THREE.Group();
pregraspGroup.visible = false;
scene.add(pregraspGroup);
const elseGroup = new THREE.Group();
scene.add(elseGroup);
W.positions.forEach((p) => {
  const ring = new THREE.Mesh(new THREE.RingGeometry(0.028, 0.036, 32),
    new THREE.MeshBasicMaterial({ color: p.else ? 0xe08a1e : 0x2a62c9, side: THREE.DoubleSide }));
  applyPose(ring, p.pose);
  ring.position.z += 0.001;
  (p.else ? elseGroup : scene).add(ring);
  const l = textSprite(p.name, p.else ? '#a05a00' : '#1a3f8a');
  l.position.set(p.pose.p[0], p.pose.p[1] - 0.05, p.pose.p[2] + 0.01);
  labels.add(l);
  p.pregrasp.forEach((pg, g) => {
    if (!pg) return;
    const a = new THREE.AxesHelper(0.04);
    applyPose(a, pg);
    pregraspGroup.add(a);
    const t = textSprite(`${p.name}/${W.grasps[g].name}`, '#444');
    t.scale.multiplyScalar(0.6);
    t.position.set(pg.p[0], pg.p[1], pg.p[2] + 0.02);
    pregraspGroup.add(t);
  });
});
if (W.else) {
  const rect = new THREE.Mesh(new THREE.PlaneGeometry(W.else.size[0], W.else.size[1]),
    new THREE.MeshBasicMaterial({ color: 0xf2b45c, transparent: true, opacity: 0.25, side: THREE.DoubleSide, depthWrite: false }));
  applyPose(rect, W.else.pose);
  rect.position.z += 0.0005;
  elseGroup.add(rect);
}

// Objects: white/black classes coloured as named, others from a palette.
const palette = [0xd9534f, 0x3c8dbc, 0x5cb85c, 0xf0ad4e, 0x9b59b6, 0x1abc9c, 0x795548];
const objects = W.objects.map((o, i) => {
  let color = palette[i % palette.length];
  if (o.classes.includes('white') || o.name.startsWith('white')) color = 0xf4f4f0;
  if (o.classes.includes('black') || o.name.startsWith('black')) color = 0x2b2b2b;
  const g = shapeObject(o.shape, new THREE.MeshStandardMaterial({ color, roughness: 0.6 }));
  const holder = new THREE.Group();  // the object's frame (bottom centre)
  applyPose(g, o.shape_pose);
  holder.add(g);
  const l = textSprite(o.name);
  l.position.set(0, 0, (o.shape.size ? o.shape.size[2] : 0.1) + 0.03);
  holder.add(l);
  holder.userData = { index: i, shapeOffset: poseMatrix(o.shape_pose) };
  scene.add(holder);
  return holder;
});

// --- robot ------------------------------------------------------------------------------
const R = D.robot;
const loader = new URDFLoader();
loader.parseVisual = true;
loader.parseCollision = true;
loader.workingPath = '';
loader.loadMeshCb = (path, manager, material, done) => {
  try {
    const key = path.replace(/^.*\//, '');
    done(meshObject(key, material));
  } catch (e) {
    done(null, e);
  }
};
const robot = loader.parse(R.urdf);
applyPose(robot, R.base);
robot.traverse((c) => {
  if (c.isMesh) {
    c.material = new THREE.MeshStandardMaterial({ color: 0x8a96a8, roughness: 0.5, metalness: 0.1 });
  }
});
// Show visuals where a link has them, its collision geometry otherwise.
for (const link of Object.values(robot.links)) {
  const kids = link.children;
  const hasVisual = kids.some((c) => c.isURDFVisual);
  for (const c of kids) if (c.isURDFCollider) c.visible = !hasVisual;
}
scene.add(robot);
const eeLink = robot.links[R.ee_link];
if (!eeLink) fail(`ee_link ${R.ee_link} is not a link of the URDF`);
const tcpFrame = new THREE.Group();
applyPose(tcpFrame, R.tcp);
eeLink.add(tcpFrame);
const graspFrames = W.grasps.map((g) => {
  const f = new THREE.Group();
  applyPose(f, g.frame_inv);
  tcpFrame.add(f);
  return f;
});
let config = R.home.slice();
function setConfig(q) {
  config = q.slice();
  R.joints.forEach((name, i) => robot.setJointValue(name, q[i]));
}
setConfig(R.home);

// Places every object as state s says; the held one hangs from the gripper.
function placeObjects(st) {
  objects.forEach((holder, i) => {
    const p = st.pos[i];
    if (st.held === i) {
      // Shape centre = TCP * grasp.frame^-1; the holder is the object frame.
      graspFrames[st.grasp].add(holder);
      holder.matrixAutoUpdate = true;
      holder.userData.shapeOffset.clone().invert().decompose(holder.position, holder.quaternion, holder.scale);
      holder.visible = true;
    } else if (p >= 0) {
      scene.add(holder);
      applyPose(holder, W.positions[p].pose);
      holder.visible = true;
    } else {
      holder.visible = false;
    }
  });
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
  }
}

// --- animation ----------------------------------------------------------------------------
let speed = 1;
let anim = null;  // {frames: [{q, onReach}], seg, t, resolve}
function jointDist(a, b) {
  let d = 0;
  for (let i = 0; i < a.length; ++i) d = Math.max(d, Math.abs(a[i] - b[i]));
  return d;
}
// The waypoints of a motion entry {path, rev, approach}; approaches go there and back.
function motionFrames(mo) {
  if (!mo) return null;
  let pts = D.paths[mo.path].map((q) => q.slice());
  if (mo.rev) pts.reverse();
  return pts;
}
// Animates through waypoints (rad/s scaled by speed); calls mid() at the far end of an
// approach. Resolves when done.
function animate(points, mid) {
  return new Promise((resolve) => {
    if (!points || points.length === 0 || speed === 0) {
      if (points && points.length) {
        if (mid) { setConfig(points[points.length - 1]); mid(); }
        setConfig(mid ? points[0] : points[points.length - 1]);
      }
      resolve();
      return;
    }
    const seq = [config.slice(), ...points];
    const marks = [];
    if (mid) {
      const back = points.slice().reverse();
      marks.push(seq.length - 1);
      seq.push(...back);
    }
    anim = { seq, seg: 0, t: 0, marks, mid, resolve };
  });
}
function stepAnimation(dt) {
  if (!anim) return;
  const radPerSec = 1.2 * speed;
  let budget = dt * radPerSec;
  while (anim && budget > 0) {
    const { seq } = anim;
    if (anim.seg >= seq.length - 1) {
      setConfig(seq[seq.length - 1]);
      const r = anim.resolve;
      anim = null;
      r();
      return;
    }
    const a = seq[anim.seg], b = seq[anim.seg + 1];
    const len = Math.max(jointDist(a, b), 1e-6);
    const remaining = (1 - anim.t) * len;
    if (budget >= remaining) {
      budget -= remaining;
      anim.seg += 1;
      anim.t = 0;
      setConfig(b);
      if (anim.marks.includes(anim.seg) && anim.mid) anim.mid();
    } else {
      anim.t += budget / len;
      budget = 0;
      setConfig(a.map((v, i) => v + (b[i] - v) * anim.t));
    }
  }
}

// --- the play ---------------------------------------------------------------------------
const N = D.nodes, S = D.states, A = D.actions;
const history = [];  // {node, spent, label, config}
let pos = -1;        // index into history
let busy = false;
let stopRequested = false;

function nodeValue(n) { return n.h > 0 ? n.hv : n.rv; }
function worstMove(n) {
  // The move the worst-case human makes: the largest value after it, if above passing.
  let best = -1, bestV = n.rv === null ? Infinity : n.rv;
  (n.m || []).forEach((mv, i) => {
    const v = nodeValue(N[mv.n]);
    const vv = v === null ? Infinity : v;
    if (vv > bestV) { best = i; bestV = vv; }
  });
  return best;
}
function current() { return history[pos]; }

function endpointConfig(st) {
  if (st.ep >= 0 && D.costmap.endpoint_configs[st.ep]) return D.costmap.endpoint_configs[st.ep];
  return null;
}

function render() {
  const cur = current();
  const n = N[cur.node];
  const st = S[n.s];
  $('state').textContent = st.name;
  $('q').textContent = String(n.q) + (n.acc ? ' (accepting)' : '');
  $('h').textContent = String(n.h);
  const v = n.acc ? 0 : nodeValue(n);
  $('value').textContent = fmt(v);
  $('spent').textContent = fmt(cur.spent);
  document.body.dataset.node = String(cur.node);
  document.body.dataset.stateId = st.id;
  document.body.dataset.accepting = n.acc ? '1' : '0';
  const turn = $('turn');
  turn.className = '';
  const moves = $('moves');
  moves.innerHTML = '';
  if (n.acc) {
    turn.textContent = `task complete: total cost ${fmt(cur.spent)}`;
    turn.className = 'done';
  } else if (n.cut) {
    turn.textContent = `not in this page: ${D.truncated.text} (rsc view --max-nodes raises the limit)`;
    turn.className = 'fail';
  } else if (n.a === undefined) {
    turn.textContent = 'the robot has no action that guarantees the task from here';
    turn.className = 'fail';
  } else {
    const act = A[n.a];
    const rv = fmt(n.rv);
    if (n.h > 0) {
      turn.textContent = `human's turn (${n.h} move${n.h === 1 ? '' : 's'} left); then the robot: ${act.name}, cost ${fmt(n.c)}`;
      const worst = worstMove(n);
      const pass = button(`pass → robot ${act.name} (value ${rv})`, 'pass', () => doPass());
      pass.id = 'pass';
      pass.className = 'pass';
      moves.appendChild(pass);
      const w = button(`worst human: ${worst < 0 ? 'pass' : n.m[worst].t}`, 'worst', () => doWorst());
      w.id = 'worst';
      w.className = 'worst';
      moves.appendChild(w);
      n.m.forEach((mv, i) => {
        const b = button(`${mv.t} → value ${fmt(nodeValue(N[mv.n]))}`, mv.x, () => doMove(i));
        b.dataset.move = String(i);
        b.dataset.label = mv.t;
        b.dataset.value = fmt(nodeValue(N[mv.n]));
        moves.appendChild(b);
      });
    } else {
      turn.textContent = `robot's turn (no human moves left): ${act.name}, cost ${fmt(n.c)}`;
      const b = button(`robot ${act.name} (value ${rv})`, act.text, () => doPass());
      b.id = 'pass';
      b.className = 'pass';
      moves.appendChild(b);
    }
  }
  const log = $('log');
  log.innerHTML = '';
  history.forEach((h, i) => {
    const li = document.createElement('li');
    li.textContent = h.label;
    if (i === pos) li.className = 'current';
    li.onclick = () => { if (!busy) { pos = i; show(); } };
    log.appendChild(li);
  });
  $('back').disabled = pos <= 0 || busy;
  $('forward').disabled = pos >= history.length - 1 || busy;
  for (const b of moves.querySelectorAll('button')) b.disabled = busy;
  renderDfa(n.q);
  renderCostmap(st);
}
function button(text, title, fn) {
  const b = document.createElement('button');
  b.textContent = text;
  b.title = title;
  b.onclick = fn;
  return b;
}
function show() {
  clearCollision();
  const cur = current();
  const st = S[N[cur.node].s];
  placeObjects(st);
  setConfig(cur.config);
  render();
}
function push(entry) {
  history.length = pos + 1;
  history.push(entry);
  pos = history.length - 1;
}
async function doPass() {
  if (busy) return;
  const cur = current();
  const n = N[cur.node];
  if (n.acc || n.a === undefined) return;
  busy = true;
  render();
  const act = A[n.a];
  const before = S[n.s], after = S[N[n.n].s];
  placeObjects(before);
  const pts = motionFrames(n.mo);
  if (act.kind === 'grab' || act.kind === 'drop') {
    await animate(pts, () => placeObjects(after));
    placeObjects(after);
  } else {
    await animate(pts);
    placeObjects(after);
  }
  const endQ = endpointConfig(after) || config;
  if (!pts) setConfig(endQ);
  push({ node: n.n, spent: cur.spent + n.c, label: `robot ${act.name} (cost ${fmt(n.c)})`, config: config.slice(), action: act.name, cost: n.c });
  busy = false;
  show();
}
function doMove(i) {
  if (busy) return;
  const cur = current();
  const n = N[cur.node];
  const mv = n.m[i];
  push({ node: mv.n, spent: cur.spent, label: `human ${mv.t}`, config: cur.config.slice(), move: mv.t });
  show();
}
async function doWorst() {
  const n = N[current().node];
  const w = worstMove(n);
  if (w < 0) await doPass();
  else doMove(w);
}
async function autoplay(adversarial) {
  if (busy) return;
  stopRequested = false;
  document.body.dataset.autoplay = 'running';
  for (let steps = 0; steps < 10000 && !stopRequested; ++steps) {
    const n = N[current().node];
    if (n.acc || n.a === undefined) break;
    if (adversarial && n.h > 0) await doWorst();
    else await doPass();
    if (speed > 0) await new Promise((r) => setTimeout(r, 150 / speed));
  }
  document.body.dataset.autoplay = 'done';
}

// --- side panels -----------------------------------------------------------------------
function renderDfa(q) {
  const box = $('dfa');
  for (const g of box.querySelectorAll('g.node')) {
    const t = g.querySelector('title');
    const on = t && t.textContent === String(q);
    for (const shape of g.querySelectorAll('ellipse, polygon')) {
      if (!shape.dataset.fill) shape.dataset.fill = shape.getAttribute('fill') || 'none';
      shape.setAttribute('fill', on ? '#ffd84d' : shape.dataset.fill);
    }
  }
  for (const tr of $('dfa-edges').querySelectorAll('tr[data-src]')) {
    tr.className = tr.dataset.src === String(q) ? 'current-q' : '';
  }
}
function renderCostmap(st) {
  const C = D.costmap;
  const G = W.grasps.length;
  let r = 0;
  if (st.held >= 0) r = C.holding_roadmap[C.object_shape[st.held] * G + st.grasp];
  $('roadmap').textContent = C.roadmaps[r] || '';
  const table = $('costmap');
  table.innerHTML = '';
  if (st.ep < 0) {
    $('costmap-note').textContent = 'The hand is somewhere else (ELSE): costs from every pre-grasp apply.';
    return;
  }
  $('costmap-note').textContent = `least cost from ${C.endpoints[st.ep]} (n: number of conditional rules)`;
  const head = document.createElement('tr');
  head.innerHTML = '<th>to</th><th>cost</th><th>n</th>';
  table.appendChild(head);
  C.cost[r][st.ep].forEach((c, b) => {
    if (!c || b === st.ep) return;
    const tr = document.createElement('tr');
    tr.innerHTML = `<td>${C.endpoints[b]}</td><td>${fmt(c[0])}</td><td>${c[1]}</td>`;
    table.appendChild(tr);
  });
}
function setupPanels() {
  $('title').textContent = `rsc view: ${D.name}`;
  $('summary').textContent = `E_p = ${D.value_text}, budget E = ${fmt(D.budget)}, k = ${D.human_moves}: ` +
    (D.winning ? 'winning' : 'NOT winning');
  $('formula').textContent = D.formula;
  // The DFA picture is Graphviz's SVG (ids and titles are ours: numbers and guards).
  $('dfa').innerHTML = D.dfa.svg.replace(/^[\s\S]*?(<svg)/, '$1');
  const t = $('dfa-edges');
  t.innerHTML = '<tr><th>from</th><th>to</th><th>guard</th></tr>';
  for (const e of D.dfa.edges) {
    const tr = document.createElement('tr');
    tr.dataset.src = String(e.src);
    const acc = D.dfa.accepting[e.dst] ? ' (accepting)' : (e.dst === D.dfa.sink ? ' (sink)' : '');
    tr.innerHTML = `<td>${e.src}</td><td>${e.dst}${acc}</td><td class="guard"></td>`;
    tr.querySelector('.guard').textContent = e.guard;
    t.appendChild(tr);
  }
  if (D.spoil.length) {
    $('spoil-panel').hidden = false;
    $('spoil-reason').textContent = D.reason;
    const ol = $('spoil');
    for (const s of D.spoil) {
      const li = document.createElement('li');
      li.textContent = s.text;
      ol.appendChild(li);
    }
  }
  $('back').onclick = () => { if (!busy && pos > 0) { pos -= 1; show(); } };
  $('forward').onclick = () => { if (!busy && pos < history.length - 1) { pos += 1; show(); } };
  $('play-nominal').onclick = () => autoplay(false);
  $('play-adversarial').onclick = () => autoplay(true);
  $('stop').onclick = () => { stopRequested = true; };
  $('speed').onchange = (e) => { speed = Number(e.target.value); };
  $('show-pregrasp').onchange = (e) => { pregraspGroup.visible = e.target.checked; };
  $('show-else').onchange = (e) => { elseGroup.visible = e.target.checked; };
  $('show-labels').onchange = (e) => { labels.visible = e.target.checked; for (const o of objects) o.children[1].visible = e.target.checked; };
  $('reset-camera').onclick = resetCamera;
  $('replay-spoil').onclick = replaySpoil;
}
async function replaySpoil() {
  if (busy) return;
  busy = true;
  const items = $('spoil').children;
  setConfig(R.home);
  for (let i = 0; i < D.spoil.length; ++i) {
    const s = D.spoil[i];
    for (const li of items) li.className = '';
    if (items[i]) items[i].className = 'current';
    const before = S[s.s];
    placeObjects(before);
    $('state').textContent = before.name;
    $('q').textContent = String(s.q);
    $('h').textContent = String(s.h);
    if (s.kind === 'robot' && s.to !== undefined) {
      const after = S[s.to];
      const act = A[s.a];
      if (act.kind === 'grab' || act.kind === 'drop') await animate(motionFrames(s.mo), () => placeObjects(after));
      else await animate(motionFrames(s.mo));
      placeObjects(after);
    } else if (s.kind === 'human' && s.to !== undefined) {
      placeObjects(S[s.to]);
      await new Promise((r) => setTimeout(r, speed > 0 ? 500 / speed : 0));
    }
  }
  busy = false;
  show();
}

// --- recorded `rsc simulate` runs (rsc-runs/1, docs/simulate.md "Run record") -----------
// A run replays from its start: objects at their recorded frames, the arm along the joint
// waypoints it followed, the held object hanging from the gripper. At a colliding segment
// the arm stops at the configuration where the collision was found, the colliding link (or
// held object) turns red, what it hit orange, and a label names them; "continue" goes on.
let RUNS = null;
let runState = null;  // {index, event, total, status, collision, frames, held, grasp}
const redMaterial = new THREE.MeshStandardMaterial({ color: 0xff0000, emissive: 0x660000, roughness: 0.5 });
const hitMaterial = new THREE.MeshStandardMaterial({ color: 0xff9900, emissive: 0x442200, roughness: 0.5 });
let painted = [];    // {mesh, material}: meshes recoloured for a collision
let redParts = [];   // names of what is drawn red
let collisionLabel = null;
// Obstacles of the run's world that the page's scene does not have (a table simulated with
// another --scene), drawn translucent violet with their names.
const runObstacles = new THREE.Group();
scene.add(runObstacles);
function drawRunObstacles(doc) {
  for (const c of runObstacles.children.slice()) runObstacles.remove(c);
  const extra = [];
  for (const o of doc.obstacles || []) {
    const mine = W.obstacles.find((p) => p.name === o.name);
    if (mine && dist3(mine.pose.p, o.pose.p) < 1e-6) continue;
    extra.push(o.name);
    if (o.shape.kind === 'mesh') continue;  // not in the record
    const g = shapeObject(o.shape, new THREE.MeshStandardMaterial({ color: 0x8e44ad, transparent: true, opacity: 0.6 }));
    applyPose(g, o.pose);
    runObstacles.add(g);
    const l = textSprite(`${o.name} (run's world)`, '#6c2a8a');
    l.position.set(o.pose.p[0], o.pose.p[1], o.pose.p[2] + 0.06);
    runObstacles.add(l);
  }
  return extra;
}
function dist3(a, b) { return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

function linkMeshes(name) {
  const link = robot.links[name];
  const out = [];
  if (!link) return out;
  for (const c of link.children) {
    if (c.isURDFVisual || c.isURDFCollider) c.traverse((m) => { if (m.isMesh) out.push(m); });
  }
  return out;
}
function objectMeshes(i) {
  const out = [];
  objects[i].children[0].traverse((m) => { if (m.isMesh) out.push(m); });
  return out;
}
function paint(meshes, material) {
  for (const m of meshes) {
    painted.push({ mesh: m, material: m.material });
    m.material = material;
  }
}
function clearCollision() {
  for (const p of painted.reverse()) p.mesh.material = p.material;
  painted = [];
  redParts = [];
  if (collisionLabel) {
    collisionLabel.parent.remove(collisionLabel);
    collisionLabel = null;
  }
}
// Object frames as recorded; the held one hangs from the gripper.
function placeFrames(rs) {
  objects.forEach((holder, i) => {
    if (rs.held === i) {
      graspFrames[rs.grasp].add(holder);
      holder.matrixAutoUpdate = true;
      holder.userData.shapeOffset.clone().invert().decompose(holder.position, holder.quaternion, holder.scale);
    } else {
      scene.add(holder);
      applyPose(holder, rs.frames[i]);
    }
    holder.visible = true;
  });
}
function sleep(ms) { return new Promise((r) => setTimeout(r, speed > 0 ? ms / speed : 0)); }
function runStatus(text, cls = '') {
  const s = $('run-status');
  s.textContent = text;
  s.className = cls;
}
function runIssueText(run) {
  const v = run.issues.filter((i) => i.violation).map((i) => i.kind);
  const o = run.issues.filter((i) => !i.violation).map((i) => i.kind);
  return [...new Set(v)].join(', ') + (o.length ? `${v.length ? '; ' : ''}${[...new Set(o)].join(', ')}` : '');
}
function setupRuns(doc, source) {
  RUNS = null;
  TICKS = [];
  $('tick-panel').hidden = true;
  delete document.body.dataset.tickRun;
  for (const c of runObstacles.children.slice()) runObstacles.remove(c);
  $('runs').innerHTML = '';
  $('run-log').innerHTML = '';
  runStatus('');
  const names = W.objects.map((o) => o.name);
  if (!doc || doc.format !== 'rsc-runs/1') {
    $('runs-summary').textContent = `${source}: not a run record of rsc simulate (format rsc-runs/1)`;
    return false;
  }
  if (doc.scene !== D.name || JSON.stringify(doc.objects) !== JSON.stringify(names) ||
      JSON.stringify(doc.joints) !== JSON.stringify(R.joints) || !Array.isArray(doc.runs)) {
    $('runs-summary').textContent = `${source}: the runs are of scene ${doc.scene}, not of this page's ${D.name} (or its objects or joints differ)`;
    return false;
  }
  RUNS = doc;
  // Tick samples (tick mode): a run whose samples are malformed replays its steps, and the
  // summary says where and why.
  const tickErrors = [];
  TICKS = doc.runs.map((run) => {
    try {
      return tickSamples(doc, run);
    } catch (e) {
      tickErrors.push(`run ${run.run}, ${e.message}`);
      return null;
    }
  });
  delete document.body.dataset.tickError;
  if (tickErrors.length) document.body.dataset.tickError = tickErrors[0];
  const tickRuns = TICKS.filter((t) => t).length;
  $('runs-source').textContent = source;
  const extra = drawRunObstacles(doc);
  const same = doc.E_p === D.value || (doc.E_p !== null && D.value !== null && Math.abs(doc.E_p - D.value) <= 1e-9 * Math.max(1, Math.abs(D.value)));
  $('runs-summary').textContent = `${doc.runs_simulated} runs simulated (${doc.human} human, seed ${doc.seed}), ` +
    `${doc.violations} with violations; ${doc.runs.length} recorded (run 1 and violating runs)` +
    (same ? '' : ` — simulated with another strategy (E_p ${fmt(doc.E_p)})`) +
    (extra.length ? ` — obstacles only in the runs' world: ${extra.join(', ')}` : '') +
    (tickRuns ? ` — tick mode at ${doc.tick.rate} Hz: ${tickRuns} run${tickRuns === 1 ? '' : 's'} with tick samples` : '') +
    (tickErrors.length ? ` — malformed tick samples, ${tickErrors.length === 1 ? 'that run replays' : `${tickErrors.length} runs replay`} ` +
      `its steps only: ${tickErrors[0]}${tickErrors.length > 1 ? ` (and ${tickErrors.length - 1} more)` : ''}` : '');
  doc.runs.forEach((run, i) => {
    const li = document.createElement('li');
    if (run.violation) li.className = 'violation';
    const issues = runIssueText(run);
    const b = button(`${run.violation ? '⚠ ' : ''}run ${run.run}: cost ${fmt(run.cost)}, ${run.completed ? 'completed' : 'not completed'}` +
      (TICKS[i] && Number.isInteger(run.ticks) ? `, ${run.ticks} ticks` : '') +
      `, ${run.human_moves} human move${run.human_moves === 1 ? '' : 's'}${issues ? ` — ${issues}` : ''}`,
      run.issues.map((x) => `${x.kind}: ${x.detail}`).join('\n') || 'no issues', () => replayRun(i));
    b.dataset.run = String(i);
    li.appendChild(b);
    $('runs').appendChild(li);
  });
  document.body.dataset.runs = String(doc.runs.length);
  return true;
}
// Moves object i from its frame to `to` in a short glide (pose interpolation).
async function glideObject(i, from, to) {
  const steps = speed > 0 ? 12 : 0;
  const a = poseMatrix(from), b = poseMatrix(to);
  const pa = new THREE.Vector3(), qa = new THREE.Quaternion(), pb = new THREE.Vector3(), qb = new THREE.Quaternion(), sc = new THREE.Vector3();
  a.decompose(pa, qa, sc);
  b.decompose(pb, qb, sc);
  const lift = 0.08;
  for (let s = 1; s <= steps; ++s) {
    const u = s / steps;
    const h = objects[i];
    h.position.lerpVectors(pa, pb, u);
    h.position.z += lift * Math.sin(Math.PI * u);
    h.quaternion.slerpQuaternions(qa, qb, u);
    await sleep(40);
  }
}
function runLog(run) {
  const log = $('run-log');
  log.innerHTML = '';
  run.events.forEach((e) => {
    const li = document.createElement('li');
    li.textContent = e.kind === 'note' ? `note: ${e.text}` : e.kind === 'robot' ? `robot ${e.text}` : e.text;
    log.appendChild(li);
  });
}
async function replayRun(i) {
  if (busy || !RUNS) return;
  const run = RUNS.runs[i];
  clearCollision();
  stopRequested = false;
  for (const li of $('runs').children) li.classList.toggle('current', li.firstChild.dataset.run === String(i));
  runState = { index: i, event: -1, total: 0, status: 'running', collision: null, frames: run.start.objects.slice(), held: -1, grasp: -1 };
  setConfig(run.start.q);
  placeFrames(runState);
  runLog(run);
  setupTickPanel(i);
  $('run-buttons').hidden = false;
  await continueRun();
}
// A record that does not fit the page (indices out of range in a hand-edited file) ends the
// replay with its reason instead of leaving the page busy.
async function continueRun() {
  if (busy || !runState) return;
  stopRequested = false;
  try {
    await continueRunSteps();
  } catch (e) {
    busy = false;
    runState.status = 'error';
    document.body.dataset.run = 'error';
    runStatus(`the record cannot be replayed here: ${e.message}`, 'collision');
    render();
  }
}
async function continueRunSteps() {
  const run = RUNS.runs[runState.index];
  busy = true;
  render();
  $('run-continue').disabled = true;
  clearCollision();
  document.body.dataset.run = 'running';
  runStatus(`replaying run ${run.run}…`);
  const items = $('run-log').children;
  const T = TICKS[runState.index];
  let ev = runState.event + 1;
  for (; ev < run.events.length && !stopRequested; ++ev) {
    const e = run.events[ev];
    for (const li of items) li.classList.remove('current');
    if (items[ev]) { items[ev].classList.add('current'); items[ev].scrollIntoView({ block: 'nearest' }); }
    runState.event = ev;
    if (e.kind === 'human' && e.object !== undefined) {
      await glideObject(e.object, runState.frames[e.object], e.to);
      runState.frames[e.object] = e.to;
      placeFrames(runState);
      await sleep(200);
    } else if (e.kind === 'robot' && T && T.first.has(ev)) {
      // Tick mode: through the recorded cycles at their times (from where the arm is:
      // the previous sample, or the sample scrubbed to).
      const a = T.first.get(ev), b = T.last.get(ev);
      const from = runState.resume !== undefined && runState.resume >= a && runState.resume <= b ? runState.resume : Math.max(a - 1, 0);
      runState.resume = undefined;
      if (from === a) setConfig(T.samples[a].q);
      if (e.path) {
        runState.held = e.held;
        runState.grasp = e.grasp;
        placeFrames(runState);
      }
      const c = e.collision;
      let to = b;
      if (c) {  // the cycle nearest the recorded colliding configuration
        for (let k = a; k <= b; ++k) if (jointDist(T.samples[k].q, c.q) < jointDist(T.samples[to].q, c.q)) to = k;
      }
      T.stoppedAt = undefined;
      await playTicks(T, from, Math.max(to, from));
      if (T.stoppedAt !== undefined) {
        runState.resume = T.stoppedAt;
        break;
      }
      if (c) {
        stopAtCollision(e, c);
        return;
      }
      applyPrimitive(runState, e);
      placeFrames(runState);
      runState.total += e.cost;
    } else if (e.kind === 'robot' && e.primitive) {
      applyPrimitive(runState, e);
      placeFrames(runState);
      runState.total += e.cost;
      await sleep(250);
    } else if (e.kind === 'robot' && e.path) {
      runState.held = e.held;
      runState.grasp = e.grasp;
      placeFrames(runState);
      const c = e.collision;
      if (c) {
        await animate([...e.path.slice(0, c.segment + 1), c.q]);
        stopAtCollision(e, c);
        return;
      }
      await animate(e.path);
      if (e.path.length) setConfig(e.path[e.path.length - 1]);
      runState.total += e.cost;
    }
  }
  busy = false;
  runState.event = ev - 1;
  if (stopRequested) {
    runState.status = 'stopped';
    document.body.dataset.run = 'stopped';
    runStatus(`run ${run.run} stopped at event ${ev}`);
    if (T) $('run-continue').disabled = false;  // a tick replay goes on from where it stopped
  } else {
    runState.status = 'done';
    document.body.dataset.run = 'done';
    const issues = runIssueText(run);
    runStatus(`run ${run.run} replayed to the end: cost ${fmt(runState.total)} (recorded ${fmt(run.cost)}), ` +
      `${run.completed ? 'completed' : 'not completed'}${issues ? ` — ${issues}` : ''}`, run.violation ? 'collision' : 'done');
  }
  render();
}
function showCollision(e, c) {
  const who = c.link !== null ? c.link : W.objects[c.held_object].name;
  if (c.link !== null) paint(linkMeshes(c.link), redMaterial);
  else paint(objectMeshes(c.held_object), redMaterial);
  redParts.push(who);
  if (c.hits === 'object' && c.object !== undefined) paint(objectMeshes(c.object), hitMaterial);
  if (c.hits === 'link' && c.what) paint(linkMeshes(c.what), hitMaterial);
  runState.collision = { action: e.action, segment: c.segment, t: c.t, link: c.link, held_object: c.held_object, what: c.what, text: c.text };
  scene.updateMatrixWorld(true);
  const at = new THREE.Vector3();
  (c.link !== null ? robot.links[c.link] : objects[c.held_object]).getWorldPosition(at);
  collisionLabel = textSprite(`collision: ${who} hits ${c.what || c.hits}`, '#b00000');
  collisionLabel.scale.multiplyScalar(1.3);
  collisionLabel.position.set(at.x, at.y, at.z + 0.12);
  scene.add(collisionLabel);
  const items = $('run-log').children;
  if (items[runState.event]) items[runState.event].classList.add('collision');
  runStatus(`collision in ${e.action}, segment ${c.segment + 1} of ${e.path.length - 1} at ${Math.round(c.t * 100)}%: ${c.text}`, 'collision');
}
// --- tick samples of a tick-mode record (docs/simulate.md "Tick mode") ------------------
// A run simulated with `rsc simulate --tick-rate HZ` carries, per robot event, at most 50 of
// its control cycles [tick, t, status, progress, q] (evenly subsampled, first and last
// kept). Such a run replays in time: the arm goes through the recorded joints q at their
// times t (linear between samples, at the Play panel's speed: 1× is real time), the panel
// shows t, the tick and the executive's status, and the run's status strip can be scrubbed.
let TICKS = [];       // per recorded run: null (step mode, or malformed samples) or {samples, first, last, end}
let tickPlay = null;  // the tick playback in progress: {T, to, time, j, resolve}
const tickColours = {
  executing: '#3a9d4f', ok: '#2f6fb5', done: '#17603a', 'not guaranteed': '#e0a020', 'needs planning': '#8e44ad',
  'no action': '#8a8f99', 'no progress': '#c0392b', stalled: '#e67e22', diverged: '#c0102b',
  'not observed': '#8a8f99', 'observation refused': '#c0102b',
};
const tickColour = (name) => tickColours[name] || '#556';
const statusClass = (name) => `st-${String(name).replace(/[^a-z]+/gi, '-')}`;
// The samples of run `run` (ri: its index in the record), flattened in event order, or null
// when no event has any; throws with the place and the reason when they are malformed.
function tickSamples(doc, run) {
  if (!Array.isArray(run.events) || !run.events.some((e) => e && e.ticks !== undefined)) return null;
  const hdr = doc.tick;
  if (!hdr || typeof hdr !== 'object' || !(hdr.rate > 0) || !Array.isArray(hdr.statuses)) {
    throw new Error('the record has tick samples but no header `tick` with `rate` and `statuses`');
  }
  const nj = R.joints.length;
  const samples = [], first = new Map(), last = new Map();
  let prevT = -Infinity, prevTick = -1;
  run.events.forEach((e, ev) => {
    if (!e || e.ticks === undefined) return;
    const where = `event ${ev + 1}${e.action ? ` (${actionName(e)})` : ''}`;
    if (!Array.isArray(e.ticks)) throw new Error(`${where}: \`ticks\` is not an array`);
    if (e.ticks_total !== undefined && !(Number.isInteger(e.ticks_total) && e.ticks_total >= e.ticks.length)) {
      throw new Error(`${where}: \`ticks_total\` ${JSON.stringify(e.ticks_total)} is not a count of at least ${e.ticks.length}`);
    }
    e.ticks.forEach((s, k) => {
      const bad = (why) => new Error(`${where}, sample ${k + 1}: ${why}`);
      if (!Array.isArray(s) || s.length !== 5) throw bad('not [tick, t, status, progress, q]');
      const [tick, t, status, progress, q] = s;
      if (!Number.isInteger(tick) || tick < 0) throw bad(`tick ${JSON.stringify(tick)} is not a cycle number`);
      if (typeof t !== 'number' || !Number.isFinite(t)) throw bad(`t ${JSON.stringify(t)} is not a time`);
      if (!Number.isInteger(status) || status < 0 || status >= hdr.statuses.length) throw bad(`status ${JSON.stringify(status)} is not an index into tick.statuses`);
      if (typeof progress !== 'number' || !Number.isFinite(progress)) throw bad(`progress ${JSON.stringify(progress)} is not a number`);
      if (!Array.isArray(q) || q.length !== nj || !q.every((v) => typeof v === 'number' && Number.isFinite(v))) throw bad(`q is not ${nj} joint values`);
      if (t < prevT || tick < prevTick) throw bad(`tick ${tick} at t ${t} goes back in time (after tick ${prevTick} at t ${prevT})`);
      prevT = t;
      prevTick = tick;
      if (!first.has(ev)) first.set(ev, samples.length);
      last.set(ev, samples.length);
      samples.push({ ev, tick, t, status, name: String(hdr.statuses[status]), progress, q });
    });
  });
  if (!samples.length) return null;
  return { samples, first, last, rate: hdr.rate, end: samples[samples.length - 1].t, total: run.ticks };
}
// The action without the run-time planning reason the record may append in brackets.
const actionName = (e) => String(e.action || '').replace(/ \[.*$/, '');
function tickLabel(s) {
  return s.name === 'executing' ? `executing ${Math.round(s.progress * 100)}%` : s.name;
}
// Shows the arm and the panel at time `time`, sample j (the last at or before it).
function showTickAt(T, j, time) {
  const s = T.samples[j];
  const run = RUNS.runs[runState.index];
  const e = run.events[s.ev];
  const atSample = Math.abs(time - s.t) < 1e-9;
  const tick = atSample ? s.tick : Math.floor(time * T.rate + 1e-9);
  const evTotal = e.ticks_total !== undefined ? e.ticks_total : e.ticks.length;
  $('tick-time').textContent = `t ${time.toFixed(2)} s · tick ${tick}` +
    (Number.isInteger(T.total) ? ` of ${T.total}` : '') + ` · ${actionName(e) || `event ${s.ev + 1}`}: ` +
    `${evTotal} tick${evTotal === 1 ? '' : 's'}, ${e.ticks.length} recorded`;
  const st = $('tick-status');
  st.textContent = tickLabel(s);
  st.className = `tick-status ${statusClass(s.name)}`;
  st.style.background = tickColour(s.name);
  const x = (1000 * time) / Math.max(T.end, 1e-9);
  const cur = $('tick-strip').querySelector('.cursor');
  if (cur) { cur.setAttribute('x1', x); cur.setAttribute('x2', x); }
  for (const r of $('tick-strip').querySelectorAll('rect.event')) r.classList.toggle('current', r.dataset.ev === String(s.ev));
  $('tick-scrub').value = String(j);
  const b = document.body.dataset;
  b.tick = String(tick);
  b.tickT = String(time);
  b.tickIndex = atSample ? String(j) : '';
  b.tickStatus = s.name;
  b.tickEvent = String(s.ev);
}
const SVGNS = 'http://www.w3.org/2000/svg';
function svgEl(tag, attrs) {
  const el = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  return el;
}
// The tick panel of run i: hidden for a step-mode run; else the run's status strip (one band
// per sample interval in its status's colour, decisions marked, robot events above).
function setupTickPanel(i) {
  const T = TICKS[i];
  const panel = $('tick-panel');
  panel.hidden = !T;
  document.body.dataset.tickRun = T ? '1' : '0';
  for (const k of ['tick', 'tickT', 'tickIndex', 'tickStatus', 'tickEvent']) delete document.body.dataset[k];
  if (!T) return;
  const svg = $('tick-strip');
  svg.innerHTML = '';
  const X = (t) => (1000 * t) / Math.max(T.end, 1e-9);
  const run = RUNS.runs[i];
  for (const [ev, a] of T.first) {
    const b = T.last.get(ev);
    const x0 = X(T.samples[a].t), x1 = Math.max(X(T.samples[b].t), x0 + 2);
    const r = svgEl('rect', { x: x0, y: 0, width: x1 - x0, height: 9, class: 'event' });
    r.dataset.ev = String(ev);
    const tt = svgEl('title', {});
    tt.textContent = `event ${ev + 1}: ${actionName(run.events[ev]) || run.events[ev].text}`;
    r.appendChild(tt);
    svg.appendChild(r);
  }
  T.samples.forEach((s, j) => {
    const n = T.samples[j + 1];
    const x0 = X(s.t), x1 = n && n.ev === s.ev ? X(n.t) : x0 + 2;
    svg.appendChild(svgEl('rect', { x: x0, y: 11, width: Math.max(x1 - x0, 1), height: 19, fill: tickColour(s.name), class: 'sample' }));
  });
  // Decisions and faults (anything but executing) stand out as marks over the strip.
  T.samples.forEach((s) => {
    if (s.name !== 'executing') svg.appendChild(svgEl('rect', { x: X(s.t) - 2, y: 9, width: 4, height: 23, fill: tickColour(s.name), class: 'mark' }));
  });
  svg.appendChild(svgEl('line', { x1: 0, x2: 0, y1: 0, y2: 32, class: 'cursor' }));
  const scrub = $('tick-scrub');
  scrub.max = String(T.samples.length - 1);
  scrub.value = '0';
  // Ticks by status over the whole run (ticks_by_status, indexed like tick.statuses).
  const legend = $('tick-legend');
  legend.innerHTML = '';
  const by = Array.isArray(run.ticks_by_status) ? run.ticks_by_status : [];
  const names = RUNS.tick.statuses;
  by.forEach((c, k) => {
    if (!(c > 0)) return;
    const sp = document.createElement('span');
    sp.className = 'legend';
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = tickColour(String(names[k]));
    sp.append(sw, `${names[k]} ${c}`);
    legend.appendChild(sp);
  });
  $('tick-rate').textContent = `${T.rate} Hz, ${Number.isInteger(T.total) ? T.total : '?'} ticks (${(T.end).toFixed(2)} s recorded)`;
  showTickAt(T, 0, T.samples[0].t);
}
// Plays the samples of T from the arm's current place (sample `from`) to sample `to`.
function playTicks(T, from, to) {
  return new Promise((resolve) => {
    if (speed === 0 || to <= from) {
      setConfig(T.samples[to].q);
      showTickAt(T, to, T.samples[to].t);
      resolve();
      return;
    }
    tickPlay = { T, to, j: from, time: T.samples[from].t, resolve };
  });
}
function stepTicks(dt) {
  if (!tickPlay) return;
  const p = tickPlay, sm = p.T.samples;
  p.time += dt * speed;
  const done = () => { tickPlay = null; p.resolve(); };
  if (p.time >= sm[p.to].t || speed === 0) {
    setConfig(sm[p.to].q);
    showTickAt(p.T, p.to, sm[p.to].t);
    done();
    return;
  }
  while (p.j + 1 < p.to && sm[p.j + 1].t <= p.time) p.j += 1;
  const a = sm[p.j], b = sm[p.j + 1];
  const u = b.t > a.t ? (p.time - a.t) / (b.t - a.t) : 1;
  setConfig(a.q.map((v, k) => v + (b.q[k] - v) * u));
  showTickAt(p.T, p.j, p.time);
  if (stopRequested) {
    p.T.stoppedAt = p.j;
    done();
  }
}
// A grab puts the object in the hand; a drop sets it down at the event's pose.
function applyPrimitive(rs, e) {
  if (e.primitive === 'grab') {
    rs.held = e.object;
    rs.grasp = e.grasp;
  } else if (e.primitive === 'drop') {
    rs.held = -1;
    rs.grasp = -1;
    rs.frames[e.object] = e.pose;
  }
}
// The replay ends at a recorded collision: the arm at the colliding configuration, the
// colliding link or held object in red.
function stopAtCollision(e, c) {
  setConfig(c.q);
  runState.total += e.cost;
  showCollision(e, c);
  runState.status = 'collision';
  document.body.dataset.run = 'collision';
  busy = false;
  $('run-continue').disabled = false;
  render();
}
// The world before event `upTo` of the run (objects, held object, cost so far).
function applyEvents(run, upTo) {
  const rs = { frames: run.start.objects.slice(), held: -1, grasp: -1, total: 0 };
  for (let ev = 0; ev < upTo; ++ev) {
    const e = run.events[ev];
    if (e.kind === 'human' && e.object !== undefined) rs.frames[e.object] = e.to;
    else if (e.kind === 'robot' && (e.primitive === 'grab' || e.primitive === 'drop')) applyPrimitive(rs, e);
    else if (e.kind === 'robot' && e.path) { rs.held = e.held; rs.grasp = e.grasp; }
    if (e.kind === 'robot' && typeof e.cost === 'number') rs.total += e.cost;
  }
  return rs;
}
// Scrubbing: the run as it was at sample j (the replay stops there; "continue" goes on).
async function seekTick(j) {
  if (!runState || !TICKS[runState.index]) return;
  if (busy) {
    stopRequested = true;
    while (busy) await new Promise((r) => setTimeout(r, 10));
  }
  const T = TICKS[runState.index];
  j = Math.max(0, Math.min(T.samples.length - 1, j));
  const s = T.samples[j];
  const run = RUNS.runs[runState.index];
  clearCollision();
  const rs = applyEvents(run, s.ev);
  const e = run.events[s.ev];
  if (e.path) { rs.held = e.held; rs.grasp = e.grasp; }
  Object.assign(runState, rs, { event: s.ev - 1, resume: j, status: 'stopped', collision: null });
  placeFrames(runState);
  setConfig(s.q);
  showTickAt(T, j, s.t);
  const items = $('run-log').children;
  for (const li of items) li.classList.remove('current');
  if (items[s.ev]) { items[s.ev].classList.add('current'); items[s.ev].scrollIntoView({ block: 'nearest' }); }
  document.body.dataset.run = 'stopped';
  runStatus(`run ${run.run} at tick ${s.tick} (t ${s.t.toFixed(2)} s), event ${s.ev + 1} ${actionName(e)}: ${tickLabel(s)}`, statusClass(s.name));
  $('run-continue').disabled = false;
}
function setupTickScrub() {
  const svg = $('tick-strip');
  const at = (ev) => {
    const T = runState && TICKS[runState.index];
    if (!T) return;
    const r = svg.getBoundingClientRect();
    const time = (Math.max(0, Math.min(r.width, ev.clientX - r.left)) / Math.max(r.width, 1)) * T.end;
    // The sample nearest that time.
    let best = 0;
    T.samples.forEach((s, k) => { if (Math.abs(s.t - time) < Math.abs(T.samples[best].t - time)) best = k; });
    seekTick(best);
  };
  svg.addEventListener('pointerdown', (ev) => { svg.setPointerCapture(ev.pointerId); at(ev); });
  svg.addEventListener('pointermove', (ev) => { if (ev.buttons & 1) at(ev); });
  $('tick-scrub').addEventListener('input', (ev) => seekTick(Number(ev.target.value)));
}
function materialColour(meshes) {
  return meshes.length ? `#${meshes[0].material.color.getHexString()}` : null;
}
function setupRunsPanel() {
  $('run-continue').onclick = () => continueRun();
  $('run-stop').onclick = () => { stopRequested = true; };
  setupTickScrub();
  $('runs-file').onchange = async (ev) => {
    const f = ev.target.files[0];
    if (!f) return;
    let doc = null;
    try {
      doc = JSON.parse(await f.text());
    } catch (e) {
      $('runs-summary').textContent = `${f.name}: not JSON (${e.message})`;
      document.body.dataset.runsLoaded = 'error';
      return;
    }
    document.body.dataset.runsLoaded = setupRuns(doc, f.name) ? f.name : 'error';
  };
  if (D.runs) setupRuns(D.runs, 'embedded');
}

// --- main loop ----------------------------------------------------------------------------
let last = performance.now();
function frame(now) {
  const dt = Math.min((now - last) / 1000, 0.1);
  last = now;
  stepAnimation(dt);
  stepTicks(dt);
  resize();
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
}

try {
  setupPanels();
  setupRunsPanel();
  const start = 0;
  const st0 = S[N[start].s];
  push({ node: start, spent: 0, label: `start: ${st0.name}`, config: R.home.slice() });
  show();
  resize();
  renderer.render(scene, camera);
  requestAnimationFrame(frame);
  document.body.dataset.ready = '1';
} catch (e) {
  fail(`rsc view: ${e.message}`);
  throw e;
}

// A small handle for the browser tests and for scripting from the console.
window.rscView = {
  data: D,
  setSpeed(s) { speed = s; $('speed').value = String(s); },
  get busy() { return busy; },
  /// World pose of the TCP as three.js computes it from the URDF (urdf-loader).
  tcp() {
    scene.updateMatrixWorld(true);
    const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
    tcpFrame.matrixWorld.decompose(p, q, s);
    return { p: p.toArray(), q: q.toArray(), config: config.slice() };
  },
  node() { return N[current().node]; },
  history() {
    return history.slice(0, pos + 1).map((e) => {
      const n = N[e.node];
      return { node: e.node, state: S[n.s].id, name: S[n.s].name, q: n.q, h: n.h, acc: n.acc, spent: e.spent, label: e.label, action: e.action, cost: e.cost, move: e.move };
    });
  },
  spent() { return current().spent; },
  autoplay,
  pass: doPass,
  /// Recorded runs: replay(i) plays run i of the record until a collision or the end;
  /// state() says where it is; colour(name) is the material colour drawn for a robot link
  /// or an object (#rrggbb); red() names what is drawn red.
  runs: {
    get record() { return RUNS; },
    replay: replayRun,
    resume: continueRun,
    state() { return runState && { ...runState, frames: undefined }; },
    /// Tick mode: the samples of recorded run i as the page read them (null: none), and
    /// seek(j): the run at sample j, as scrubbing the strip does.
    ticks(i) { return TICKS[i] ? TICKS[i].samples.map((s) => ({ ...s, q: s.q.slice() })) : null; },
    seek: seekTick,
    red() { return redParts.slice(); },
    colour(name) {
      const i = W.objects.findIndex((o) => o.name === name);
      return materialColour(i >= 0 ? objectMeshes(i) : linkMeshes(name));
    },
    /// The TCP (world pose, as tcp()) the page draws at configuration q.
    tcpAt(q) {
      const keep = config.slice();
      setConfig(q);
      const t = window.rscView.tcp();
      setConfig(keep);
      return t;
    },
    /// World frame of object i as drawn (holder = the object's frame).
    objectFrame(i) {
      scene.updateMatrixWorld(true);
      const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
      objects[i].matrixWorld.decompose(p, q, s);
      return { p: p.toArray(), q: q.toArray() };
    },
  },
  move: doMove,
  worst: doWorst,
};
