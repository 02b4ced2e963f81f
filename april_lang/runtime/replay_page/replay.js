// The replay page: the run's data (REPLAY_DATA, written by april_lang/runtime/replay.py) shown
// with three.js. World frame: the robot's base, +Z up, metres in the scene; the trace is in mm.
"use strict";

const D = REPLAY_DATA;

function floats(text) {
  // base64 little-endian float32 -> Float32Array
  const bytes = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
  return new Float32Array(bytes.buffer);
}

const F = {
  t: floats(D.frames.t), q: floats(D.frames.q), pos: floats(D.frames.pos),
  force: floats(D.frames.force), ir: floats(D.frames.ir), motion: D.frames.motion, line: D.frames.line,
  file: D.frames.file,
};
const C = {};
for (const [name, text] of Object.entries(D.curves)) C[name] = floats(text);
const N = F.t.length;
const T0 = N ? F.t[0] : 0, T1 = N ? F.t[N - 1] : 0;
const IR_NAMES = ["RF", "LF", "RC", "LC", "RE", "LE"];
const IR_COLOURS = ["#d62728", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#17becf"];
const FORCE_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c"];

// ------------------------------------------------------------------ kinematics (standard DH)

function mat4(rowMajor16) {
  const m = new THREE.Matrix4();
  m.set(...rowMajor16);
  return m;
}

function dhStep(theta, d, a, alpha) {
  // T = Rz(theta) Tz(d) Tx(a) Rx(alpha)
  const ct = Math.cos(theta), st = Math.sin(theta), ca = Math.cos(alpha), sa = Math.sin(alpha);
  return mat4([ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1]);
}

function dhFrames(q) {
  // DH frames 0..6 in the world
  const frames = [new THREE.Matrix4()];
  D.scene.dh.forEach(([d, a, alpha], i) => {
    frames.push(frames[i].clone().multiply(dhStep(q[i], d, a, alpha)));
  });
  return frames;
}

function jointsAt(k) {
  return Array.from(F.q.subarray(6 * k, 6 * k + 6));
}

const TOOL_TIP = mat4(D.tool_tip);

function toolPosition(k) {
  // the held tool's tip, from the joint angles (mm, world)
  const frames = dhFrames(jointsAt(k));
  const p = new THREE.Vector3().setFromMatrixPosition(frames[6].clone().multiply(TOOL_TIP));
  return [p.x * 1000, p.y * 1000, p.z * 1000];
}

// ------------------------------------------------------------------ the 3-D view

const view = document.getElementById("view");
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  document.getElementById("nogl").style.display = "block";
}
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe4ea);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(1.5, -1.0, 3.0);
scene.add(sun);

function solid(shape) {
  let geometry;
  if (shape.kind === "box") geometry = new THREE.BoxGeometry(...shape.size);
  else if (shape.kind === "cylinder") {
    geometry = new THREE.CylinderGeometry(shape.size[0], shape.size[0], shape.size[1], 24);
    geometry.rotateX(Math.PI / 2); // three.js cylinders stand along y, the scene's along z
  } else geometry = new THREE.SphereGeometry(shape.size[0], 20, 14);
  const [r, g, b, a] = shape.rgba;
  const material = new THREE.MeshLambertMaterial({ color: new THREE.Color(r, g, b), transparent: a < 1, opacity: a });
  const mesh = new THREE.Mesh(geometry, material);
  mesh.matrixAutoUpdate = false;
  mesh.matrix.copy(mat4(shape.pose));
  mesh.name = shape.name;
  return mesh;
}

const links = []; // groups on DH frames 0..6, moved every frame
for (let k = 0; k <= 6; k++) {
  const g = new THREE.Group();
  g.matrixAutoUpdate = false;
  links.push(g);
  scene.add(g);
}
for (const shape of D.scene.shapes) {
  if (shape.name === "floor") continue; // the grid stands for it
  (shape.parent < 0 ? scene : links[shape.parent]).add(solid(shape));
}
const grid = new THREE.GridHelper(3, 30, 0x999999, 0xbbbbbb);
grid.rotateX(Math.PI / 2);
scene.add(grid);

