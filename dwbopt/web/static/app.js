// dwbopt's page: the layout in 3-D (three.js), its hardpoint table, its curves (uPlot) updated
// live on every edit, and a design problem solved on the server with its progress streamed.
// Everything is computed by the server with dwbopt's own model; the page only draws.
import * as THREE from "three";
import { OrbitControls } from "three/OrbitControls";

const params = new URLSearchParams(location.search);
const token = params.get("token") || "";
const $ = (id) => document.getElementById(id);

// The tab's own state: the file, its text, the edits (name -> [x, y, z]) and their history.
const state = {
  path: null, text: null, file: null, edits: {}, undo: [], redo: [],
  quantities: [], shown: [], startCurves: null, problemPath: null, job: null,
};
window.dwbopt = { latencies: [], serverMs: [], state };

async function api(path, body, method) {
  const init = { method: method || (body ? "POST" : "GET"), headers: { "X-Token": token } };
  if (body) { init.body = JSON.stringify(body); init.headers["Content-Type"] = "application/json"; }
  const r = await fetch(path, init);
  const type = r.headers.get("content-type") || "";
  if (!type.includes("json")) { if (!r.ok) throw new Error(`${r.status}`); return r; }
  const data = await r.json();
  if (!r.ok) throw new Error(data.error || `${r.status}`);
  return data;
}

function status(text, error) {
  const s = $("status");
  s.textContent = text;
  s.className = error ? "error" : "";
}

// ---------------------------------------------------------------- the 3-D view
const view = $("view");
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
view.appendChild(renderer.domElement);
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0xf4f6fa);
const camera = new THREE.PerspectiveCamera(35, 1, 10, 50000);
camera.up.set(0, 0, 1);                 // dwbopt's Z is up
camera.position.set(1500, -1900, 950);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 200);
scene3.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.5));
const light = new THREE.DirectionalLight(0xffffff, 1.5);
light.position.set(1000, -2000, 3000);
scene3.add(light);
let drawn = new THREE.Group();
scene3.add(drawn);
const pickable = [];

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
new ResizeObserver(resize).observe(view);
resize();
(function loop() { requestAnimationFrame(loop); controls.update(); renderer.render(scene3, camera); })();

const v3 = (p) => new THREE.Vector3(p[0], p[1], p[2]);

function rod(a, b, colour, radius) {
  const A = v3(a), B = v3(b), d = new THREE.Vector3().subVectors(B, A);
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, d.length(), 10),
    new THREE.MeshLambertMaterial({ color: colour }));
  mesh.position.copy(A).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.clone().normalize());
  return mesh;
}

function polyline(points, colour, dashed) {
  const g = new THREE.BufferGeometry().setFromPoints(points.map(v3));
  const m = dashed ? new THREE.LineDashedMaterial({ color: colour, dashSize: 25, gapSize: 15 })
    : new THREE.LineBasicMaterial({ color: colour });
  const line = new THREE.Line(g, m);
  if (dashed) line.computeLineDistances();
  return line;
}

function ghost(s) {
  // The layout compared, faint: its members only.
  const g = new THREE.Group();
  for (const c of s.corners) for (const m of c.members) {
    const line = polyline([c.points[m.a], c.points[m.b]], 0x888888);
    line.material.transparent = true;
    line.material.opacity = 0.6;
    g.add(line);
  }
  return g;
}

