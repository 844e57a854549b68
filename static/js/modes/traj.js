// Lab mode "Trajectory": the inverse problem over a motion (lecture (8.1) along θ(t)). A cubic or
// quintic move between two poses, or a sine per joint around the sliders' pose, is sampled on the
// server (POST /api/robots/{id}/trajectory, app/dynamics/trajectory.py); this mode draws θ(t), the
// total τ_i(t) of one joint against its effort limit, the parts of τ_i(t), and a table of the peak
// torques of every joint against the motor limits. Gravity and friction follow the panel's switches.
//
// URL keys (js/url.js MODE_KEYS.traj): move (quintic | cubic | sine), from, to (a pose name or
// "sliders"), dur (T, s), n (samples), tj (the joint shown, 1 … n); for a sine amp, freq, ph (one
// number per joint, comma-separated: A in rad or m, f in Hz, φ in rad).
//
// The parts: traj/strings.js (UI strings), traj/plots.js (the plots), traj/table.js (the peaks).
// Test hooks: window.__robodynTraj = {runs, status, request, last (the newest answer)}; on the panel
// data-traj-status (ready | running | done | error); [data-traj="<control>"] on the controls;
// [data-traj-error] the server's message; [data-traj-warnings] the joints whose motion leaves their
// range; see traj/plots.js and traj/table.js for theirs.

import { t, apply as applyI18n, translateDetail } from "../i18n.js";
import { loadNotation } from "../notation.js";
import { api as http } from "../api.js";
import { fmt, parseNumber } from "../format.js";
import { registerStrings } from "./shared/strings.js";
import { el, tr, ensureModesCss } from "./shared/dom.js";
import { STRINGS } from "./traj/strings.js";
import { TrajPlots } from "./traj/plots.js";
import { peakTable } from "./traj/table.js";

const stringsReady = registerStrings(STRINGS);
const CSS_HREF = "/static/css/traj.css";
const KINDS = ["quintic", "cubic", "sine"];
const SLIDERS = "sliders";
const DEBOUNCE_MS = 250;

let mode = null;

export async function activate(api, panel) {
  ensureModesCss();
  if (!document.querySelector(`link[href="${CSS_HREF}"]`)) document.head.append(el("link", { rel: "stylesheet", href: CSS_HREF }));
  const [notation] = await Promise.all([loadNotation(), stringsReady]);
  deactivate();
  mode = new TrajMode(api, panel, notation);
  mode.start();
}

export function deactivate() {
  if (!mode) return;
  mode.destroy();
  mode = null;
}

function positiveNumber(text) {
  const v = parseNumber(String(text ?? ""));
  return Number.isFinite(v) ? v : NaN;
}

class TrajMode {
  constructor(api, panel, notation) {
    this.api = api;
    this.panel = panel;
    this.robot = api.robot;
    this.n = this.robot.dof;
    this.N = notation;
    this.unsub = [];
    this.timer = null;
    this.abort = null;
    this.hook = { runs: 0, status: "ready", request: null, last: null };
    window.__robodynTraj = this.hook;
    const poses = Object.keys(this.robot.poses || {});
    const key = (name, fallback, allowed) => {
      const v = api.urlKey(name);
      return v != null && (!allowed || allowed.includes(v)) ? v : fallback;
    };
    const choices = [SLIDERS, ...poses];
    const other = poses.find((p) => !sameQ(this.robot.poses[p], api.state.q)) || poses[0] || SLIDERS;
    const T = positiveNumber(key("dur", "1"));
    const n = Number.parseInt(key("n", "201"), 10);
    const tj = Number.parseInt(key("tj", "1"), 10);
    this.s = {
      kind: key("move", "quintic", KINDS),
      from: key("from", SLIDERS, choices),
      to: key("to", other, choices),
      duration: T > 0 ? T : 1,
      samples: n >= 2 && n <= 2000 ? n : 201,
      joint: tj >= 1 && tj <= this.n ? tj - 1 : 0,
      amplitude: this.list("amp", new Array(this.n).fill(0.3)),
      frequency: this.list("freq", Array.from({ length: this.n }, (_, i) => 0.5 + 0.25 * i)), // curves apart
      phase: this.list("ph", new Array(this.n).fill(0)),
    };
    this.plots = new TrajPlots(this.robot, notation);
    this.plots.joint = this.s.joint;
  }

  /** A URL key of n finite numbers (comma-separated), else `fallback`. */
  list(name, fallback) {
    const text = this.api.urlKey(name);
    const v = text == null ? [] : text.split(",").map(Number);
    return v.length === this.n && v.every(Number.isFinite) ? v : fallback;
  }

