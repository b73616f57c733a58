// The page of report.html: a 3D viewer of the phases (three.js) and the cycle's plots (Plotly),
// from the data the C++ side embeds in <script id="rvmedial-data">. Bundled into one script
// by esbuild at build time (web/package.json); the page needs no network.
// With #selftest in the address the page tests itself and writes the result into
// <pre id="selftest"> (tests/report/test_report_page.cpp reads it from headless Chromium);
// with #figure=... it shows one view for a figure (rvmedial figures).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import Plotly from 'plotly.js-basic-dist-min';
import { decodePhase, colourOf, ramp, diverging } from './decode.js';

const errors = [];
window.addEventListener('error', (e) => errors.push(String(e.message || e)));
const consoleError = console.error.bind(console);
console.error = (...args) => {
  errors.push(args.map(String).join(' '));
  consoleError(...args);
};

const timings = { script_ms: performance.now() };
const data = JSON.parse(document.getElementById('rvmedial-data').textContent);
timings.parsed_ms = performance.now();
const phases = data.phases;
const meshes = data.meshes; // per phase: null where the phase failed or has no meshes
const shown = meshes.map((m, i) => (m ? i : -1)).filter((i) => i >= 0);

// ---- the 3D viewer ----
const canvas = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xffffff);
const camera = new THREE.PerspectiveCamera(35, 1, 0.1, 5000);
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
camera.add(sun);
sun.position.set(0.3, 0.6, 1);
scene.add(camera);
const controls = new OrbitControls(camera, canvas);
const [x0, y0, z0, x1, y1, z1] = data.bounds;
const centre = new THREE.Vector3((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
const size = Math.max(x1 - x0, y1 - y0, z1 - z0) || 1;

function setView(name) {
  // LPS: anterior is -y, superior +z. Front: looking from anterior; side: from the left (+x).
  const d = 2.1 * size;
  const dir = name === 'side' ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, -1, 0);
  camera.position.copy(centre).addScaledVector(dir, d);
  camera.up.set(0, 0, 1);
  controls.target.copy(centre);
  controls.update();
}
setView('front');

const state = {
  phase: shown.length ? shown[0] : -1,
  opacity: 0.35,
  colourBy: 'piece',
  surface: true,
  medial: true,
  scaffold: true,
};
const built = new Map(); // phase -> THREE.Group

function triangleMesh(part, colours, opacity) {
  // Flat colour per triangle: unindexed, three vertices per triangle.
  const { positions, triangles } = part;
  const n = triangles.length / 3;
  const pos = new Float32Array(9 * n);
  const col = new Float32Array(9 * n);
  for (let t = 0; t < n; ++t)
    for (let c = 0; c < 3; ++c) {
      const v = triangles[3 * t + c];
      for (let k = 0; k < 3; ++k) {
        pos[9 * t + 3 * c + k] = positions[3 * v + k];
        col[9 * t + 3 * c + k] = colours[3 * t + k];
      }
    }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.BufferAttribute(col, 3));
  g.computeVertexNormals();
  const m = new THREE.MeshLambertMaterial({
    vertexColors: true,
    side: THREE.DoubleSide,
    transparent: opacity < 1,
    opacity,
    depthWrite: opacity >= 1,
  });
  return new THREE.Mesh(g, m);
}

function idColours(ids) {
  const out = new Float32Array(3 * ids.length);
  for (let t = 0; t < ids.length; ++t) out.set(colourOf(ids[t]), 3 * t);
  return out;
}

function scalarColours(values, map, lo, hi) {
  const out = new Float32Array(3 * values.length);
  for (let t = 0; t < values.length; ++t) out.set(map((values[t] - lo) / (hi - lo || 1)), 3 * t);
  return out;
}

function medialColours(m) {
  if (state.colourBy === 'radius') return scalarColours(m.radius, ramp, data.ranges.radius[0], data.ranges.radius[1]);
  if (state.colourBy === 'curvature') {
    const k = data.ranges.curvature;
    return scalarColours(m.curvature, diverging, -k, k);
  }
  return idColours(m.piece);
}