// the force arrow: a shaft and a head along +Y (three.js's own up), turned onto the force
// drawn over everything (no depth test): pressing, it points into the surface it presses on
const arrowMaterial = new THREE.MeshLambertMaterial({ color: 0xd00000, depthTest: false, transparent: true, opacity: 0.9 });
const forceArrow = new THREE.Group();
const shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.0015, 0.0015, 1, 10), arrowMaterial);
shaft.position.y = 0.5;
const head = new THREE.Mesh(new THREE.ConeGeometry(0.005, 0.012, 14), arrowMaterial);
forceArrow.add(shaft, head);
shaft.renderOrder = head.renderOrder = 10;
scene.add(forceArrow);
const FORCE_SCALE = 0.005; // m per N

function pointArrow(from, vector) {
  const length = vector.length() * FORCE_SCALE;
  forceArrow.visible = length > 1e-4;
  if (!forceArrow.visible) return;
  forceArrow.position.copy(from);
  forceArrow.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), vector.clone().normalize());
  shaft.scale.set(1, Math.max(length - 0.012, 1e-4), 1);
  shaft.position.y = Math.max(length - 0.012, 1e-4) / 2;
  head.position.y = Math.max(length - 0.006, 0.006);
}

const beams = IR_NAMES.map((_, i) => {
  // a thin rod along +Y (turned onto the beam) and a dot where it ends
  const material = new THREE.MeshLambertMaterial({ color: IR_COLOURS[i], transparent: true });
  const rod = new THREE.Mesh(new THREE.CylinderGeometry(0.0008, 0.0008, 1, 8), material);
  const dot = new THREE.Mesh(new THREE.SphereGeometry(0.0022, 10, 8), material);
  scene.add(rod, dot);
  return { rod, dot, material };
});

function pointBeam(beam, from, direction, length, echo) {
  beam.rod.position.copy(from).addScaledVector(direction, length / 2);
  beam.rod.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), direction);
  beam.rod.scale.set(1, length, 1);
  beam.dot.position.copy(from).addScaledVector(direction, length);
  beam.dot.visible = echo;
  beam.material.opacity = echo ? 1 : 0.25;
}

const IR_FRAMES = D.scene.ir.map(mat4);
const IR_NO_ECHO_LENGTH = 0.03; // m: a beam that saw nothing is drawn this long, dashed in the table

// the path of the trace frame, for orientation
{
  const points = [];
  for (let k = 0; k < N; k++) points.push(F.pos[3 * k] / 1000, F.pos[3 * k + 1] / 1000, F.pos[3 * k + 2] / 1000);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.Float32BufferAttribute(points, 3));
  scene.add(new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: 0x1f5fbf })));
}

let controls = null;
function placeCamera() {
  // look at the middle of the path from the front-left, far enough to see the arm
  // (of the compliant motions when there are any: the approach from READY is not the point)
  const mid = new THREE.Vector3();
  const compliant = F.motion.some((m) => D.motions[m].name === "CompMove");
  let count = 0;
  for (let k = 0; k < N; k++) {
    if (compliant && D.motions[F.motion[k]].name !== "CompMove") continue;
    mid.add(new THREE.Vector3(F.pos[3 * k], F.pos[3 * k + 1], F.pos[3 * k + 2]));
    count++;
  }
  mid.multiplyScalar(count ? 1 / (1000 * count) : 0);
  const target = mid.clone();
  camera.position.copy(target).add(new THREE.Vector3(0.55, -0.6, 0.32));
  camera.lookAt(target);
  if (renderer) {
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(target);
    controls.update();
    controls.addEventListener("change", render);
  }
}

// ------------------------------------------------------------------ the curves