function drawScene(s) {
  scene3.remove(drawn);
  drawn = new THREE.Group();
  pickable.length = 0;
  if (state.compareScene) drawn.add(ghost(state.compareScene));
  for (const c of s.corners) {
    for (const m of c.members) drawn.add(rod(c.points[m.a], c.points[m.b], m.colour, 7));
    const ring = 73;
    for (let k = 0; k < c.wheel.length; k += ring) drawn.add(polyline(c.wheel.slice(k, k + ring), 0x777777));
    drawn.add(polyline(c.kingpin, 0x444444, true));
    for (const line of c.construction) drawn.add(polyline(line, 0xc0392b, true));
    if ($("side-ic").checked) for (const line of c.side_construction) drawn.add(polyline(line, 0x2e8b57, true));
    // Packaging: the envelopes in grey, the least clearance's nearest points in red.
    for (const line of c.envelopes || []) drawn.add(polyline(line, 0x999999));
    if (c.nearest) drawn.add(rod(c.nearest.points[0], c.nearest.points[1], 0xd62728, 3));
    for (const [name, p] of Object.entries(c.points)) {
      const body = c.body_points.includes(name);
      const ball = new THREE.Mesh(new THREE.SphereGeometry(body ? 13 : 10, 12, 8),
        new THREE.MeshLambertMaterial({ color: body ? 0x333333 : 0x1f4e99 }));
      ball.position.copy(v3(p));
      ball.userData = { name, side: c.side, body };
      if (body && c.side === state.file?.side) pickable.push(ball);
      drawn.add(ball);
    }
  }
  // The least clearance of this corner at this state, in words beside the sliders.
  const mine = s.corners.find((c) => c.side === state.file?.side) || s.corners[0];
  $("clearance").textContent = mine.nearest ? `least clearance ${mine.nearest.label}` : "";
  const ground = s.corners[0].ground_z;
  const grid = new THREE.GridHelper(3000, 30, 0xbbbbbb, 0xdddddd);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = ground;
  drawn.add(grid);
  scene3.add(drawn);
}

// Dragging a body point of the design corner along one axis.
const ray = new THREE.Raycaster();
let dragging = null;
function pointer(e) {
  const r = renderer.domElement.getBoundingClientRect();
  return new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
}
renderer.domElement.addEventListener("pointerdown", (e) => {
  ray.setFromCamera(pointer(e), camera);
  const hit = ray.intersectObjects(pickable)[0];
  if (!hit) return;
  const name = hit.object.userData.name;
  dragging = { name, start: pointer(e), from: current(name).slice() };
  controls.enabled = false;
  renderer.domElement.setPointerCapture(e.pointerId);
});
renderer.domElement.addEventListener("pointermove", (e) => {
  if (!dragging) return;
  const axis = "xyz".indexOf($("drag-axis").value);
  const dir = new THREE.Vector3(); dir.setComponent(axis, 1);
  const p0 = v3(dragging.from), a = p0.clone().project(camera), b = p0.clone().add(dir.multiplyScalar(100)).project(camera);
  const screen = new THREE.Vector2(b.x - a.x, b.y - a.y);
  const moved = pointer(e).sub(dragging.start);
  const mm = (100 * moved.dot(screen)) / Math.max(screen.lengthSq(), 1e-9);
  const xyz = dragging.from.slice();
  xyz[axis] = Math.round((dragging.from[axis] + mm) * 10) / 10;
  dragging.to = xyz;
  setPoint(dragging.name, xyz, true);
});
renderer.domElement.addEventListener("pointerup", () => {
  if (dragging && dragging.to) setPoint(dragging.name, dragging.to, false, dragging.from);
  dragging = null;
  controls.enabled = true;
});

// ---------------------------------------------------------------- hardpoints, undo
function current(name) { return state.edits[name] || state.file.hardpoints[name]; }

function fillTable() {
  const body = $("points").querySelector("tbody");
  body.innerHTML = "";
  for (const name of Object.keys(state.file.hardpoints)) {
    const tr = document.createElement("tr");
    tr.dataset.point = name;
    tr.innerHTML = `<td>${name}</td>` + [0, 1, 2].map((i) =>
      `<td><input data-axis="${i}" type="number" step="0.5"></td>`).join("");
    body.appendChild(tr);
    tr.querySelectorAll("input").forEach((inp) => inp.addEventListener("change", () => {
      const xyz = current(name).slice();
      const v = parseFloat(inp.value);
      if (!Number.isFinite(v)) { showTable(); return; }
      xyz[+inp.dataset.axis] = v;
      setPoint(name, xyz, false);
    }));
  }
  showTable();
}

