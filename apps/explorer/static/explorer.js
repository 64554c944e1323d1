// lyapkit explorer: the page's logic. Every number comes from the JSON API of `lyapkit serve`
// (/api/COMMAND?option=value&set=KEY=VALUE, the CLI's --json objects); nothing is computed here
// but pixel coordinates.
"use strict";

const $ = (id) => document.getElementById(id);
const BUILTIN = "gfl";
const view = { sd: null, result: null, path: null, click: null };
const history = new Map();  // settings without M -> Map(M -> {c, coverage, ecct})
let generation = 0;         // answers of an older generation are dropped
let versusPlot = null;

// The method selector's choices: the API command and its fixed options. Zubov's V^(M) is built
// in double arithmetic (the CLI's --double), the fast pipeline a slider move needs.
const METHODS = {
  zubov: { command: "zubov", options: { double: "" } },
  "ablm-ray": { command: "ablm", options: { approx: "ray" } },
  "ablm-trapezoid": { command: "ablm", options: { approx: "trapezoid" } },
  atrm: { command: "atrm", options: {} },
};
function method() { return METHODS[$("method").value]; }
function isZubov() { return method().command === "zubov"; }

// ---- requests ---------------------------------------------------------------------------

class ApiError extends Error {}

async function api(command, query) {
  const started = performance.now();
  const res = await fetch(`/api/${command}?${query}`);
  const type = res.headers.get("Content-Type") || "";
  const body = type.startsWith("application/json") ? await res.json() : await res.text();
  if (!res.ok) throw new ApiError(body && body.error ? body.error : `HTTP ${res.status}`);
  return { body, ms: performance.now() - started, cache: res.headers.get("X-Lyapkit-Cache") };
}

function isBuiltin() { return $("model").value === BUILTIN; }

// The model and the system parameters: `model=NAME`, or `set=Xc=...` for the built-in model.
function systemQuery() {
  const q = new URLSearchParams();
  if (!isBuiltin()) q.append("model", $("model").value);
  else for (const key of ["Xc", "Ki", "Kp", "Ic"]) q.append("set", `${key}=${$(key).value.trim()}`);
  return q;
}

function phiText() { return `1,${$("q1").value},${$("q2").value}`; }

// The options of the chosen method, without the degree.
function methodQuery() {
  const q = systemQuery();
  for (const [name, value] of Object.entries(method().options)) q.set(name, value);
  if (isZubov()) q.set("phi", phiText());
  if (isBuiltin()) q.set("rf", $("Rf").value.trim());
  return q;
}

function resultQuery(degree) {
  const q = methodQuery();
  if (isZubov()) q.set("degree", String(degree));
  return q;
}

// ---- numbers ----------------------------------------------------------------------------

function fixed(x, digits) { return x === null || x === undefined ? "–" : x.toFixed(digits); }

function showNumber(id, value, text) {
  const cell = $(id);
  cell.textContent = text;
  cell.dataset.value = value === null || value === undefined ? "" : String(value);
}

function showError(message) {
  $("error").textContent = message;
  $("error").hidden = false;
  $("status").textContent = "error";
  $("status").dataset.state = "error";
}

function clearError() { $("error").hidden = true; $("error").textContent = ""; }

function showResult(r, times) {
  const command = method().command, zubov = command === "zubov";
  const level = command === "atrm" ? r.level : r.c;
  showNumber("n-c", level, fixed(level, 6));
  $("n-verified").textContent =
      zubov ? (r.certified ? "certified (interval proof)"
                           : `not certified: ${r.certificate_message}; sampled c = ` +
                             `${fixed(r.sampled.c, 6)}, not proved`)
      : command === "ablm" ? `closest UEP's potential (δ_u = ${r.closest_uep.toFixed(4)} rad), ` +
                             "not checked"
      : (r.certified ? "certified" : "not certified");
  $("warning").textContent = r.warning || "";
  $("warning").hidden = !r.warning;
  showNumber("n-area", r.area, command === "ablm" ? "– (not computed for ABLM)" : fixed(r.area, 3));
  const coverage = zubov ? r.coverage : (view.sd && r.area ? r.area / view.sd.area : null);
  showNumber("n-coverage", coverage, coverage !== null ? `${(100 * coverage).toFixed(1)} %`
                                     : r.coverage_note || "–");
  showNumber("n-ecct", r.ecct, fixed(r.ecct, 5));
  showNumber("n-cct", r.cct, fixed(r.cct, 5));
  showNumber("n-error", r.error, r.error === null || r.error === undefined
                                     ? "–" : `${(100 * r.error).toFixed(3)} %`);
  $("n-conservative").textContent = r.conservative ? "yes" : "no (not conservative)";
  $("n-times").textContent = times.join("; ");
  $("numbers").dataset.degree = zubov ? String(r.degree) : "";
}