  start() {
    this.panel.classList.add("mode-traj-panel");
    this.panel.replaceChildren(this.build());
    this.plots.mount();
    this.syncKind();
    this.unsub.push(this.api.onStateChange(() => this.schedule()));
    this.onLang = () => {
      applyI18n(this.panel);
      this.fillPoses();
      this.plots.relabel();
      if (this.hook.last) this.showPeaks(this.hook.last);
      this.setStatus(this.hook.status);
    };
    window.addEventListener("robodyn:lang", this.onLang);
    this.run();
  }

  destroy() {
    clearTimeout(this.timer);
    this.abort?.abort();
    for (const u of this.unsub) u();
    this.unsub = [];
    window.removeEventListener("robodyn:lang", this.onLang);
    this.plots.destroy();
    this.panel.classList.remove("mode-traj-panel");
    this.panel.replaceChildren();
    if (window.__robodynTraj === this.hook) delete window.__robodynTraj;
  }

  field(labelKey, control) {
    return el("label", { class: "sim-field" }, tr("span", labelKey, t, { class: "sim-field-label" }), control);
  }

  build() {
    const onChange = () => this.readControls();
    this.kindSel = el("select", { dataset: { traj: "kind" }, onchange: onChange }, ...KINDS.map((k) => tr("option", `traj.kind.${k}`, t, { value: k })));
    this.kindSel.value = this.s.kind;
    this.fromSel = el("select", { dataset: { traj: "from" }, onchange: onChange });
    this.toSel = el("select", { dataset: { traj: "to" }, onchange: onChange });
    this.fillPoses();
    this.durIn = el("input", { type: "text", inputmode: "decimal", size: "5", value: fmt(this.s.duration, 2), dataset: { traj: "duration" }, onchange: onChange });
    this.nIn = el("input", { type: "number", min: "2", max: "2000", step: "1", value: String(this.s.samples), dataset: { traj: "samples" }, onchange: onChange });
    this.jointSel = el("select", { dataset: { traj: "joint" }, onchange: () => this.setJoint(Number(this.jointSel.value) - 1) }, ...this.robot.joints.map((_, i) => el("option", { value: String(i + 1), text: String(i + 1) })));
    this.jointSel.value = String(this.s.joint + 1);
    this.runBtn = tr("button", "traj.run", t, { type: "button", class: "btn primary small-btn", dataset: { traj: "run" }, onclick: () => this.run() });
    this.fromField = this.field("traj.from", this.fromSel);
    this.toField = this.field("traj.to", this.toSel);
    this.sineBox = this.buildSine();
    this.statusEl = el("span", { class: "traj-status sim-status" });
    this.errorEl = el("div", { class: "error-line", role: "alert", dataset: { trajError: "" }, hidden: true });
    this.warnEl = el("div", { class: "hint traj-warnings", dataset: { trajWarnings: "" }, hidden: true });
    this.peaksBox = el("div", { class: "traj-peaks-box" });
    const plotBox = el("div", { class: "traj-plots" }, ...this.plots.nodes());
    return el(
      "div",
      { class: "traj-root", style: "display:contents" },
      el("div", { class: "mode-head" }, tr("h2", "traj.title", t), tr("p", "traj.intro", t, { class: "hint" })),
      el(
        "div",
        { class: "sim-bar" },
        this.field("traj.kind", this.kindSel),
        this.fromField,
        this.toField,
        this.field("traj.duration", this.durIn),
        this.field("traj.samples", this.nIn),
        this.field("traj.joint", this.jointSel),
        this.runBtn,
        this.statusEl,
      ),
      this.sineBox,
      tr("p", "traj.gravity_note", t, { class: "hint" }),
      this.errorEl,
      this.warnEl,
      plotBox,
      this.peaksBox,
    );
  }

  buildSine() {
    const head = el("tr", {}, el("th"), tr("th", "traj.amplitude", t), tr("th", "traj.frequency", t), tr("th", "traj.phase", t));
    this.sineInputs = this.robot.joints.map((j, i) => {
      const mk = (what) =>
        el("input", { type: "text", inputmode: "decimal", value: fmt(this.s[what][i], 2), dataset: { traj: what, joint: String(i) }, onchange: () => this.readControls() });
      return { amplitude: mk("amplitude"), frequency: mk("frequency"), phase: mk("phase") };
    });
    const rows = this.sineInputs.map((inp, i) => el("tr", {}, el("th", { text: this.plots.sym(i) }), el("td", {}, inp.amplitude), el("td", {}, inp.frequency), el("td", {}, inp.phase)));
    return el("div", { class: "traj-sine-box" }, tr("p", "traj.sine_formula", t, { class: "hint" }), el("table", { class: "traj-sine" }, el("thead", {}, head), el("tbody", {}, ...rows)));
  }