function showTable() {
  for (const tr of $("points").querySelectorAll("tbody tr")) {
    const xyz = current(tr.dataset.point);
    tr.querySelectorAll("input").forEach((inp, i) => { inp.value = +xyz[i].toFixed(3); });
    tr.classList.toggle("moved", tr.dataset.point in state.edits);
  }
  $("undo").disabled = !state.undo.length;
  $("redo").disabled = !state.redo.length;
}

// live: while dragging, redraw without a history entry; from: the value before a drag.
function setPoint(name, xyz, live, from) {
  const was = current(name);
  if (!from && xyz.every((v, i) => v === was[i])) return;      // no change: no history entry
  if (!live) {
    state.undo.push({ name, before: from || current(name).slice() });
    state.redo = [];
  }
  state.edits[name] = xyz;
  showTable();
  update();
}

function step(from, to) {
  const e = from.pop();
  if (!e) return;
  to.push({ name: e.name, before: current(e.name).slice() });
  state.edits[e.name] = e.before;
  showTable();
  update();
}
$("undo").onclick = () => step(state.undo, state.redo);
$("redo").onclick = () => step(state.redo, state.undo);
$("reset").onclick = () => { state.edits = {}; state.undo = []; state.redo = []; showTable(); update(); };

// ---------------------------------------------------------------- curves
const RACKS = [0, 15, 30];
const STROKES = Array.from({ length: 61 }, (_, i) => -30 + i);
const COLOURS = ["#1f4e99", "#c0392b", "#2e8b57", "#8e44ad"];
const charts = {};
window.dwbopt.charts = charts;

function chart(holder, name, unit, cur, start, other) {
  const series = [{}];
  const data = [cur.strokes];
  cur.values[name].forEach((ys, r) => {
    series.push({ label: `rack ${cur.racks[r]}`, stroke: COLOURS[r % 4], width: 2 });
    data.push(ys);
  });
  if (start && start.values[name]) start.values[name].forEach((ys, r) => {
    series.push({ label: `file, rack ${start.racks[r]}`, stroke: COLOURS[r % 4], dash: [6, 4], width: 1 });
    data.push(ys);
  });
  if (other && other.values[name]) other.values[name].forEach((ys, r) => {
    series.push({ label: `compared, rack ${other.racks[r]}`, stroke: COLOURS[r % 4], dash: [2, 3], width: 1 });
    data.push(ys);
  });
  const opts = { title: `${name} [${unit}]`, width: 400, height: 170, series,
    scales: { x: { time: false } }, axes: [{ label: "wheel stroke [mm]" }, {}], legend: { show: false } };
  holder.innerHTML = "";
  return new uPlot(opts, data, holder);
}

function drawCurves(cur) {
  window.dwbopt.curves = Object.fromEntries(Object.entries(cur.values).map(([k, v]) => [k, v[0]]));
  for (const name of state.shown) {
    if (!(name in cur.values)) continue;
    let holder = document.querySelector(`#charts [data-q="${name}"]`);
    if (!holder) {
      holder = document.createElement("div");
      holder.dataset.q = name;
      $("charts").appendChild(holder);
    }
    const data = [cur.strokes, ...cur.values[name],
      ...((state.startCurves && state.startCurves.values[name]) || []),
      ...((state.compareCurves && state.compareCurves.values[name]) || [])];
    if (charts[name] && charts[name].series.length === data.length) charts[name].setData(data);
    else charts[name] = chart(holder, name, cur.units[name], cur, state.startCurves, state.compareCurves);
    holder.dataset.first = cur.values[name][0].find((v) => v !== null);
  }
}

function request(extra) {
  return { path: state.path, hardpoints: state.edits, ...extra };
}