function showDomain(sd) {
  const text = (x) => (x === null || x === undefined ? "none" : x.toFixed(3));
  $("n-omega-cr").textContent = sd.boundary
      ? `${text(sd.omega_cr)} / ${text(sd.omega_cr_practical)}`
      : "– (a model file: its domain is a simulated sample)";
}

// The plane's box: the TRM box of the built-in model, centre ± half widths of a model file's
// sample, or a default before the first answer.
function box() {
  const b = view.sd && view.sd.box;
  if (b && b.delta) return b;
  if (b && b.center)
    return { delta: [b.center[0] - b.half_widths[0], b.center[0] + b.half_widths[0]],
             omega: [b.center[1] - b.half_widths[1], b.center[1] + b.half_widths[1]] };
  return { delta: [-Math.PI, 2 * Math.PI], omega: [-40, 40] };
}

function timing(name, answer) {
  const seconds = answer.body.seconds;
  return `${name} ${seconds === undefined ? "" : seconds.toFixed(3) + " s, "}` +
         `${answer.cache === "hit" ? "cached" : "computed"}, ${answer.ms.toFixed(0)} ms round trip`;
}

// ---- the (δ, ω) plane -------------------------------------------------------------------

function frame() {
  const canvas = $("plane");
  const { delta, omega } = box();
  const pad = { left: 55, right: 15, top: 15, bottom: 40 };
  const w = canvas.width - pad.left - pad.right, h = canvas.height - pad.top - pad.bottom;
  const [x0, x1] = delta, [y0, y1] = omega;
  return {
    canvas, pad, w, h, x0, x1, y0, y1,
    px: (d) => pad.left + ((d - x0) / (x1 - x0)) * w,
    py: (o) => pad.top + ((y1 - o) / (y1 - y0)) * h,
    data: (u, v) => [x0 + ((u - pad.left) / w) * (x1 - x0), y1 - ((v - pad.top) / h) * (y1 - y0)],
  };
}

function polyline(g, f, points, color, width, dash) {
  if (!points || points.length < 2) return;
  g.strokeStyle = color;
  g.lineWidth = width;
  g.setLineDash(dash || []);
  g.beginPath();
  points.forEach(([d, o], k) => (k ? g.lineTo(f.px(d), f.py(o)) : g.moveTo(f.px(d), f.py(o))));
  g.stroke();
  g.setLineDash([]);
}

function axes(g, f) {
  g.strokeStyle = "#999";
  g.fillStyle = "#333";
  g.lineWidth = 1;
  g.strokeRect(f.pad.left, f.pad.top, f.w, f.h);
  g.font = "12px system-ui";
  for (let k = 0; k <= 6; ++k) {
    const d = f.x0 + ((f.x1 - f.x0) * k) / 6, o = f.y0 + ((f.y1 - f.y0) * k) / 6;
    g.fillText(d.toFixed(1), f.px(d) - 12, f.pad.top + f.h + 16);
    g.fillText(o.toFixed(0), 8, f.py(o) + 4);
  }
  g.fillText("δ (rad)", f.pad.left + f.w / 2, f.pad.top + f.h + 34);
  g.fillText("ω (rad/s)", f.pad.left + 4, f.pad.top + 14);
}

