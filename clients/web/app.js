// The hpr web client: the public API only, as any front end would use it. A flight and a
// sweep are read as they stream (fetch and the response body's reader, line by line), drawn as
// they come; GeoJSON and KML are the same requests in another `output.format`.
"use strict";

const $ = (id) => document.getElementById(id);
const SVG = "http://www.w3.org/2000/svg";

// The API's origin: `?api=` in the page's address, or the box, or the page's own origin.
const params = new URLSearchParams(location.search);
if (params.get("api")) $("api").value = params.get("api");
const api = (path) => ($("api").value.trim().replace(/\/$/, "") || "") + path;
const headers = () => {
  const h = { "content-type": "application/json" };
  const key = $("key").value.trim();
  if (key) h["authorization"] = "Bearer " + key;
  return h;
};

const DISPERSION = {
  "/motors/0/thrust_factor": { normal: { std: 0.02 }, scale: "relative" },
  "/rocket/aerodynamics/drag_factor": { normal: { std: 0.08, min: -0.24, max: 0.24 }, scale: "relative" },
  "launch.tilt_deg": { normal: { std: 1.0 } },
  "wind.factor": { uniform: { low: 0.8, high: 1.2 }, scale: "value" },
  "wind.turn_deg": { uniform: { low: -10, high: 10 }, scale: "value" },
};
const LIMITS = { waiver: { circle: { radius_m: 1500 } }, ceiling: { altitude_m: 4000, datum: "agl" } };
$("dispersion").value = JSON.stringify(DISPERSION, null, 1);
$("limits").value = JSON.stringify(LIMITS, null, 1);

// Reads an NDJSON response line by line as its chunks arrive, calling `onLine` with each
// parsed object; resolves when the body ends.
async function readLines(response, onLine) {
  const reader = response.body.getReader();
  const decoder = new TextDecoder();
  let buffered = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffered += decoder.decode(value, { stream: true });
    let nl;
    while ((nl = buffered.indexOf("\n")) >= 0) {
      const line = buffered.slice(0, nl);
      buffered = buffered.slice(nl + 1);
      if (line.trim()) onLine(JSON.parse(line));
    }
  }
  if (buffered.trim()) onLine(JSON.parse(buffered));
}

async function refuse(response) {
  const text = await response.text();
  try {
    const e = JSON.parse(text).error;
    return `${response.status} ${e.code}: ${e.path ? e.path + ": " : ""}${e.reason}`;
  } catch (_) {
    return `${response.status}: ${text.slice(0, 200)}`;
  }
}

function el(name, attrs, parent) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// Round ticks (1, 2 or 5 times a power of ten), Heckbert 1990, as the server's SVG.
function nice(x, round) {
  const e = Math.floor(Math.log10(x)), f = x / 10 ** e;
  const n = round ? (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) : (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10);
  return n * 10 ** e;
}
function axis(lo, hi, n) {
  if (!(hi - lo > 1e-9)) { lo -= 1; hi += 1; }
  const step = nice(nice(hi - lo, false) / (n - 1), true);
  return [Math.floor(lo / step) * step, Math.ceil(hi / step) * step, step];
}

// A plot frame: data ranges onto a pixel box, with a grid and labels.
function frame(svg, box, xr, yr, xlabel, ylabel) {
  const [l, t, w, h] = box;
  const px = (x) => l + ((x - xr[0]) / (xr[1] - xr[0])) * w;
  const py = (y) => t + ((yr[1] - y) / (yr[1] - yr[0])) * h;
  el("rect", { x: l, y: t, width: w, height: h, fill: "#fff", stroke: "#999" }, svg);
  for (let v = xr[0]; v <= xr[1] + 1e-9; v += xr[2]) {
    el("line", { x1: px(v), y1: t, x2: px(v), y2: t + h, stroke: "#eee" }, svg);
    el("text", { x: px(v), y: t + h + 14, "text-anchor": "middle", "font-size": 10 }, svg).textContent = +v.toFixed(6);
  }
  for (let v = yr[0]; v <= yr[1] + 1e-9; v += yr[2]) {
    el("line", { x1: l, y1: py(v), x2: l + w, y2: py(v), stroke: "#eee" }, svg);
    el("text", { x: l - 4, y: py(v) + 3, "text-anchor": "end", "font-size": 10 }, svg).textContent = +v.toFixed(6);
  }
  el("text", { x: l + w / 2, y: t + h + 30, "text-anchor": "middle", "font-size": 12 }, svg).textContent = xlabel;
  el("text", { transform: `translate(${l - 44} ${t + h / 2}) rotate(-90)`, "text-anchor": "middle", "font-size": 12 }, svg)
    .textContent = ylabel;
  return { px, py };
}

// ---- the flight: a live height plot ----
const flight = { points: [], events: [], pending: false };