let pending = null, again = false;
async function update() {
  window.dwbopt.busy = true;
  if (pending) { again = true; return; }       // one request in flight; the latest edit next
  const t0 = performance.now();
  const s = sliders();
  pending = Promise.all([
    api("/api/update", request({ strokes: STROKES, racks: RACKS, quantities: state.shown, ...s })),
    compareScene(s),
  ]).then(([both]) => {
    const cur = both.curves;
    drawCurves(cur);
    drawScene(both.scene);
    window.dwbopt.latencies.push(performance.now() - t0);
    window.dwbopt.serverMs.push(both.server_ms);
    (window.dwbopt.curvesMs = window.dwbopt.curvesMs || []).push(cur.server_ms);
    window.dwbopt.updates = (window.dwbopt.updates || 0) + 1;
    status(cur.failures.length ? `does not assemble: ${cur.failures[0]}` : `updated in ${Math.round(performance.now() - t0)} ms`,
      cur.failures.length > 0);
  }).catch((e) => status(e.message, true)).finally(() => {
    pending = null;
    if (again) { again = false; update(); } else window.dwbopt.busy = false;
  });
}

// ---------------------------------------------------------------- sliders
function sliders() {
  return { stroke: +$("stroke").value, rack: +$("rack").value, roll: +$("roll").value };
}
async function compareScene(s) {
  const other = $("compare").value;
  state.compareScene = other ? await api("/api/scene", { path: other, ...s }).catch(() => null) : null;
}
for (const id of ["stroke", "rack", "roll"]) {
  $(id).addEventListener("input", async () => {
    $(`${id}-v`).textContent = $(id).value;
    try {
      const [sc] = await Promise.all([api("/api/scene", request(sliders())), compareScene(sliders())]);
      drawScene(sc);
    } catch (e) { status(e.message, true); }
  });
}
$("side-ic").onchange = () => $("stroke").dispatchEvent(new Event("input"));
let playing = null;
$("play").onclick = () => {
  if (playing) { clearInterval(playing); playing = null; $("play").textContent = "Animate stroke"; return; }
  let t = 0;
  $("play").textContent = "Stop";
  playing = setInterval(async () => {
    t += 0.15;
    $("stroke").value = Math.round(40 * Math.sin(t));
    $("stroke").dispatchEvent(new Event("input"));
  }, 120);
};

// ---------------------------------------------------------------- files
async function openLayout(path) {
  state.path = path;
  state.edits = {}; state.undo = []; state.redo = [];
  const lay = await api("/api/layout", { path });
  state.file = lay;
  $("name").textContent = `${lay.name} (${lay.corner_type.replace("_", "-")}, ${lay.side} corner given)`;
  const q = $("quantity");
  q.innerHTML = "<option value=''>a quantity…</option>" + lay.quantities.map((x) =>
    `<option value="${x.name}" title="${x.description}">${x.name} [${x.unit}]</option>`).join("");
  state.shown = lay.default_curves.slice();
  $("charts").innerHTML = "";
  for (const k of Object.keys(charts)) delete charts[k];
  state.startCurves = await api("/api/curves", { path, strokes: STROKES, racks: RACKS,
    quantities: lay.quantities.map((x) => x.name).filter((n) => state.shown.includes(n)) });
  await loadCompare();
  fillTable();
  await update();
}
$("quantity").onchange = async () => {
  const name = $("quantity").value;
  if (!name || state.shown.includes(name)) return;
  state.shown.push(name);
  state.startCurves = await api("/api/curves", { path: state.path, strokes: STROKES, racks: RACKS, quantities: state.shown });
  await loadCompare();
  update();
};

// Another layout's curves beside these (dotted): the same quantities, strokes and racks.
async function loadCompare() {
  const other = $("compare").value;
  state.compareCurves = other ? await api("/api/curves", { path: other, strokes: STROKES, racks: RACKS,
    quantities: state.shown }) : null;
  for (const k of Object.keys(charts)) delete charts[k];
}
$("compare").onchange = async () => {
  try { await loadCompare(); update(); } catch (e) { status(e.message, true); }
};