const curveColours = { 1: [0.1, 0.1, 0.1], 2: [0.85, 0.1, 0.1], 5: [0.1, 0.35, 0.95] };

function buildPhase(i) {
  const d = decodePhase(meshes[i], data.bounds);
  const group = new THREE.Group();
  group.userData.decoded = d;
  const surface = triangleMesh(d.surface, idColours(d.surface.region), state.opacity);
  surface.name = 'surface';
  surface.renderOrder = 2;
  const medial = triangleMesh(d.medial, medialColours(d.medial), 1);
  medial.name = 'medial';
  const lines = new THREE.Group();
  lines.name = 'scaffold';
  if (d.curves.kind.length) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(d.curves.positions, 3));
    const col = new Float32Array(6 * d.curves.kind.length);
    for (let s = 0; s < d.curves.kind.length; ++s) {
      const c = curveColours[d.curves.kind[s]] || [0.4, 0.4, 0.4];
      col.set(c, 6 * s);
      col.set(c, 6 * s + 3);
    }
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    lines.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true })));
  }
  if (d.points.kind.length) {
    const ball = new THREE.SphereGeometry(0.012 * size, 12, 8);
    for (let p = 0; p < d.points.kind.length; ++p) {
      const colour = d.points.kind[p] === 4 ? 0xffaa00 : 0x00aa44;
      const s = new THREE.Mesh(ball, new THREE.MeshLambertMaterial({ color: colour }));
      s.position.set(d.points.positions[3 * p], d.points.positions[3 * p + 1], d.points.positions[3 * p + 2]);
      lines.add(s);
    }
  }
  group.add(medial, lines, surface);
  return group;
}

function applyState(group) {
  const surface = group.getObjectByName('surface');
  surface.visible = state.surface;
  surface.material.opacity = state.opacity;
  surface.material.transparent = state.opacity < 1;
  surface.material.depthWrite = state.opacity >= 1;
  group.getObjectByName('medial').visible = state.medial;
  group.getObjectByName('scaffold').visible = state.scaffold;
  const medial = group.getObjectByName('medial');
  if (medial.userData.colourBy !== state.colourBy) {
    medial.geometry.dispose();
    const replacement = triangleMesh(group.userData.decoded.medial, medialColours(group.userData.decoded.medial), 1);
    medial.geometry = replacement.geometry;
    medial.userData.colourBy = state.colourBy;
  }
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
}

function render() {
  resize();
  for (const [i, g] of built) g.visible = i === state.phase;
  if (state.phase >= 0) {
    if (!built.has(state.phase)) {
      const g = buildPhase(state.phase);
      g.getObjectByName('medial').userData.colourBy = state.colourBy;
      built.set(state.phase, g);
      scene.add(g);
    }
    applyState(built.get(state.phase));
  }
  renderer.render(scene, camera);
  updateLegend();
}
controls.addEventListener('change', render);
window.addEventListener('resize', render);

// ---- controls ----
const slider = document.getElementById('phase');
const label = document.getElementById('phase-label');
slider.max = String(Math.max(shown.length - 1, 0));
function showPhase(k) {
  state.phase = shown.length ? shown[Math.max(0, Math.min(k, shown.length - 1))] : -1;
  slider.value = String(shown.indexOf(state.phase));
  const p = phases[state.phase];
  label.textContent = p ? `phase ${p.phase}${p.time_ms != null ? ` (${Math.round(p.time_ms)} ms)` : ''}` : 'no phase';
  render();
  markPhase();
}
slider.addEventListener('input', () => showPhase(Number(slider.value)));
let timer = null;
document.getElementById('play').addEventListener('click', (e) => {
  if (timer) {
    clearInterval(timer);
    timer = null;
    e.target.textContent = 'play';
    return;
  }
  e.target.textContent = 'pause';
  timer = setInterval(() => showPhase((Number(slider.value) + 1) % Math.max(shown.length, 1)), 250);
});
document.getElementById('opacity').addEventListener('input', (e) => {
  state.opacity = Number(e.target.value);
  render();
});
document.getElementById('colour-by').addEventListener('change', (e) => {
  state.colourBy = e.target.value;
  render();
});
for (const what of ['surface', 'medial', 'scaffold'])
  document.getElementById(`show-${what}`).addEventListener('change', (e) => {
    state[what] = e.target.checked;
    render();
  });