function draw() {
  const f = frame();
  const g = f.canvas.getContext("2d");
  g.clearRect(0, 0, f.canvas.width, f.canvas.height);
  axes(g, f);
  g.save();
  g.beginPath();
  g.rect(f.pad.left, f.pad.top, f.w, f.h);
  g.clip();
  const sd = view.sd;
  if (sd && sd.boundary) {
    for (const curve of sd.boundary) polyline(g, f, curve, "#333", 1.5);
    g.fillStyle = "rgba(221, 0, 0, 0.35)";  // LOS states of the scanned ω lines, band-wide
    for (const w of sd.los_witnesses || [])
      if (w) g.fillRect(f.px(w.delta - w.width / 2), f.py(w.omega) - 1.5,
                        Math.max(3, f.px(w.delta + w.width / 2) - f.px(w.delta - w.width / 2)), 3);
    for (const [omega, dash] of [[sd.omega_cr, [8, 4]], [sd.omega_cr_practical, [2, 3]]])
      if (omega !== null) polyline(g, f, [[f.x0, omega], [f.x1, omega]], "#07a", 1.2, dash);
  }
  if (view.result && view.result.region) polyline(g, f, view.result.region, "#0a0", 2);
  if (view.path) polyline(g, f, view.path, "#a0a", 1.2);
  if (view.click) {
    g.fillStyle = "#a0a";
    g.beginPath();
    g.arc(f.px(view.click[0]), f.py(view.click[1]), 4, 0, 2 * Math.PI);
    g.fill();
  }
  g.restore();
}

// ---- the small plot of c, coverage and eCCT against M -----------------------------------

function settingsKey() { const q = methodQuery(); q.delete("degree"); return q.toString(); }

function remember(r) {
  if (!isZubov() || r.c === null) return;
  if (!history.has(settingsKey())) history.set(settingsKey(), new Map());
  history.get(settingsKey()).set(r.degree, { c: r.c, coverage: r.coverage, ecct: r.ecct });
}

function drawVersusM() {
  const points = [...(history.get(settingsKey()) || new Map()).entries()].sort((a, b) => a[0] - b[0]);
  const data = [points.map((p) => p[0]), points.map((p) => p[1].c),
                points.map((p) => p[1].coverage), points.map((p) => p[1].ecct)];
  if (versusPlot) versusPlot.destroy();
  versusPlot = new uPlot({
    width: 640, height: 220, title: "against M (current settings)",
    scales: { x: { time: false }, v: {}, s: {} },
    axes: [{ label: "M" }, { scale: "v", label: "c, coverage" },
           { scale: "s", side: 1, label: "eCCT (s)", grid: { show: false } }],
    series: [{ label: "M" }, { label: "c", scale: "v", stroke: "#0a0", points: { show: true } },
             { label: "coverage", scale: "v", stroke: "#e80", points: { show: true } },
             { label: "eCCT (s)", scale: "s", stroke: "#07a", points: { show: true } }],
  }, data, $("versus-m"));
}

// ---- refresh ----------------------------------------------------------------------------

async function refresh(withDomain) {
  const mine = ++generation;
  $("status").textContent = "computing…";
  $("status").dataset.state = "busy";
  try {
    const times = [];
    if (withDomain || !view.sd) {
      const sd = await api("sd", systemQuery());
      if (mine !== generation) return;
      view.sd = sd.body;
      showDomain(sd.body);
      times.push(timing("sd", sd));
    }
    const command = method().command;
    const answer = await api(command, resultQuery($("degree").value));
    if (mine !== generation) return;
    view.result = answer.body;
    view.path = null;
    view.click = null;
    $("decision").textContent = "Click the plane to simulate from a state.";
    times.push(timing(command, answer));
    clearError();
    showResult(answer.body, times);
    remember(answer.body);
    drawVersusM();
    draw();
    if (pending) return;  // a newer setting is asked next: not idle yet
    $("status").textContent = "ready";
    $("status").dataset.state = "idle";
  } catch (e) {
    if (mine !== generation) return;
    showError(e instanceof ApiError ? e.message : `request failed: ${e.message}`);
  }
}

// One refresh at a time, without a debounce: a move starts its request at once, moves during it
// are gathered, and only the newest setting is asked next (the server computes one at a time,
// so intermediate settings would only queue ahead of it).
let pending = null, running = false;
async function schedule(withDomain) {
  pending = { withDomain: withDomain || (pending !== null && pending.withDomain) };
  $("status").dataset.state = "busy";
  if (running) return;
  running = true;
  while (pending) {
    const next = pending;
    pending = null;
    await refresh(next.withDomain);
  }
  running = false;
}