async function openFile(path, kind) {
  try {
    if (kind === "problems") {
      const p = await api("/api/problem", { path });
      state.problemPath = path;
      $("problem-text").value = p.text;
      $("problem-name").textContent = path;
      $("problem-info").textContent = describe(p);
      fillForm(p.form);
      if (p.start_path) await openLayout(p.start_path);
    } else {
      await openLayout(path);
    }
  } catch (e) { status(e.message, true); }
}

// ---------------------------------------------------------------- the problem's form
const asText = (v) => (typeof v === "string" ? v : JSON.stringify(v));

function itemRow(holder, item) {
  const row = document.createElement("div");
  row.className = "item";
  for (const [key, value] of Object.entries(item)) {
    const label = document.createElement("label");
    label.textContent = `${key} `;
    const input = document.createElement("input");
    input.dataset.key = key;
    input.value = asText(value);
    label.appendChild(input);
    row.appendChild(label);
  }
  const drop = document.createElement("button");
  drop.textContent = "✕";
  drop.title = "remove";
  drop.onclick = () => row.remove();
  row.appendChild(drop);
  holder.appendChild(row);
}

function designRow(d) {
  const tr = document.createElement("tr");
  tr.innerHTML = `<td>${d.name}</td><td><input type="number" value="${d.lower}"></td>` +
    `<td><input type="number" value="${d.upper}"></td><td><button>✕</button></td>`;
  tr.dataset.name = d.name;
  tr.querySelector("button").onclick = () => tr.remove();
  $("form-design").querySelector("tbody").appendChild(tr);
}

function fillForm(form) {
  $("form-design").querySelector("tbody").innerHTML = "";
  form.design.forEach(designRow);
  for (const kind of ["targets", "constraints"]) {
    $(`form-${kind}`).innerHTML = "";
    form[kind].forEach((item) => itemRow($(`form-${kind}`), item));
  }
}

function readForm() {
  const design = [...$("form-design").querySelectorAll("tbody tr")].map((tr) => {
    const [lo, hi] = tr.querySelectorAll("input");
    return { name: tr.dataset.name, lower: parseFloat(lo.value), upper: parseFloat(hi.value) };
  });
  const items = (kind) => [...$(`form-${kind}`).querySelectorAll(".item")].map((row) =>
    Object.fromEntries([...row.querySelectorAll("input")].map((i) => [i.dataset.key, i.value])));
  return { design, targets: items("targets"), constraints: items("constraints") };
}

$("add-free").onclick = () => {
  const name = $("new-free").value.trim();
  const [point, axis] = name.split(".");
  const at = state.file && state.file.hardpoints[point];
  if (!at || !"xyz".includes(axis) || axis.length !== 1) { status(`'${name}' is not point.axis of this layout`, true); return; }
  const v = current(point)["xyz".indexOf(axis)];
  designRow({ name, lower: +(v - 10).toFixed(3), upper: +(v + 10).toFixed(3) });
};
$("add-target").onclick = () => itemRow($("form-targets"), { quantity: "toe_change", target: "0", weight: "1", stroke: "", rack: "" });
$("add-constraint").onclick = () => itemRow($("form-constraints"), { quantity: "caster_trail", min: "", max: "", stroke: "", rack: "" });
$("apply-form").onclick = async () => {
  try {
    const p = await api("/api/problem/form", { ...problemRequest(), ...readForm() });
    $("problem-text").value = p.text;
    $("problem-info").textContent = describe(p);
    fillForm(p.form);
    status("form applied to the YAML (not saved yet)");
  } catch (e) { $("problem-info").textContent = e.message; status(e.message, true); }
};