for (const view of ['front', 'side'])
  document.getElementById(`view-${view}`).addEventListener('click', () => {
    setView(view);
    render();
  });

function updateLegend() {
  const legend = document.getElementById('legend');
  const g = built.get(state.phase);
  const ids = new Set();
  if (g) {
    for (const id of g.userData.decoded.surface.region) ids.add(id);
    if (state.colourBy === 'piece') for (const id of g.userData.decoded.medial.piece) ids.add(id);
  }
  const names = data.names || {};
  const rows = [...ids].filter((id) => id >= 0).sort((a, b) => a - b).map((id) => {
    const [r, gg, b] = colourOf(id).map((c) => Math.round(255 * c));
    const name = names[id] ? ` ${names[id]}` : '';
    return `<span class="swatch" style="background:rgb(${r},${gg},${b})"></span>id ${id}${name}`;
  });
  let scale = '';
  if (state.colourBy === 'radius') scale = `medial radius ${data.ranges.radius[0].toFixed(1)} (dark) to ${data.ranges.radius[1].toFixed(1)} mm (light)`;
  if (state.colourBy === 'curvature') scale = `Gaussian curvature -${data.ranges.curvature.toPrecision(2)} (blue) to +${data.ranges.curvature.toPrecision(2)} /mm² (red)`;
  legend.innerHTML = `<div>surface: tracked region; medial axis: ${state.colourBy === 'piece' ? 'tracked piece' : scale}; rims black, seams red, cuts blue, A1A3 green, A1^4 orange</div>` + rows.join(' ');
}

// ---- plots ----
const x = phases.map((p) => (p.time_ms != null ? p.time_ms : p.phase));
const xTitle = phases.some((p) => p.time_ms != null) ? 'time (ms)' : 'phase';
const layout = (title, yTitle) => ({
  title: { text: title, font: { size: 14 } },
  margin: { l: 55, r: 10, t: 35, b: 75 },
  xaxis: { title: { text: xTitle } },
  yaxis: { title: { text: yTitle } },
  showlegend: true,
  legend: { orientation: 'h', y: -0.3 },
});
const figureMode = /^#(figure=|volume)/.test(decodeURIComponent(window.location.hash));
const plotConfig = { displaylogo: false, responsive: true, displayModeBar: !figureMode };
const ok = phases.filter((p) => p.ok);
const rgb = (id) => `rgb(${colourOf(id).map((c) => Math.round(255 * c)).join(',')})`;

function volumePlot() {
  const traces = [{ x: ok.map((p) => x[p.phase]), y: ok.map((p) => p.volume_ml), name: 'RV volume', mode: 'lines+markers', line: { color: '#333' } }];
  const c = data.cycle;
  if (c && c.ed_phase != null) {
    traces.push({
      x: [x[c.ed_phase], x[c.es_phase]],
      y: [c.edv_ml, c.esv_ml],
      name: `ED / ES (EF ${(100 * c.ef).toFixed(1)} %)`,
      mode: 'markers+text',
      text: ['ED', 'ES'],
      textposition: 'top center',
      cliponaxis: false,
      marker: { size: 11, color: ['#d62728', '#1f77b4'] },
    });
  }
  const l = layout('Volume over the beat', 'volume (ml)');
  Plotly.newPlot('plot-volume', traces, l, plotConfig);
  if (document.body.classList.contains('volume-figure')) {
    // Headless Chromium sets the screenshot's viewport size after the page has loaded.
    const fit = () => Plotly.relayout('plot-volume', { width: window.innerWidth, height: window.innerHeight });
    fit();
    window.addEventListener('resize', fit);
  }
}