function drawHeight() {
  flight.pending = false;
  const svg = $("height-plot");
  svg.replaceChildren();
  const pts = flight.points;
  const tmax = pts.length ? pts[pts.length - 1][0] : 1;
  const hmax = pts.reduce((m, p) => Math.max(m, p[1]), 1);
  const { px, py } = frame(svg, [60, 16, 560, 236], axis(0, tmax, 8), axis(0, hmax, 6), "time, s", "height above the pad, m");
  for (const [t, name] of flight.events) {
    el("line", { x1: px(t), y1: 16, x2: px(t), y2: 252, stroke: "#c44", "stroke-dasharray": "3 3", class: "event" }, svg);
    el("text", { x: px(t) + 2, y: 26, "font-size": 9, fill: "#a33" }, svg).textContent = name;
  }
  el("polyline", {
    id: "height-line", fill: "none", stroke: "#1f5fbf", "stroke-width": 1.6,
    points: pts.map((p) => `${px(p[0]).toFixed(1)},${py(p[1]).toFixed(1)}`).join(" "),
  }, svg);
}
const redrawHeight = () => { if (!flight.pending) { flight.pending = true; requestAnimationFrame(drawHeight); } };

async function fly() {
  let body;
  try {
    body = { flight: JSON.parse($("flight").value), output: { rows_every_s: Number($("rows").value) } };
  } catch (e) {
    $("flight-status").textContent = "the flight is not JSON: " + e.message;
    return;
  }
  flight.points = []; flight.events = [];
  $("summary").textContent = "";
  $("flight-status").textContent = "flying…";
  const r = await fetch(api("/flights"), { method: "POST", headers: headers(), body: JSON.stringify(body) });
  if (!r.ok) { $("flight-status").textContent = await refuse(r); return; }
  let rows = 0;
  await readLines(r, (line) => {
    if (line.type === "row") {
      rows++;
      flight.points.push([line.t_s, line.height_agl_m]);
      $("flight-status").textContent = `flying… ${rows} rows, t = ${line.t_s.toFixed(1)} s`;
      redrawHeight();
    } else if (line.type === "event") {
      flight.points.push([line.t_s, line.height_agl_m]);
      if (line.event !== "parachute_trigger") flight.events.push([line.t_s, line.event]);
    } else if (line.type === "summary") {
      $("summary").textContent = JSON.stringify(line, null, 1);
      $("flight-status").textContent = `done: ${rows} rows, apogee ${line.apogee_agl_m.toFixed(1)} m`;
    } else if (line.type === "error") {
      $("flight-status").textContent = "error: " + line.message;
    }
  });
  drawHeight();
}

// ---- the sweep: progress, the scatter and the ellipses ----
const sweep = { landings: [], ellipses: [], limits: [], pending: false };

function drawScatter() {
  sweep.pending = false;
  const svg = $("scatter");
  svg.replaceChildren();
  let [e0, e1, n0, n1] = [0, 0, 0, 0];
  const grow = (e, n) => { e0 = Math.min(e0, e); e1 = Math.max(e1, e); n0 = Math.min(n0, n); n1 = Math.max(n1, n); };
  sweep.landings.forEach((p) => grow(p[0], p[1]));
  sweep.ellipses.forEach((el_) => el_.east_north_m.forEach((p) => grow(p[0], p[1])));
  sweep.limits.forEach((ring) => ring.forEach((p) => grow(p[0], p[1])));
  const half = 0.55 * Math.max(e1 - e0, n1 - n0, 10);
  const [ce, cn] = [(e0 + e1) / 2, (n0 + n1) / 2];
  const xr = axis(ce - half, ce + half, 8);
  const yr = [cn - (xr[1] - xr[0]) / 2, cn + (xr[1] - xr[0]) / 2, xr[2]];
  yr[0] = Math.floor(yr[0] / xr[2]) * xr[2]; yr[1] = yr[0] + (xr[1] - xr[0]);
  const { px, py } = frame(svg, [60, 16, 560, 560], xr, yr, "east of the pad, m", "north of the pad, m");
  for (const ring of sweep.limits) {
    el("polygon", { class: "limit", fill: "none", stroke: "#2a8a3a", "stroke-width": 2,
      points: ring.map((p) => `${px(p[0]).toFixed(1)},${py(p[1]).toFixed(1)}`).join(" ") }, svg);
  }
  const dots = el("g", { id: "landings", fill: "#1f5fbf", "fill-opacity": 0.5 }, svg);
  for (const [e, n] of sweep.landings) el("circle", { cx: px(e).toFixed(1), cy: py(n).toFixed(1), r: 2.2 }, dots);
  const colours = ["#d08a00", "#c0392b", "#7b1fa2"];
  sweep.ellipses.forEach((e, k) => {
    el("polygon", { class: "ellipse", fill: "none", stroke: colours[k % 3], "stroke-width": 1.8,
      points: e.east_north_m.map((p) => `${px(p[0]).toFixed(1)},${py(p[1]).toFixed(1)}`).join(" ") }, svg);
  });
  el("path", { d: `M${px(0) - 7} ${py(0)}h14M${px(0)} ${py(0) - 7}v14`, stroke: "#111", "stroke-width": 2.5 }, svg);
}
const redrawScatter = () => { if (!sweep.pending) { sweep.pending = true; requestAnimationFrame(drawScatter); } };