function describe(p) {
  return `${p.name}: ${p.free.length} free coordinates, ${p.points} grid points, ` +
    `${p.targets.length} targets, ${p.constraints.length} hard constraints (start ${p.start_path || "its corner: block"})\n` +
    p.free.map((f) => `  ${f.name} in [${f.lower}, ${f.upper}]`).join("\n") + "\n" +
    p.targets.map((t) => `  target ${t.quantity} at ${t.at}`).join("\n") + "\n" +
    p.constraints.map((c) => `  constraint ${c.quantity} at ${c.at}: ` +
      `${c.min === null ? "" : "≥ " + c.min}${c.min !== null && c.max !== null ? ", " : ""}${c.max === null ? "" : "≤ " + c.max}`).join("\n");
}

async function listFiles() {
  const f = await api("/api/files");
  const sel = $("file");
  sel.innerHTML = "";
  for (const kind of ["layouts", "problems"]) {
    const group = document.createElement("optgroup");
    group.label = kind;
    for (const path of f[kind]) {
      const o = document.createElement("option");
      o.value = path; o.textContent = path; o.dataset.kind = kind;
      group.appendChild(o);
    }
    sel.appendChild(group);
  }
  sel.onchange = () => openFile(sel.value, sel.selectedOptions[0].dataset.kind);
  $("compare").innerHTML = "<option value=''>(no other layout)</option>" +
    f.layouts.map((path) => `<option>${path}</option>`).join("");
  const wanted = params.get("open");
  const first = [...sel.options].find((o) => o.value === wanted) || sel.options[0];
  if (first) { sel.value = first.value; await openFile(first.value, first.dataset.kind); }
}

// ---------------------------------------------------------------- downloads
document.querySelectorAll("[data-export]").forEach((b) => b.addEventListener("click", async () => {
  try {
    const r = await api("/api/export", request({ format: b.dataset.export, frame: $("frame").value }));
    const blob = await r.blob();
    const a = document.createElement("a");
    a.href = URL.createObjectURL(blob);
    a.download = `${state.file.name}.${b.dataset.export}`;
    a.click();
  } catch (e) { status(e.message, true); }
}));

// ---------------------------------------------------------------- the problem and its solve
function problemRequest() { return { path: state.problemPath, text: $("problem-text").value }; }

$("check").onclick = async () => {
  try {
    const p = await api("/api/problem", problemRequest());
    $("problem-info").textContent = describe(p);
    fillForm(p.form);
    status("problem checked");
  }
  catch (e) { $("problem-info").textContent = e.message; status(e.message, true); }
};
$("save-problem").onclick = async () => {
  try { const r = await api("/api/save", problemRequest()); status(`saved ${r.saved}`); }
  catch (e) { status(e.message, true); }
};
async function run(kind, extra) {
  $("result").hidden = true;
  $("progress").textContent = "";
  try {
    const { job } = await api(`/api/run/${kind}`, { ...problemRequest(), ...extra });
    state.job = job;
    $("cancel").disabled = false;
    const events = new EventSource(`/api/jobs/${job}/events?token=${encodeURIComponent(token)}`);
    const log = (text) => { $("progress").textContent += text + "\n"; $("progress").scrollTop = 1e9; };
    events.addEventListener("log", (e) => log(JSON.parse(e.data)));
    events.addEventListener("progress", (e) => {
      const d = JSON.parse(e.data);
      log(`iteration ${d.iteration}: objective ${d.objective.toPrecision(6)}, violation ${d.violation.toExponential(2)}`);
    });
    events.addEventListener("error", (e) => { if (e.data) { log(`error: ${JSON.parse(e.data)}`); status(JSON.parse(e.data), true); } });
    events.addEventListener("cancelled", () => { log("cancelled"); status("cancelled"); });
    events.addEventListener("done", (e) => showResult(JSON.parse(e.data)));
    events.addEventListener("end", () => { events.close(); $("cancel").disabled = true; });
  } catch (e) { status(e.message, true); }
}
$("solve").onclick = () => run("solve", {});
$("explore").onclick = () => run("explore", { starts: Math.max(0, parseInt($("starts").value, 10) || 0) });
$("pareto").onclick = () => run("pareto", {});
$("cancel").onclick = () => { if (state.job) api(`/api/jobs/${state.job}`, null, "DELETE"); };

