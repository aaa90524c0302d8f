// The book's page "Try it in the browser" (try.md): the paper's 2 s start-up run by the FMU's
// WebAssembly component in the reader's browser, drawn beside the previous run. Everything it
// loads is served with the book: this module, host.js, the component transpiled by jco
// (component/, written by build_fmu) and the table's variables (component/variables.json).
import { load, run } from "./host.js";

const STOP = 2.0;
const STEP = 1e-4; // the main job's communication step: the same run as out/startup.csv
const WINDOW = 0.2; // the steady window of the figures (build_fmu/analysis.rs, model-notes 5)
const FIELDS = ["m_load", "omega0", "eps", "cy"];
const PARAMETERS = ["m1", "m2", "m3", "cy", "k_load", "m_load"]; // those of the resonance

const page = document.getElementById("vibtable-try");
const say = (text) => (page.querySelector("#try-status").textContent = text);
const runs = []; // [previous, latest]

/** The first-harmonic amplitude of x over (t, x) at omega: least squares on 1, tau, cos, sin
 * (the linear term takes the pendulum's slow drift), as build_fmu/analysis.rs fits it. */
export function firstHarmonicAmplitude(t, x, omega) {
  const n = new Array(16).fill(0);
  const r = [0, 0, 0, 0];
  for (let i = 0; i < t.length; i++) {
    const tau = t[i] - t[0];
    const b = [1, tau, Math.cos(omega * tau), Math.sin(omega * tau)];
    for (let j = 0; j < 4; j++) {
      r[j] += b[j] * x[i];
      for (let k = 0; k < 4; k++) n[4 * j + k] += b[j] * b[k];
    }
  }
  // Gaussian elimination with partial pivoting on the 4 x 4 normal equations.
  for (let c = 0; c < 4; c++) {
    let p = c;
    for (let i = c + 1; i < 4; i++) if (Math.abs(n[4 * i + c]) > Math.abs(n[4 * p + c])) p = i;
    for (let k = 0; k < 4; k++) [n[4 * c + k], n[4 * p + k]] = [n[4 * p + k], n[4 * c + k]];
    [r[c], r[p]] = [r[p], r[c]];
    for (let i = c + 1; i < 4; i++) {
      const f = n[4 * i + c] / n[4 * c + c];
      for (let k = c; k < 4; k++) n[4 * i + k] -= f * n[4 * c + k];
      r[i] -= f * r[c];
    }
  }
  const coef = [0, 0, 0, 0];
  for (let i = 3; i >= 0; i--) {
    let s = r[i];
    for (let k = i + 1; k < 4; k++) s -= n[4 * i + k] * coef[k];
    coef[i] = s / n[4 * i + i];
  }
  return Math.hypot(coef[2], coef[3]);
}

/** The run's figures: shaft speed at the end, the steady amplitude of y1 (last 0.2 s, at the
 * mean shaft speed there), and when the shaft passes the table's vertical resonance on its
 * isolators, sqrt(2 cy / (m1 + k_load m_load + m2 + m3)) (model-notes 3). */
export function figures(result, p) {
  const { t, y1, speed } = result;
  const from = t.findIndex((ti) => ti >= t[t.length - 1] - WINDOW - 1e-12);
  let integral = 0;
  for (let i = from + 1; i < t.length; i++) integral += 0.5 * (speed[i] + speed[i - 1]) * (t[i] - t[i - 1]);
  const mean = integral / (t[t.length - 1] - t[from]);
  const amplitude = firstHarmonicAmplitude(t.slice(from), y1.slice(from), mean);
  const resonance = Math.sqrt((2 * p.cy) / (p.m1 + p.k_load * p.m_load + p.m2 + p.m3));
  const k = speed.findIndex((w) => w >= resonance);
  return { endSpeed: speed[speed.length - 1], amplitude, resonance, passed: k < 0 ? NaN : t[k] };
}

/** The fields' values, or the message that stops the run. */
function readFields() {
  const values = {};
  for (const name of FIELDS) {
    const text = page.querySelector(`#try-${name}`).value.trim();
    if (text === "") return { error: `${name}: enter a number` };
    const value = Number(text);
    if (!Number.isFinite(value)) return { error: `${name}: "${text}" is not a number` };
    values[name] = value;
  }
  return { values };
}