function sweepRequest(format) {
  const req = {
    flight: JSON.parse($("flight").value),
    runs: Number($("runs").value),
    seed: Number($("seed").value),
    dispersion: JSON.parse($("dispersion").value || "{}"),
    output: { progress_every: Math.max(1, Math.floor(Number($("runs").value) / 50)), format },
  };
  if ($("limits").value.trim()) req.limits = JSON.parse($("limits").value);
  return req;
}

async function runSweep() {
  let body;
  try { body = sweepRequest("ndjson"); } catch (e) { $("sweep-status").textContent = "not JSON: " + e.message; return; }
  sweep.landings = []; sweep.ellipses = []; sweep.limits = [];
  $("aggregate").textContent = "";
  $("progress").value = 0;
  $("sweep-status").textContent = "running…";
  const r = await fetch(api("/sweeps"), { method: "POST", headers: headers(), body: JSON.stringify(body) });
  if (!r.ok) { $("sweep-status").textContent = await refuse(r); return; }
  const waiver = body.limits && body.limits.waiver && body.limits.waiver.circle;
  await readLines(r, (line) => {
    if (line.type === "run" && line.summary && line.summary.landing_east_m !== null) {
      sweep.landings.push([line.summary.landing_east_m, line.summary.landing_north_m]);
      redrawScatter();
    } else if (line.type === "progress") {
      $("progress").value = line.done / line.total;
      $("sweep-status").textContent = `${line.done} of ${line.total} runs, ${line.failed} failed`;
    } else if (line.type === "aggregate") {
      sweep.ellipses = line.landing.ellipses;
      if (waiver && !waiver.center_lon_lat_deg) {
        const ring = [];
        for (let k = 0; k <= 72; k++) {
          const a = (2 * Math.PI * k) / 72;
          ring.push([waiver.radius_m * Math.cos(a), waiver.radius_m * Math.sin(a)]);
        }
        sweep.limits.push(ring);
      }
      const l = line.limits;
      const pct = (f) => `${(100 * f.fraction).toFixed(1)} % (95 %: ${(100 * f.wilson_95[0]).toFixed(1)}–${(100 * f.wilson_95[1]).toFixed(1)} %)`;
      let verdict = `apogee ${line.apogee_agl_m.mean.toFixed(0)} ± ${line.apogee_agl_m.std.toFixed(0)} m; 99 % land within ${line.landing.pad_circle_99_m.toFixed(0)} m of the pad`;
      if (l && l.outside_waiver) verdict += `; outside the waiver: ${pct(l.outside_waiver)}`;
      if (l && l.above_ceiling) verdict += `; above the ceiling: ${pct(l.above_ceiling)}`;
      $("sweep-status").textContent = "done: " + verdict;
      $("aggregate").textContent = JSON.stringify({ landing: { ...line.landing, ellipses: undefined }, limits: line.limits }, null, 1);
      drawScatter();
    } else if (line.type === "error") {
      $("sweep-status").textContent = "error: " + line.message;
    }
  });
}

// The same sweep as a file: its bytes are the server's, handed to the browser as a download.
async function download(format, ext) {
  const r = await fetch(api("/sweeps"), { method: "POST", headers: headers(), body: JSON.stringify(sweepRequest(format)) });
  if (!r.ok) { $("sweep-status").textContent = await refuse(r); return; }
  const blob = await r.blob();
  const a = $("download");
  a.href = URL.createObjectURL(blob);
  a.download = `hpr-sweep.${ext}`;
  a.click();
}

async function loadExample() {
  const name = $("examples").value;
  const r = await fetch(api("/examples/" + encodeURIComponent(name)), { headers: headers() });
  $("flight").value = r.ok ? await r.text() : await refuse(r);
}

async function start() {
  const r = await fetch(api("/examples"), { headers: headers() });
  if (!r.ok) { $("flight-status").textContent = await refuse(r); return; }
  for (const e of await r.json()) {
    const o = document.createElement("option");
    o.value = e.name; o.textContent = `${e.name}: ${e.about}`;
    $("examples").appendChild(o);
  }
  await loadExample();
  drawHeight();
  drawScatter();
  document.body.dataset.ready = "yes";
}

$("load").onclick = loadExample;
$("fly").onclick = fly;
$("sweep").onclick = runSweep;
$("geojson").onclick = () => download("geojson", "geojson");
$("kml").onclick = () => download("kml", "kml");
start();