function curvePlot(canvasId, names, colours, unit) {
  const canvas = document.getElementById(canvasId);
  const t = C.t;
  function limits() {
    let lo = Infinity, hi = -Infinity;
    for (const n of names) {
      if (C[n]) for (const v of C[n]) if (!Number.isNaN(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    }
    for (const s of D.setpoints) if (names.includes(s.name)) { lo = Math.min(lo, s.value); hi = Math.max(hi, s.value); }
    if (!Number.isFinite(lo)) return [0, 1];
    const pad = Math.max(0.08 * (hi - lo), 0.5);
    return [lo - pad, hi + pad];
  }
  const [lo, hi] = limits();
  let base = null; // the drawn curves, kept while the cursor moves
  function size() {
    canvas.width = canvas.clientWidth * devicePixelRatio;
    canvas.height = canvas.clientHeight * devicePixelRatio;
    base = null;
  }
  const px = (time) => ((time - T0) / Math.max(T1 - T0, 1e-9)) * (canvas.width - 40) + 36;
  const py = (v) => canvas.height - 14 - ((v - lo) / (hi - lo)) * (canvas.height - 20);
  function drawBase(g) {
    g.clearRect(0, 0, canvas.width, canvas.height);
    g.font = `${10 * devicePixelRatio}px sans-serif`;
    g.fillStyle = "#666";
    g.fillText(`${hi.toFixed(1)} ${unit}`, 2, 12 * devicePixelRatio);
    g.fillText(`${lo.toFixed(1)}`, 2, canvas.height - 16);
    g.fillText(`${T0.toFixed(1)} s`, 36, canvas.height - 2);
    g.fillText(`${T1.toFixed(1)} s`, canvas.width - 50, canvas.height - 2);
    for (const m of D.motions) {
      g.fillStyle = m.name === "CompMove" ? "rgba(31,119,180,0.08)" : "rgba(120,120,120,0.08)";
      g.fillRect(px(m.t0), 0, Math.max(px(m.t1) - px(m.t0), 1), canvas.height - 14);
    }
    g.lineWidth = devicePixelRatio;
    for (const s of D.setpoints) {
      const i = names.indexOf(s.name);
      if (i < 0) continue;
      g.strokeStyle = colours[i];
      g.setLineDash([6, 4]);
      g.beginPath(); g.moveTo(px(s.t0), py(s.value)); g.lineTo(px(s.t1), py(s.value)); g.stroke();
    }
    g.setLineDash([]);
    names.forEach((n, i) => {
      for (const key of [n]) {
        const v = C[key];
        if (!v) continue;
        g.strokeStyle = colours[i];
        g.beginPath();
        // one min-max pair per pixel column: every row counts, whatever the run's length
        let column = -1, vmin = 0, vmax = 0, open = false;
        const flush = () => {
          if (column < 0) return;
          if (!open) { g.moveTo(column, py(vmin)); open = true; } else g.lineTo(column, py(vmin));
          g.lineTo(column, py(vmax));
        };
        for (let k = 0; k < t.length; k++) {
          if (Number.isNaN(v[k])) { flush(); column = -1; open = false; continue; }
          const x = Math.round(px(t[k]));
          if (x !== column) { flush(); column = x; vmin = vmax = v[k]; } else { vmin = Math.min(vmin, v[k]); vmax = Math.max(vmax, v[k]); }
        }
        flush();
        g.stroke();
      }
    });
    g.setLineDash([]);
    for (const s of D.stops) { g.strokeStyle = "red"; g.beginPath(); g.moveTo(px(s.t), 0); g.lineTo(px(s.t), canvas.height); g.stroke(); }
  }
  function draw(now) {
    if (canvas.width === 0 || canvas.height === 0) return; // hidden
    const g = canvas.getContext("2d");
    if (!base) { drawBase(g); base = g.getImageData(0, 0, canvas.width, canvas.height); }
    else g.putImageData(base, 0, 0);
    g.strokeStyle = "#000";
    g.lineWidth = devicePixelRatio;
    g.beginPath(); g.moveTo(px(now), 0); g.lineTo(px(now), canvas.height); g.stroke();
  }
  canvas.addEventListener("click", (e) => {
    const x = e.offsetX * devicePixelRatio;
    seek(T0 + ((x - 36) / (canvas.width - 40)) * (T1 - T0));
  });
  return { draw, size };
}

const forcePlot = curvePlot("forceplot", ["fx", "fy", "fz"], FORCE_COLOURS, "N");
const irPlot = curvePlot("irplot", IR_NAMES.map((s) => "d_" + s), IR_COLOURS, "mm");

// ------------------------------------------------------------------ the side panel

const sourceBox = document.getElementById("source");
const irTable = document.getElementById("irtable");
irTable.innerHTML = IR_NAMES.map((n, i) =>
  `<tr><td><span class="key" style="background:${IR_COLOURS[i]}"></span>${n}</td><td id="ir${i}"></td></tr>`).join("");

function sourceName(file) {
  // file 0 is the program; k a user module, D.modules[k - 1] (the trace's line cell FILE:LINE)
  return file ? D.modules[file - 1].name : "";
}

function showSource(line, file) {
  const source = file ? D.modules[file - 1].source : D.source;
  if (!source.length) { sourceBox.textContent = line ? `line ${line}` : ""; return; }
  const from = Math.max(1, line - 2), to = Math.min(source.length, line + 2);
  const html = [];
  for (let n = from; n <= to; n++) {
    const text = (source[n - 1] || "").replace(/&/g, "&amp;").replace(/</g, "&lt;");
    html.push(`<div class="${n === line ? "now" : ""}">${String(n).padStart(4)}  ${text}</div>`);
  }
  sourceBox.innerHTML = html.join("");
}

// ------------------------------------------------------------------ the replayed instant

let frame = 0, now = T0, playing = false, speed = 1, lastTick = null;

function frameAt(time) {
  // the last display frame at or before `time` (binary search)
  let lo = 0, hi = N - 1;
  if (N === 0 || time <= F.t[0]) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (F.t[mid] <= time) lo = mid; else hi = mid - 1;
  }
  return lo;
}

function state() {
  // what the page shows now, for tests and for the curious (console: replay.state())
  const k = frame;
  const tip = new THREE.Vector3().setFromMatrixPosition(links[6].matrix.clone().multiply(TOOL_TIP));
  return {
    t: N ? F.t[k] : 0, frame: k, frames: N, rows: D.rows,
    tool: [tip.x * 1000, tip.y * 1000, tip.z * 1000],
    trace: N ? [F.pos[3 * k], F.pos[3 * k + 1], F.pos[3 * k + 2]] : null,
    motion: N ? D.motions[F.motion[k]].name : "", line: N ? F.line[k] : 0, file: N ? sourceName(F.file[k]) : "",
    force: N ? Array.from(F.force.subarray(3 * k, 3 * k + 3)) : null,
    ir: N ? Array.from(F.ir.subarray(6 * k, 6 * k + 6)) : null,
    webgl: renderer !== null, playing,
  };
}

function update() {
  const k = frame;
  if (!N) return;
  const frames = dhFrames(jointsAt(k));
  frames.forEach((m, i) => links[i].matrix.copy(m));
  scene.updateMatrixWorld(true);
  const tip = new THREE.Vector3(F.pos[3 * k], F.pos[3 * k + 1], F.pos[3 * k + 2]).multiplyScalar(0.001);
  const f = new THREE.Vector3(F.force[3 * k], F.force[3 * k + 1], F.force[3 * k + 2]);
  pointArrow(tip, f);
  IR_FRAMES.forEach((m, i) => {
    const world = frames[6].clone().multiply(m);
    const from = new THREE.Vector3().setFromMatrixPosition(world);
    const along = new THREE.Vector3(world.elements[8], world.elements[9], world.elements[10]).normalize();
    const d = F.ir[6 * k + i];
    pointBeam(beams[i], from, along, Number.isNaN(d) ? IR_NO_ECHO_LENGTH : d / 1000, !Number.isNaN(d));
    const cell = document.getElementById(`ir${i}`);
    if (cell) cell.textContent = Number.isNaN(d) ? "no echo / not sampled" : d.toFixed(1);
  });
  const row = Math.min(C.t.length - 1, lowerBound(C.t, F.t[k]));
  document.getElementById("forcetext").innerHTML = ["fx", "fy", "fz"].map((n, i) =>
    `<span class="key" style="background:${FORCE_COLOURS[i]}"></span>${n} ${C[n] ? C[n][row].toFixed(2) : "–"}`).join(" &nbsp; ");
  const where = F.file[k] ? `${sourceName(F.file[k])} line` : "source line";
  document.getElementById("motion").textContent = `${D.motions[F.motion[k]].name} (${where} ${F.line[k]})`;
  showSource(F.line[k], F.file[k]);
  document.getElementById("clock").textContent = `t = ${F.t[k].toFixed(3)} s of ${T1.toFixed(2)} s`;
  document.getElementById("scrub").value = Math.round(((F.t[k] - T0) / Math.max(T1 - T0, 1e-9)) * 1000);
  forcePlot.draw(F.t[k]);
  irPlot.draw(F.t[k]);
  render();
}

function lowerBound(array, value) {
  let lo = 0, hi = array.length;
  while (lo < hi) { const mid = (lo + hi) >> 1; if (array[mid] < value) lo = mid + 1; else hi = mid; }
  return lo;
}

function render() {
  if (renderer) renderer.render(scene, camera);
}

function seek(time) {
  now = Math.min(Math.max(time, T0), T1);
  frame = frameAt(now);
  update();
  return state();
}

function tick(stamp) {
  if (!playing) { lastTick = null; return; }
  if (lastTick !== null) now += ((stamp - lastTick) / 1000) * speed;
  lastTick = stamp;
  if (now >= T1) { now = T1; setPlaying(false); }
  frame = frameAt(now);
  update();
  if (playing) requestAnimationFrame(tick);
}

function setPlaying(on) {
  playing = on;
  document.getElementById("play").textContent = on ? "❚❚ pause" : "▶ play";
  if (on) { if (now >= T1) now = T0; requestAnimationFrame(tick); }
}

document.getElementById("play").addEventListener("click", () => setPlaying(!playing));
document.getElementById("speed").addEventListener("change", (e) => { speed = parseFloat(e.target.value); });
document.getElementById("scrub").addEventListener("input", (e) => {
  seek(T0 + (parseFloat(e.target.value) / 1000) * (T1 - T0));
});

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  if (renderer) { renderer.setSize(w, h); renderer.setPixelRatio(devicePixelRatio); }
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  forcePlot.size();
  irPlot.size();
  update();
}