function showResult(r) {
  $("result").hidden = false;
  const holder = $("result-charts");
  holder.innerHTML = "";
  $("report-link").href = `/api/report/${state.job}/report.html?token=${encodeURIComponent(token)}`;
  $("optima").innerHTML = "";
  if (r.kind === "pareto") {
    $("result-message").textContent = `Pareto front: ${r.message}`;
    $("binding").innerHTML = r.points.filter((p) => p.kept).map((p) =>
      `<li>${r.between[1]} ${p.goal_b.toPrecision(4)}, ${r.between[0]} ${p.goal_a.toPrecision(4)}` +
      `${p.binding.length ? ": binding " + p.binding.join("; ") : ""}</li>`).join("");
    $("use-solution").hidden = true;
    const kept = r.points.filter((p) => p.kept).sort((a, b) => a.goal_b - b.goal_b);
    const d = document.createElement("div");
    holder.appendChild(d);
    new uPlot({ title: `front: ${r.between[0]} against ${r.between[1]}`, width: 420, height: 240,
      scales: { x: { time: false } }, axes: [{ label: r.between[1] }, { label: r.between[0] }],
      series: [{}, { label: "front", stroke: "#1f4e99", width: 2, points: { show: true, size: 7 } }],
      legend: { show: false } }, [kept.map((p) => p.goal_b), kept.map((p) => p.goal_a)], d);
    status(r.verified ? "front traced" : r.message, !r.verified);
    return;
  }
  if (r.kind === "explore") {
    $("optima").innerHTML = r.optima.map((o, k) => `<li>optimum ${k + 1}: objective ${o.objective.toPrecision(6)}, ` +
      `from ${o.starts} start(s)${o.verified ? ", verified" : ""}</li>`).join("");
  }
  $("use-solution").hidden = !r.solution_yaml;
  $("result-message").textContent = (r.kind === "explore" ? `explore: ${r.message}; the best ` : "") +
    (r.objective === undefined ? "no verified optimum" :
      `${r.verified ? "solved and verified" : "not verified"}${r.kind === "solve" ? ": " + r.message : ""}; ` +
      `objective ${r.objective.toPrecision(4)} in ${r.iterations} iterations (${r.solver_seconds.toFixed(3)} s)`) +
    (r.within_limits ? "; within every hard limit (Monte Carlo): " + Object.entries(r.within_limits).map(
      ([k, v]) => `${k} ${v === null ? "—" : (100 * v).toFixed(2) + " %"}`).join(", ") : "");
  $("binding").innerHTML = !r.binding ? "" : r.binding.length ? r.binding.map((b) => `<li><b>${b.label}</b>: ${b.detail}</li>`).join("")
    : "<li>nothing: the optimum lies inside every limit</li>";
  state.solutionYaml = r.solution_yaml;
  if (r.solution_curves) {
    for (const name of Object.keys(r.solution_curves.values)) {
      const d = document.createElement("div");
      holder.appendChild(d);
      chart(d, name, r.solution_curves.units[name], r.solution_curves, r.start_curves);
    }
  }
  if (r.kind === "explore") $("report-link").href = `/api/report/${state.job}/report.html?token=${encodeURIComponent(token)}`;
  status(r.verified ? "solved" : r.message, !r.verified);
}

$("use-solution").onclick = async () => {
  // The solution's hardpoints as edits of the start layout: undo goes back to the start.
  const moved = await api("/api/layout", { path: state.path, text: state.solutionYaml });
  for (const [name, xyz] of Object.entries(moved.hardpoints)) {
    const was = current(name);
    if (xyz.some((v, i) => Math.abs(v - was[i]) > 1e-9)) { state.undo.push({ name, before: was.slice() }); state.edits[name] = xyz; }
  }
  showTable();
  update();
};

listFiles().catch((e) => status(e.message, true));