function regionPlot() {
  const pieces = (data.tracking && data.tracking.pieces) || [];
  const traces = pieces
    .filter((r) => r.region && r.region.length)
    .map((r) => ({
      x: r.region.map((q) => x[q.phase]),
      y: r.region.map((q) => q.volume_ml),
      name: `id ${r.id}${r.name ? ' ' + r.name : ''}`,
      mode: 'lines+markers',
      line: { color: rgb(r.id) },
    }));
  Plotly.newPlot('plot-regions', traces, layout('Regional volumes', 'volume (ml)'), plotConfig);
}

function lifetimePlot() {
  const pieces = (data.tracking && data.tracking.pieces) || [];
  const traces = pieces.map((r) => ({
    x: r.phases.map((p) => x[p]),
    y: r.phases.map(() => r.id),
    name: `id ${r.id}`,
    mode: 'lines+markers',
    line: { color: rgb(r.id), width: 6 },
    marker: { color: rgb(r.id), size: 6 },
  }));
  const events = (data.tracking && data.tracking.events) || [];
  if (events.length) {
    const ex = [], ey = [], et = [];
    for (const e of events)
      for (const id of [...e.from, ...e.to]) {
        ex.push(x[e.phase]);
        ey.push(id);
        et.push(`${e.kind} at phase ${e.phase}`);
      }
    traces.push({ x: ex, y: ey, text: et, name: 'events', mode: 'markers', marker: { symbol: 'x', size: 10, color: '#000' } });
  }
  const l = layout('Tracked parts over the phases', 'tracked id');
  l.showlegend = false;
  Plotly.newPlot('plot-lifetimes', traces, l, plotConfig);
}

function countPlot() {
  const keys = ['sheets', 'pieces', 'rim_curves', 'seam_curves', 'a1a3_points', 'a14_points'];
  const traces = keys.map((k) => ({ x: ok.map((p) => x[p.phase]), y: ok.map((p) => p.counts[k]), name: k, mode: 'lines+markers' }));
  Plotly.newPlot('plot-counts', traces, layout('Counts per phase', 'count'), plotConfig);
}

let marked = false;
function markPhase() {
  // A line at the shown phase in every plot.
  if (state.phase < 0 || figureMode) return;
  const shape = { type: 'line', xref: 'x', yref: 'paper', x0: x[state.phase], x1: x[state.phase], y0: 0, y1: 1, line: { color: '#999', dash: 'dot' } };
  for (const id of ['plot-volume', 'plot-regions', 'plot-lifetimes', 'plot-counts'])
    if (document.getElementById(id).data) Plotly.relayout(id, { shapes: [shape] });
  marked = true;
}