if (renderer) view.appendChild(renderer.domElement);
placeCamera();
window.addEventListener("resize", resize);
document.getElementById("motions").innerHTML = "<h3>motions</h3>" + D.motions.map((m) =>
  `<div>${m.t0.toFixed(2)}–${m.t1.toFixed(2)} s &nbsp; ${m.name}</div>`).join("") +
  D.stops.map((s) => `<div style="color:#c00">${s.t.toFixed(2)} s &nbsp; ${s.message}</div>`).join("");
if (!IR_NAMES.some((n) => C["d_" + n])) {
  // a force-only run: no IR curves to show, one line says so
  document.getElementById("irplot").style.display = "none";
  irTable.innerHTML = "<tr><td>not sampled in this run (no proximity motion)</td></tr>";
}
if (N === 0) {
  // a program that moved nothing: the cell alone, and a line that says so
  links.forEach((g) => { g.visible = false; });
  document.getElementById("motion").textContent = "no motion ran: nothing to replay";
}
resize();
{
  const start = /t=([0-9.]+)/.exec(location.hash); // replay.html#t=12.5 opens at t = 12.5 s
  if (start) seek(parseFloat(start[1]));
}
window.replay = { seek, state, toolPosition, play: () => setPlaying(true), pause: () => setPlaying(false), ready: true };