function plot(canvas, series, label, unit) {
  const ctx = canvas.getContext("2d");
  const { width, height } = canvas;
  const pad = 48;
  ctx.clearRect(0, 0, width, height);
  const all = series.flatMap((s) => s.y);
  const lo = Math.min(...all);
  const hi = Math.max(...all);
  const span = hi - lo || 1;
  const X = (t) => pad + ((width - pad - 8) * t) / STOP;
  const Y = (y) => height - pad / 2 - ((height - pad) * (y - lo)) / span;
  ctx.strokeStyle = "#888";
  ctx.strokeRect(pad, pad / 2, width - pad - 8, height - pad);
  ctx.fillStyle = "#444";
  ctx.font = "12px sans-serif";
  ctx.fillText(`${label} [${unit}]`, pad + 4, pad / 2 + 14);
  ctx.fillText(hi.toPrecision(3), 2, pad / 2 + 10);
  ctx.fillText(lo.toPrecision(3), 2, height - pad / 2);
  ctx.fillText("0", pad, height - 4);
  ctx.fillText(`${STOP} s`, width - 36, height - 4);
  for (const s of series) {
    ctx.strokeStyle = s.color;
    ctx.beginPath();
    const stride = Math.max(1, Math.floor(s.t.length / (2 * width)));
    for (let i = 0; i < s.t.length; i += stride) {
      if (i === 0) ctx.moveTo(X(s.t[i]), Y(s.y[i]));
      else ctx.lineTo(X(s.t[i]), Y(s.y[i]));
    }
    ctx.stroke();
  }
}

function show() {
  const colors = ["#bbb", "#c0392b"];
  const shown = runs.map((r, i) => ({ r, color: colors[colors.length - runs.length + i] }));
  plot(page.querySelector("#try-y1"), shown.map(({ r, color }) => ({ t: r.t, y: r.y1.map((v) => v * 1e3), color })), "y1", "mm");
  plot(page.querySelector("#try-speed"), shown.map(({ r, color }) => ({ t: r.t, y: r.speed, color })), "shaft speed", "rad/s");
  const rows = page.querySelector("#try-figures tbody");
  rows.innerHTML = "";
  const cell = (text) => Object.assign(document.createElement("td"), { textContent: text });
  for (const [i, { r }] of shown.entries()) {
    const f = r.figures;
    const tr = document.createElement("tr");
    tr.dataset.run = i === shown.length - 1 ? "latest" : "previous";
    const inputs = FIELDS.map((n) => `${n} = ${r.inputs[n]}`).join(", ");
    for (const text of [i === shown.length - 1 ? "this run" : "previous run", inputs, f.endSpeed.toFixed(2),
      (f.amplitude * 1e3).toFixed(4), Number.isNaN(f.passed) ? "not passed" : `${f.passed.toFixed(4)} s (${f.resonance.toFixed(2)} rad/s)`]) {
      tr.appendChild(cell(text));
    }
    rows.appendChild(tr);
  }
  // The latest figures in full precision, for a reader who compares them with a native run.
  const f = runs[runs.length - 1].figures;
  page.dataset.figures = JSON.stringify(f);
}

async function start() {
  const base = new URL("./component/", import.meta.url);
  const variables = await (await fetch(new URL("variables.json", base))).json();
  const vr = (name) => variables.variables[name].vr;
  for (const name of FIELDS) {
    page.querySelector(`#try-${name}`).value = variables.variables[name].start;
  }
  const { instantiate } = await import(new URL("vibtable.js", base).href);
  let logged = [];
  const component = await load(
    instantiate,
    async (name) => WebAssembly.compile(await (await fetch(new URL(name, base))).arrayBuffer()),
    (_name, status, _category, message) => logged.push(`${status}: ${message}`),
  );
  const button = page.querySelector("#try-run");

  const once = () => {
    const { values, error } = readFields();
    if (error) {
      say(error);
      page.dataset.state = "refused";
      return;
    }
    logged = [];
    const started = performance.now();
    let result;
    try {
      result = run(component, variables.token, {
        startValues: FIELDS.map((n) => [vr(n), values[n]]),
        stop: STOP,
        step: STEP,
        record: [vr("y1"), vr("phi2_dot")],
        atEnd: PARAMETERS.map(vr),
      });
    } catch (e) {
      // The FMU refused (a value outside its range, say): its own reason, and no run.
      say(`not run: ${logged.length ? logged.join("; ") : e.message}`);
      page.dataset.state = "refused";
      return;
    }
    // The parameters as the FMU holds them, for the resonance.
    const params = Object.fromEntries(PARAMETERS.map((name, i) => [name, result.end[i]]));
    const r = { t: result.t, y1: result.values.map((v) => v[0]), speed: result.values.map((v) => v[1]), inputs: values };
    r.figures = figures(r, params);
    runs.push(r);
    if (runs.length > 2) runs.shift();
    show();
    say(`ran 2 s in ${((performance.now() - started) / 1000).toFixed(2)} s in this browser`);
    page.dataset.state = "done";
    page.dataset.runs = String((Number(page.dataset.runs) || 0) + 1);
  };

  button.addEventListener("click", () => {
    say("running...");
    button.disabled = true;
    // Let the page paint "running..." before the run holds the main thread.
    setTimeout(() => {
      try {
        once();
      } finally {
        button.disabled = false;
      }
    }, 20);
  });
  button.disabled = false;
  button.click(); // the defaults' run, when the page opens
}

start().catch((e) => {
  say(`the component did not load: ${e.message}`);
  page.dataset.state = "failed";
});