async function simulateFrom(delta, omega) {
  if (!isBuiltin()) return showError("simulate: the click simulation runs on the built-in model");
  const q = systemQuery();
  q.set("from", `${delta.toFixed(4)},${omega.toFixed(3)}`);
  q.set("degree", $("degree").value);
  q.set("phi", phiText());
  view.click = [delta, omega];
  $("decision").textContent = "simulating…";
  $("decision").dataset.state = "busy";
  try {
    const r = (await api("simulate", q)).body;
    view.path = r.trajectory;
    const fate = r.synchronized ? "settles on the original SEP"
               : r.settled ? `settles on SEP ${r.settled_sep_k} (a ${r.settled_sep_k > 0 ? "+" : ""}` +
                             `${r.settled_sep_k}·2π slip)`
               : "loses synchronism";
    $("decision").textContent =
        `(${delta.toFixed(3)} rad, ${omega.toFixed(2)} rad/s): is_inside ` +
        `${r.inside ? "accepts" : "rejects"} the state (Zubov V^(${r.zubov_degree}) = ` +
        `${r.v.toPrecision(4)} ${r.inside ? "≤" : ">"} c = ${r.level.toFixed(4)}` +
        `${r.inside ? "" : ": a reset would fire"}); the trajectory ${fate}.`;
    $("decision").dataset.inside = r.inside ? "yes" : "no";
    $("decision").dataset.state = "idle";
    clearError();
    draw();
  } catch (e) {
    $("decision").dataset.state = "error";
    showError(e instanceof ApiError ? e.message : `request failed: ${e.message}`);
  }
}

async function downloadHeader() {
  const q = methodQuery();
  q.set("method", method().command);
  if (isZubov()) q.set("degree", $("degree").value);
  q.set("lang", $("lang").value);
  q.set("name", "lyapkit_v");
  try {
    const res = await fetch(`/api/codegen?${q}`);
    if (!res.ok) throw new ApiError((await res.json()).error);
    const link = document.createElement("a");
    link.href = URL.createObjectURL(new Blob([await res.text()], { type: "text/plain" }));
    link.download = "lyapkit_v.h";
    document.body.appendChild(link);
    link.click();
    link.remove();
    clearError();
  } catch (e) {
    showError(e instanceof ApiError ? e.message : `request failed: ${e.message}`);
  }
}

async function sweepM() {
  const q = methodQuery();
  q.set("degrees", "4:20:2");
  $("status").textContent = "computing M = 4…20…";
  try {
    const rows = (await api("zubov", q)).body.rows;
    for (const row of rows) remember(row);
    drawVersusM();
    $("status").textContent = "ready";
  } catch (e) {
    showError(e instanceof ApiError ? e.message : `request failed: ${e.message}`);
  }
}

// ---- wiring -----------------------------------------------------------------------------

// The buttons a method has: codegen writes Zubov and ATRM evaluators only, the sweep is Zubov's.
function methodChanged() {
  const ablm = method().command === "ablm";
  $("download").disabled = ablm;
  $("download").title = ablm ? "codegen writes Zubov and ATRM evaluators, not ABLM's" : "";
  $("sweep").disabled = !isZubov();
}

async function start() {
  try {
    const models = (await api("models", new URLSearchParams())).body.models;
    for (const m of models.filter((m) => m.states === 2)) {
      const option = document.createElement("option");
      option.value = m.name;
      option.textContent = `${m.name} — ${m.description}`;
      $("model").appendChild(option);
    }
  } catch (e) {
    showError(e.message);
  }
  for (const id of ["degree", "q1", "q2"])
    $(id).addEventListener("input", () => {
      $(`${id}-value`).textContent = $(id).value;
      schedule(false);
    });
  for (const id of ["Xc", "Ki", "Kp", "Ic"]) $(id).addEventListener("change", () => schedule(true));
  $("Rf").addEventListener("change", () => schedule(false));
  $("method").addEventListener("change", () => {
    methodChanged();
    schedule(false);
  });
  $("model").addEventListener("change", () => {
    $("params").disabled = !isBuiltin();
    $("method").value = "zubov";
    $("method").disabled = !isBuiltin();
    methodChanged();
    view.sd = null;
    schedule(true);
  });
  $("plane").addEventListener("click", (event) => {
    const canvas = $("plane"), rect = canvas.getBoundingClientRect();
    const u = ((event.clientX - rect.left) * canvas.width) / rect.width;
    const v = ((event.clientY - rect.top) * canvas.height) / rect.height;
    const [delta, omega] = frame().data(u, v);
    simulateFrom(delta, omega);
  });
  $("download").addEventListener("click", downloadHeader);
  $("sweep").addEventListener("click", sweepM);
  draw();
  schedule(true);
}

start();