// ---- tables ----
function table(id, header, rows) {
  const esc = (s) => String(s).replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]);
  document.getElementById(id).innerHTML =
    `<tr>${header.map((h) => `<th>${esc(h)}</th>`).join('')}</tr>` +
    rows.map((r) => `<tr>${r.map((c) => `<td>${esc(c)}</td>`).join('')}</tr>`).join('');
}
function tables() {
  const f = (v, d = 3) => (v == null ? '' : typeof v === 'number' ? Number(v.toFixed(d)) : v);
  table('quality', ['phase', 'ok', 'volume ml', 'Euler characteristic', 'components', 'reconstruction error', 'sheets', 'pieces', 'seconds', 'error'],
    phases.map((p) => [p.phase, p.ok ? 'yes' : 'FAILED', f(p.volume_ml, 2), f(p.euler_characteristic), f(p.components), f(p.reconstruction_error, 4),
      p.counts ? p.counts.sheets : '', p.counts ? p.counts.pieces : '',
      p.timings_s ? f(Object.values(p.timings_s).reduce((a, b) => a + b, 0), 2) : '', p.error || '']));
  const c = data.cycle || {};
  document.getElementById('summary').textContent =
    `rvmedial ${data.version}; ${phases.length} phases, ${phases.length - ok.length} failed; ` +
    (c.ef != null ? `EDV ${c.edv_ml.toFixed(1)} ml (phase ${c.ed_phase}), ESV ${c.esv_ml.toFixed(1)} ml (phase ${c.es_phase}), SV ${c.sv_ml.toFixed(1)} ml, EF ${(100 * c.ef).toFixed(1)} %; ` : '') +
    `run took ${f(data.seconds, 1)} s on ${data.threads} thread(s)` +
    (data.persistence ? `; parts in every phase cover ${(100 * data.persistence.surface_share).toFixed(0)} % of the surface` : '');
  document.getElementById('parameters').textContent = JSON.stringify(data.parameters, null, 1);
}

function start() {
  volumePlot();
  regionPlot();
  lifetimePlot();
  countPlot();
  tables();
  timings.plotted_ms = performance.now();
  showPhase(0);
  timings.ready_ms = performance.now();  // the page is usable: plots drawn, first phase shown
}

// ---- self-test and figures ----
function pixels() {
  const gl = renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const px = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  return px;
}
function variance(px) {
  let s = 0, s2 = 0;
  const n = px.length / 4;
  for (let i = 0; i < px.length; i += 4) {
    const l = 0.299 * px[i] + 0.587 * px[i + 1] + 0.114 * px[i + 2];
    s += l;
    s2 += l * l;
  }
  return s2 / n - (s / n) ** 2;
}
function selftest() {
  const out = { errors };
  try {
    showPhase(0);
    const a = pixels();
    out.variance_first = variance(a);
    showPhase(shown.length - 1);
    const b = pixels();
    let changed = 0;
    for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) ++changed;
    out.changed_fraction = changed / (a.length / 4);
    out.variance_last = variance(b);
    // The medial axis coloured by radius instead of tracked piece changes the picture too.
    state.colourBy = 'radius';
    render();
    const c = pixels();
    let recoloured = 0;
    for (let i = 0; i < b.length; i += 4) if (b[i] !== c[i] || b[i + 1] !== c[i + 1] || b[i + 2] !== c[i + 2]) ++recoloured;
    out.recoloured_fraction = recoloured / (b.length / 4);
    state.colourBy = 'piece';
    render();
    out.phases_shown = shown.length;
    out.plots = {};
    for (const id of ['plot-volume', 'plot-regions', 'plot-lifetimes', 'plot-counts']) {
      const d = document.getElementById(id).data || [];
      out.plots[id] = { traces: d.length, points: d.map((t) => (t.x ? t.x.length : 0)) };
    }
    out.marked = marked;
  } catch (e) {
    errors.push(String(e && e.stack ? e.stack : e));
  }
  Object.assign(out, timings);
  out.load_ms = timings.ready_ms;
  document.getElementById('selftest').textContent = JSON.stringify(out);
}

function figure(spec) {
  // #figure=PHASE,VIEW[,medial]: the 3D view alone, filling the window.
  const [phase, view] = spec.split(',');
  state.opacity = 1;
  state.medial = false;
  state.scaffold = false;
  if (spec.includes('medial')) {
    state.opacity = 0.3;
    state.medial = true;
  }
  setView(view || 'front');
  const k = shown.indexOf(Number(phase));
  showPhase(k >= 0 ? k : 0);
}

const hash = decodeURIComponent(window.location.hash.slice(1));
if (hash === 'volume') document.body.classList.add('volume-figure');
if (hash.startsWith('figure=')) document.body.classList.add('figure');
start();
if (hash === 'selftest') selftest();
else if (hash.startsWith('figure=')) figure(hash.slice(7));