  fillPoses() {
    const names = this.robot.pose_names || {};
    const lang = document.documentElement.lang || "en";
    const opts = () => [
      el("option", { value: SLIDERS, text: t("traj.sliders") }),
      ...Object.keys(this.robot.poses || {}).map((p) => el("option", { value: p, text: names[p]?.[lang] || names[p]?.en || p })),
    ];
    this.fromSel.replaceChildren(...opts());
    this.toSel.replaceChildren(...opts());
    this.fromSel.value = this.s.from;
    this.toSel.value = this.s.to;
  }

  syncKind() {
    const sine = this.s.kind === "sine";
    this.fromField.hidden = sine;
    this.toField.hidden = sine;
    this.sineBox.hidden = !sine;
  }

  readControls() {
    const bad = [];
    this.s.kind = this.kindSel.value;
    this.s.from = this.fromSel.value;
    this.s.to = this.toSel.value;
    const T = positiveNumber(this.durIn.value);
    if (Number.isFinite(T)) this.s.duration = T;
    else bad.push(t("traj.duration"));
    const n = Number(this.nIn.value);
    if (Number.isInteger(n)) this.s.samples = n;
    else bad.push(t("traj.samples"));
    this.sineInputs.forEach((inp, i) => {
      for (const what of ["amplitude", "frequency", "phase"]) {
        const v = positiveNumber(inp[what].value);
        if (Number.isFinite(v)) this.s[what][i] = v;
        else bad.push(`${t(`traj.${what}`)} ${i + 1}`);
      }
    });
    this.syncKind();
    this.writeUrl();
    if (bad.length) {
      this.showError(t("traj.invalid", { fields: bad.join(", ") }));
      return;
    }
    this.schedule(0);
  }

  writeUrl() {
    const sine = this.s.kind === "sine";
    this.api.setUrlKeys({
      move: this.s.kind,
      from: sine ? null : this.s.from,
      to: sine ? null : this.s.to,
      dur: String(this.s.duration),
      n: String(this.s.samples),
      tj: String(this.s.joint + 1),
      amp: sine ? this.s.amplitude.join(",") : null,
      freq: sine ? this.s.frequency.join(",") : null,
      ph: sine ? this.s.phase.join(",") : null,
    });
  }

  setJoint(i) {
    this.s.joint = i;
    this.plots.setJoint(i);
    this.writeUrl();
  }

  pose(name) {
    return name === SLIDERS ? this.api.state.q.slice() : this.robot.poses[name].slice();
  }

  request() {
    const st = this.api.state;
    const body = { kind: this.s.kind, q0: this.pose(this.s.kind === "sine" ? SLIDERS : this.s.from), duration: this.s.duration, samples: this.s.samples };
    if (this.s.kind === "sine") Object.assign(body, { amplitude: this.s.amplitude.slice(), frequency: this.s.frequency.slice(), phase: this.s.phase.slice() });
    else body.q1 = this.pose(this.s.to);
    if (!st.gravity_on) body.gravity = [0, 0, 0];
    if (!st.friction_on) body.friction = new Array(this.n).fill(0);
    return body;
  }

  schedule(delay = DEBOUNCE_MS) {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.run(), delay);
  }

  async run() {
    clearTimeout(this.timer);
    this.abort?.abort();
    const ctrl = (this.abort = new AbortController());
    const body = this.request();
    this.hook.request = body;
    this.setStatus("running");
    try {
      const res = await http(`/api/robots/${encodeURIComponent(this.robot.id)}/trajectory`, { method: "POST", body, signal: ctrl.signal });
      if (ctrl.signal.aborted || mode?.hook !== this.hook) return;
      this.hook.last = res;
      this.hook.runs += 1;
      this.errorEl.hidden = true;
      this.warnEl.textContent = (res.warnings || []).map((w) => `⚠ ${translateDetail(w)}`).join(" · ");
      this.warnEl.hidden = !res.warnings?.length;
      this.plots.show(res);
      this.showPeaks(res);
      this.setStatus("done");
    } catch (exc) {
      if (exc.name === "AbortError") return;
      this.showError(translateDetail(String(exc.message || exc)));
    }
  }

  showError(text) {
    this.errorEl.textContent = text;
    this.errorEl.hidden = false;
    this.setStatus("error");
  }

  showPeaks(res) {
    this.peaksBox.replaceChildren(peakTable(this.robot, this.N, res.peaks));
  }

  setStatus(status) {
    this.hook.status = status;
    this.panel.dataset.trajStatus = status;
    const res = this.hook.last;
    this.statusEl.dataset.status = status;
    this.statusEl.textContent = status === "done" && res ? t("traj.status.done", { n: res.t.length, T: fmt(res.duration, 2) }) : t(`traj.status.${status}`);
  }
}

function sameQ(a, b) {
  return Array.isArray(a) && Array.isArray(b) && a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) < 1e-9);
}
