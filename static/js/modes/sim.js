// Lab mode "Simulation": the direct problem ("direktes dynamisches Problem", lecture (8.1) solved
// for θ̈ and integrated on the server). Contract: docs/LAB_PROTOCOL.md, "Simulation mode".
//
//   page → server  {type: "sim", action: "configure", q, qd, source: {kind, params}, dt, method,
//                   speed, gravity_on, friction_on, overlays}, then start | pause | reset | stop
//   server → page  {type: "sim", seq, playing, t, q, qd, qdd, tau_applied, parts, energies} per
//                   command, {type: "sim_frame", …} ~30 times a second while playing
//
// The server restarts its clock at every `configure`. To change a setting in the middle of a run
// (speed, dt, torque source, …) the page configures again from the state it shows and adds the
// elapsed time, friction loss and work as offsets, so the plots and the energy balance carry on.
// Frames are only accepted after the reply to the newest command ("gate"), so a frame of the old
// run that was already on its way is never drawn with the new offsets.
//
// Test hooks: [data-sim="t"] (data-value: simulated time in s), [data-sim="status"]
// (data-status: ready|playing|paused|error), [data-sim="drift"] (data-value: relative drift),
// [data-sim="error"], the plots' data-points / data-series (see shared/plot.js); on the panel
// data-sim-ready (the first reply arrived) and data-sim-pending (a command's reply is awaited).

import { t, getLang, apply as applyI18n } from "../i18n.js";
import { registerStrings } from "./shared/strings.js";
import { parseNumber } from "../format.js";
import { tex } from "../math.js";
import { el, tr, ensureModesCss, sci, sig } from "./shared/dom.js";
import { TimePlot } from "./shared/plot.js";

const stringsReady = registerStrings({
  en: {
    "sim.title": "Simulation: the direct problem",
    "sim.intro": "The torques τ(t) are given; equation (8.1) is solved for q̈ and integrated in time on the server: q(t), q̇(t), q̈(t).",
    "sim.play": "Play",
    "sim.pause": "Pause",
    "sim.reset": "Reset",
    "sim.reset_title": "Back to the start state, t = 0",
    "sim.status.ready": "ready — press Play",
    "sim.status.playing": "running",
    "sim.status.paused": "paused",
    "sim.status.error": "stopped",
    "sim.speed": "Speed",
    "sim.dt": "Step dt",
    "sim.method": "Integrator",
    "sim.method.rk4": "RK4",
    "sim.method.semi-implicit-euler": "semi-implicit Euler",
    "sim.gravity": "Gravity",
    "sim.friction": "Friction",
    "sim.source": "Torque source",
    "sim.source.zero": "zero torque (falls and swings)",
    "sim.source.gravity": "gravity compensation (floats)",
    "sim.source.pd": "PD + gravity compensation",
    "sim.source.computed-torque": "computed-torque control",
    "sim.source.constant": "constant torques",
    "sim.target": "Target pose q_d",
    "sim.target.sliders": "the sliders' pose (as taken)",
    "sim.target.take": "Take the sliders' pose",
    "sim.target.take_title": "Use the joint values the sliders show now as the target",
    "sim.gains": "Gains",
    "sim.gain_unit.pd": "K_p in N·m/rad, K_d in N·m·s/rad",
    "sim.gain_unit.computed-torque": "K_p in 1/s², K_d in 1/s (error dynamics ë + K_d ė + K_p e = 0)",
    "sim.const": "Constant torques",
    "sim.const.from_g": "= g(q) now",
    "sim.const.from_g_title": "Set the torques to the gravity torques at the current state: they hold this pose only",
    "sim.start_hint": "Start state: the sliders. While paused, move them or pick a pose to start from there; Reset goes back to it.",
    "sim.joint": "Joint {i}",
    "sim.plot.q": "Joint values q(t)",
    "sim.plot.q_hint": "dashed: the target q_d",
    "sim.plot.tau": "Torque parts (8.1) at joint",
    "sim.plot.energy": "Energies",
    "sim.tau.applied": "applied τ",
    "sim.energy.kinetic": "kinetic e_kin",
    "sim.energy.potential": "potential e_pot",
    "sim.energy.total": "total e_kin + e_pot",
    "sim.energy.friction_loss": "lost to friction E_R",
    "sim.energy.work_in": "work put in W",
    "sim.drift.total": "Drift of the total energy e_kin + e_pot",
    "sim.drift.balance": "Drift of the balance e_kin + e_pot + E_R − W",
    "sim.drift.def": "max |ΔE| / E_ref, with E_ref = {ref} J the largest energy in play",
    "sim.note.conservative": "τ = 0 and no friction: nothing puts energy in or takes it out, so the total e_kin + e_pot must stay constant.",
    "sim.note.balance": "Friction takes energy out (E_R) and the drives put work in (W): what stays constant is e_kin + e_pot + E_R − W.",
    "sim.verdict.flat": "stays flat ✓",
    "sim.verdict.small": "small: the integrator's error at dt = {dt} ms",
    "sim.verdict.large": "noticeable: choose a smaller dt or RK4",
    "sim.verdict.none": "—",
    "sim.error": "Simulation: {detail}",
    "sim.invalid": "{field}: “{value}” is not a number",
  },
  de: {
    "sim.title": "Simulation: das direkte dynamische Problem",
    "sim.intro": "Die Stellmomente τ(t) sind gegeben; Gleichung (8.1) wird nach θ̈ aufgelöst und auf dem Server zeitlich integriert: θ(t), θ̇(t), θ̈(t).",
    "sim.play": "Start",
    "sim.pause": "Pause",
    "sim.reset": "Zurücksetzen",
    "sim.reset_title": "Zurück zum Anfangszustand, t = 0",
    "sim.status.ready": "bereit — Start drücken",
    "sim.status.playing": "läuft",
    "sim.status.paused": "angehalten",
    "sim.status.error": "gestoppt",
    "sim.speed": "Tempo",
    "sim.dt": "Schrittweite dt",
    "sim.method": "Integrator",
    "sim.method.rk4": "RK4",
    "sim.method.semi-implicit-euler": "halbimplizites Euler-Verfahren",
    "sim.gravity": "Gravitation",
    "sim.friction": "Reibung",
    "sim.source": "Stellmomente",
    "sim.source.zero": "kein Moment (fällt und schwingt)",
    "sim.source.gravity": "Gravitationskompensation (schwebt)",
    "sim.source.pd": "PD-Regler + Gravitationskompensation",
    "sim.source.computed-torque": "Computed-Torque-Regelung",
    "sim.source.constant": "konstante Momente",
    "sim.target": "Zielstellung θ_d",
    "sim.target.sliders": "Stellung der Schieberegler (übernommen)",
    "sim.target.take": "Schieberegler übernehmen",
    "sim.target.take_title": "Die Gelenkwerte, die die Schieberegler jetzt zeigen, als Ziel verwenden",
    "sim.gains": "Verstärkungen",
    "sim.gain_unit.pd": "K_p in N·m/rad, K_d in N·m·s/rad",
    "sim.gain_unit.computed-torque": "K_p in 1/s², K_d in 1/s (Fehlerdynamik ë + K_d ė + K_p e = 0)",
    "sim.const": "Konstante Momente",
    "sim.const.from_g": "= g(θ) jetzt",
    "sim.const.from_g_title": "Die Momente auf die Gravitationskomponenten im aktuellen Zustand setzen: sie halten nur diese Stellung",
    "sim.start_hint": "Anfangszustand: die Schieberegler. Im angehaltenen Zustand verschieben oder eine Stellung wählen, um dort zu beginnen; Zurücksetzen kehrt dorthin zurück.",
    "sim.joint": "Gelenk {i}",
    "sim.plot.q": "Gelenkwerte θ(t)",
    "sim.plot.q_hint": "gestrichelt: das Ziel θ_d",
    "sim.plot.tau": "Momentanteile (8.1) in Gelenk",
    "sim.plot.energy": "Energien",
    "sim.tau.applied": "Stellmoment τ",
    "sim.energy.kinetic": "kinetische Energie e_kin",
    "sim.energy.potential": "potentielle Energie e_pot",
    "sim.energy.total": "gesamt e_kin + e_pot",
    "sim.energy.friction_loss": "durch Reibung verloren E_R",
    "sim.energy.work_in": "zugeführte Arbeit W",
    "sim.drift.total": "Drift der Gesamtenergie e_kin + e_pot",
    "sim.drift.balance": "Drift der Bilanz e_kin + e_pot + E_R − W",
    "sim.drift.def": "max |ΔE| / E_ref, mit E_ref = {ref} J der größten beteiligten Energie",
    "sim.note.conservative": "τ = 0 und keine Reibung: Es wird weder Energie zugeführt noch entzogen, also muss die Summe e_kin + e_pot konstant bleiben.",
    "sim.note.balance": "Die Reibung entzieht Energie (E_R), die Antriebe führen Arbeit zu (W): Konstant bleibt e_kin + e_pot + E_R − W.",
    "sim.verdict.flat": "bleibt konstant ✓",
    "sim.verdict.small": "klein: der Fehler des Integrators bei dt = {dt} ms",
    "sim.verdict.large": "deutlich: kleineres dt oder RK4 wählen",
    "sim.verdict.none": "—",
    "sim.error": "Simulation: {detail}",
    "sim.invalid": "{field}: „{value}“ ist keine Zahl",
  },
});

const SOURCES = ["zero", "gravity", "pd", "computed-torque", "constant"];
const SOURCE_TEX = {
  zero: "\\tau = 0",
  gravity: "\\tau = g(\\theta)",
  pd: "\\tau = K_p(\\theta_d - \\theta) - K_d\\,\\dot{\\theta} + g(\\theta)",
  "computed-torque":
    "\\tau = M(\\theta)\\big(K_p(\\theta_d - \\theta) - K_d\\,\\dot{\\theta}\\big) + n(\\theta,\\dot{\\theta}) + g(\\theta) + R\\dot{\\theta}",
  constant: "\\tau = \\tau_{\\text{const}}",
};
const DEFAULT_GAINS = { pd: { kp: 50, kd: 10 }, "computed-torque": { kp: 25, kd: 10 } };
const SPEEDS = [0.1, 0.25, 0.5, 1, 2];
const DTS = [0.0005, 0.001, 0.002, 0.005];
const METHODS = ["rk4", "semi-implicit-euler"];
const JOINT_COLOURS = ["#0f5e63", "#7b3fa0", "#b9770e", "#34495e", "#c2185b", "#5d8aa8", "#6b8e23"];
const ENERGY_SERIES = [
  { key: "kinetic", color: "#0b7285" },
  { key: "potential", color: "#8d6e00" },
  { key: "total", color: "#222222", width: 2.8 },
  { key: "friction_loss", color: "#d62728", dash: "6 4" },
  { key: "work_in", color: "#6a3d9a", dash: "2 3" },
];
const DEG = 180 / Math.PI;
const FLAT = 1e-6; // relative drift below this: "stays flat"
const SMALL = 1e-3;

let mode = null;

export async function activate(api, panel) {
  ensureModesCss();
  await stringsReady;
  deactivate();
  mode = new SimMode(api, panel);
  mode.start();
}

export function deactivate() {
  if (!mode) return;
  mode.destroy();
  mode = null;
}

/** The joint variable's symbol: θ as in the lecture (German), q as on the English lab page. */
function sym() {
  return getLang() === "de" ? "θ" : "q";
}

/** TeX with θ replaced by q for English (the page's sliders say q there). */
function langTex(src) {
  return getLang() === "de" ? src : src.replace(/\\theta/g, "q");
}

/** Fixed decimals without a negative zero. */
function fixed(v, d) {
  const s = Math.abs(v) < 0.5 * 10 ** -d ? (0).toFixed(d) : v.toFixed(d);
  return s.replace("-", "\u2212");
}

function sameArray(a, b) {
  return Array.isArray(a) && Array.isArray(b) && a.length === b.length && a.every((v, i) => v === b[i]);
}

class SimMode {
  constructor(api, panel) {
    this.api = api;
    this.panel = panel;
    this.robot = api.robot;
    this.n = this.robot.dof;
    const st = api.state;
    this.q0 = st.q.slice();
    this.qd0 = st.qd.slice();
    this.settings = {
      kind: "zero",
      target: null, // a pose name or "__sliders"
      targetQ: null,
      gains: structuredClone(DEFAULT_GAINS),
      tau: new Array(this.n).fill(0),
      dt: 0.001,
      method: "rk4",
      speed: 1,
      gravity_on: st.gravity_on,
      friction_on: st.friction_on,
    };
    this.pageSeen = { gravity_on: st.gravity_on, friction_on: st.friction_on, overlays: JSON.stringify(api.stateFields().overlays) };
    this.tauJoint = 0;
    this.playing = false;
    this.configured = false;
    this.gate = null; // seq of the newest command: frames wait for its reply
    this.offset = { t: 0, loss: 0, work: 0 };
    this.last = null; // newest sample shown {t, q, qd, loss, work, energies, parts}
    this.ref = null; // energy reference of the run
    this.shown = { q: st.q.slice(), qd: st.qd.slice() };
    this.timers = new Set();
    this.unsub = [];
    this.invalid = new Map();
    this.pickDefaultTarget();
  }

  // ---- lifecycle ------------------------------------------------------------------------------
  start() {
    this.build();
    this.unsub.push(this.api.on("sim", (m) => this.onReply(m)));
    this.unsub.push(this.api.on("sim_frame", (m) => this.onFrame(m)));
    this.unsub.push(this.api.on("error", (m) => this.onError(m)));
    this.unsub.push(this.api.onStateChange((s) => this.onPageState(s)));
    this.onLang = () => this.relabel();
    window.addEventListener("robodyn:lang", this.onLang);
    this.newRun(this.q0, this.qd0);
  }

  destroy() {
    this.api.send({ type: "sim", action: "stop" });
    for (const u of this.unsub) u();
    this.unsub = [];
    for (const id of this.timers) clearTimeout(id);
    this.timers.clear();
    window.removeEventListener("robodyn:lang", this.onLang);
    for (const p of Object.values(this.plots || {})) p.destroy();
    this.playing = false;
  }

  later(key, ms, fn) {
    clearTimeout(this[`_t_${key}`]);
    this.timers.delete(this[`_t_${key}`]);
    const id = setTimeout(() => {
      this.timers.delete(id);
      fn();
    }, ms);
    this[`_t_${key}`] = id;
    this.timers.add(id);
  }

  /** A setting typed or dragged: configure once the input rests (Play applies it at once). */
  laterSetting(key, ms) {
    this.dirty = true;
    this.later(key, ms, () => {
      this.dirty = false;
      this.continueRun();
    });
  }

  /** Apply settings still waiting in a debounce timer (before Play starts the clock). */
  flushSettings() {
    if (!this.dirty) return;
    for (const key of ["tau", "gains"]) {
      clearTimeout(this[`_t_${key}`]);
      this.timers.delete(this[`_t_${key}`]);
    }
    this.dirty = false;
    this.continueRun();
  }

  pickDefaultTarget() {
    const poses = Object.entries(this.robot.poses || {}).filter(([, q]) => Array.isArray(q) && q.length === this.n);
    const other = poses.find(([, q]) => !q.every((v, i) => Math.abs(v - this.q0[i]) < 1e-9));
    const pick = other || poses[0];
    if (pick) {
      this.settings.target = pick[0];
      this.settings.targetQ = pick[1].slice();
    } else {
      this.settings.target = "__sliders";
      this.settings.targetQ = this.q0.slice();
    }
  }

  // ---- the panel ------------------------------------------------------------------------------
  build() {
    const s = this.settings;
    const P = this.panel;
    P.replaceChildren();
    P.classList.add("mode-sim-panel");
    delete P.dataset.simReady;
    delete P.dataset.simPending;

    const head = el("div", { class: "mode-head" }, tr("h2", "sim.title", t), tr("p", "sim.intro", t, { class: "hint" }));

    // transport: play, pause, reset, time, status
    this.btnPlay = el("button", { type: "button", class: "btn primary", dataset: { simAction: "play" }, onclick: () => this.play() },
      el("span", { class: "ico", "aria-hidden": "true", text: "▶" }), tr("span", "sim.play", t));
    this.btnPause = el("button", { type: "button", class: "btn", dataset: { simAction: "pause" }, onclick: () => this.pause() },
      el("span", { class: "ico", "aria-hidden": "true", text: "❚❚" }), tr("span", "sim.pause", t));
    this.btnReset = el("button", { type: "button", class: "btn", dataset: { simAction: "reset", i18nTitle: "sim.reset_title" }, title: t("sim.reset_title"), onclick: () => this.reset() },
      el("span", { class: "ico", "aria-hidden": "true", text: "⟲" }), tr("span", "sim.reset", t));
    this.tEl = el("span", { class: "sim-time", dataset: { sim: "t", value: "0" }, text: "t = 0.000 s" });
    this.statusEl = el("span", { class: "sim-status", dataset: { sim: "status", status: "ready" }, role: "status" });

    this.speedSel = el("select", { dataset: { simSetting: "speed" }, onchange: () => { s.speed = Number(this.speedSel.value); this.continueRun(); } },
      ...SPEEDS.map((v) => el("option", { value: String(v), text: `${v}×`, selected: v === s.speed })));
    this.dtSel = el("select", { dataset: { simSetting: "dt" }, onchange: () => { s.dt = Number(this.dtSel.value); this.continueRun(); } },
      ...DTS.map((v) => el("option", { value: String(v), text: `${v * 1000} ms`, selected: v === s.dt })));
    this.methodSeg = el("div", { class: "seg small", role: "group", dataset: { simSetting: "method" } },
      ...METHODS.map((m) => el("button", { type: "button", dataset: { method: m, i18n: `sim.method.${m}` }, "aria-pressed": String(m === s.method), text: t(`sim.method.${m}`),
        onclick: () => { s.method = m; this.syncSeg(); this.continueRun(); } })));
    const sw = (key, label) => {
      const input = el("input", { type: "checkbox", dataset: { simSetting: key } });
      input.checked = s[key];
      input.addEventListener("change", () => {
        s[key] = input.checked;
        this.continueRun({ rebase: key === "gravity_on" });
      });
      return [input, el("label", { class: "switch" }, input, el("span", { class: "track" }), tr("span", label, t))];
    };
    let lab;
    [this.gravitySw, lab] = sw("gravity_on", "sim.gravity");
    const gLabel = lab;
    [this.frictionSw, lab] = sw("friction_on", "sim.friction");
    const fLabel = lab;
    const field = (key, control) => el("label", { class: "sim-field" }, tr("span", key, t, { class: "sim-field-label" }), control);
    const transport = el("div", { class: "sim-bar" },
      el("div", { class: "sim-transport" }, this.btnPlay, this.btnPause, this.btnReset),
      el("div", { class: "sim-clock" }, this.tEl, this.statusEl),
      field("sim.speed", this.speedSel), field("sim.dt", this.dtSel),
      el("div", { class: "sim-field" }, tr("span", "sim.method", t, { class: "sim-field-label" }), this.methodSeg),
      el("div", { class: "sim-switches" }, gLabel, fLabel));

    // the torque source
    this.sourceSel = el("select", { dataset: { simSetting: "source" }, onchange: () => { s.kind = this.sourceSel.value; this.syncSource(); this.continueRun(); } },
      ...SOURCES.map((k) => el("option", { value: k, dataset: { i18n: `sim.source.${k}` }, text: t(`sim.source.${k}`), selected: k === s.kind })));
    this.formula = el("span", { class: "sim-formula" });
    this.targetSel = el("select", { dataset: { simSetting: "target" }, onchange: () => this.onTarget() });
    this.takeBtn = el("button", { type: "button", class: "btn small-btn", dataset: { simAction: "take", i18nTitle: "sim.target.take_title" }, title: t("sim.target.take_title"), onclick: () => this.takeSliders() },
      tr("span", "sim.target.take", t));
    this.kpField = el("input", { type: "text", inputmode: "decimal", class: "num-field gain", dataset: { simSetting: "kp" } });
    this.kdField = el("input", { type: "text", inputmode: "decimal", class: "num-field gain", dataset: { simSetting: "kd" } });
    for (const [f, key] of [[this.kpField, "kp"], [this.kdField, "kd"]]) {
      f.addEventListener("input", () => {
        const v = parseNumber(f.value);
        const bad = !Number.isFinite(v) || v < 0;
        f.classList.toggle("invalid", bad);
        this.setInvalid(`gain:${key}`, bad ? t("sim.invalid", { field: key === "kp" ? "K_p" : "K_d", value: f.value }) : null);
        if (bad) return;
        s.gains[s.kind][key] = v;
        this.laterSetting("gains", 150);
      });
    }
    this.gainUnit = el("span", { class: "hint sim-gain-unit" });
    this.targetBox = el("div", { class: "sim-field sim-target" }, tr("span", "sim.target", t, { class: "sim-field-label" }), el("div", { class: "sim-row" }, this.targetSel, this.takeBtn));
    this.gainsBox = el("div", { class: "sim-field sim-gains" }, tr("span", "sim.gains", t, { class: "sim-field-label" }),
      el("div", { class: "sim-row" }, el("span", { class: "tex-label", dataset: { tex: "K_p" } }), this.kpField, el("span", { class: "tex-label", dataset: { tex: "K_d" } }), this.kdField, this.gainUnit));
    this.constBox = this.buildConstant();
    const hint = tr("p", "sim.start_hint", t, { class: "hint sim-start-hint" });
    const source = el("div", { class: "sim-bar sim-source" },
      el("label", { class: "sim-field" }, tr("span", "sim.source", t, { class: "sim-field-label" }), this.sourceSel),
      el("div", { class: "sim-field" }, el("span", { class: "sim-field-label", html: "&nbsp;" }), this.formula),
      this.targetBox, this.gainsBox, hint);

    this.errorEl = el("div", { class: "error-line sim-error", role: "alert", dataset: { sim: "error" }, hidden: true });
    this.invalidEl = el("div", { class: "error-line", role: "alert", hidden: true });

    // plots
    const card = (cls, headChildren, body, foot) => el("div", { class: `card sim-card ${cls}` }, el("div", { class: "card-head" }, ...headChildren), body, foot || null);
    const qBody = el("div", { class: "tplot", dataset: { plot: "q" } });
    const tauBody = el("div", { class: "tplot", dataset: { plot: "tau" } });
    const eBody = el("div", { class: "tplot", dataset: { plot: "energy" } });
    this.jointSeg = el("div", { class: "seg small", role: "group", dataset: { simSetting: "tau-joint" } },
      ...this.robot.joints.map((_, i) => el("button", { type: "button", dataset: { joint: String(i) }, "aria-pressed": String(i === this.tauJoint), text: String(i + 1),
        onclick: () => { this.tauJoint = i; this.syncSeg(); this.redrawTau(); } })));
    this.driftTitle = el("span", { class: "drift-title" });
    this.driftValue = el("strong", { class: "drift-value", dataset: { sim: "drift", value: "" } });
    this.driftVerdict = el("span", { class: "drift-verdict" });
    this.driftDef = el("span", { class: "hint drift-def" });
    this.driftNote = el("p", { class: "hint drift-note" });
    this.driftLine = el("div", { class: "drift-line", dataset: { verdict: "none" } }, this.driftTitle, this.driftValue, this.driftVerdict);
    const drift = el("div", { class: "sim-drift", dataset: { sim: "drift-box" } }, this.driftNote, this.driftDef);
    const plots = el("div", { class: "sim-plots" },
      card("card-q", [tr("h3", "sim.plot.q", t), tr("span", "sim.plot.q_hint", t, { class: "hint" })], qBody),
      card("card-tau", [tr("h3", "sim.plot.tau", t), this.jointSeg], tauBody),
      card("card-energy", [tr("h3", "sim.plot.energy", t), this.driftLine], eBody, drift));

    P.append(head, transport, source, this.constBox, this.errorEl, this.invalidEl, plots);

    this.plots = {
      q: new TimePlot(qBody, { series: this.qSeries(), unit: this.qUnit(), title: t("sim.plot.q") }),
      tau: new TimePlot(tauBody, { series: this.tauSeries(), unit: this.tauUnit(), title: t("sim.plot.tau") }),
      energy: new TimePlot(eBody, { series: this.energySeries(), unit: "J", title: t("sim.plot.energy") }),
    };
    this.tauHistory = []; // [{t, parts per joint}] to redraw when another joint is chosen
    this.fillTargets();
    this.syncSource();
    this.syncSeg();
    this.renderTex();
    this.renderStatus();
    this.renderDrift();
  }

  buildConstant() {
    const s = this.settings;
    this.constSetters = [];
    const rows = this.robot.joints.map((j, i) => {
      const pris = j.type === "prismatic";
      const lim = Math.min(Number.isFinite(j.effort) && j.effort > 0 ? j.effort : 100, pris ? 200 : 100);
      const slider = el("input", { type: "range", min: String(-lim), max: String(lim), step: "any", value: "0", dataset: { simTau: String(i) } });
      const fieldEl = el("input", { type: "text", inputmode: "decimal", class: "num-field", value: "0", dataset: { simTauField: String(i) } });
      const set = (v, from = null) => {
        s.tau[i] = v;
        if (from !== slider) slider.value = String(Math.max(-lim, Math.min(lim, v)));
        if (from !== fieldEl) fieldEl.value = String(Number(v.toFixed(3)));
        this.laterSetting("tau", 120);
      };
      slider.addEventListener("input", () => set(Number(slider.value), slider));
      fieldEl.addEventListener("input", () => {
        const v = parseNumber(fieldEl.value);
        const bad = !Number.isFinite(v);
        fieldEl.classList.toggle("invalid", bad);
        this.setInvalid(`tau:${i}`, bad ? t("sim.invalid", { field: `τ${i + 1}`, value: fieldEl.value }) : null);
        if (!bad) set(v, fieldEl);
      });
      this.constSetters[i] = set;
      const sym = el("span", { class: "sym" });
      tex(sym, `\\tau_{${i + 1}}`);
      return el("div", { class: "sim-const-row" }, sym, slider, fieldEl, el("span", { class: "unit", text: pris ? "N" : "N·m" }));
    });
    this.constRows = rows;
    const fromG = el("button", { type: "button", class: "btn small-btn", dataset: { simAction: "from-g", i18nTitle: "sim.const.from_g_title" }, title: t("sim.const.from_g_title"),
      onclick: () => this.constFromGravity() }, tr("span", "sim.const.from_g", t));
    return el("div", { class: "sim-const", hidden: true }, el("div", { class: "sim-const-head" }, tr("span", "sim.const", t, { class: "sim-field-label" }), fromG), el("div", { class: "sim-const-grid" }, ...rows));
  }

  fillTargets() {
    const s = this.settings;
    const opts = Object.entries(this.robot.poses || {})
      .filter(([, q]) => Array.isArray(q) && q.length === this.n)
      .map(([name]) => el("option", { value: name, text: name, selected: s.target === name }));
    opts.push(el("option", { value: "__sliders", text: t("sim.target.sliders"), selected: s.target === "__sliders" }));
    this.targetSel.replaceChildren(...opts);
  }

  onTarget() {
    const s = this.settings;
    const v = this.targetSel.value;
    if (v === "__sliders") {
      this.takeSliders();
      return;
    }
    s.target = v;
    s.targetQ = this.robot.poses[v].slice();
    this.updateRefLines();
    this.continueRun();
  }

  takeSliders() {
    const s = this.settings;
    s.target = "__sliders";
    s.targetQ = this.api.state.q.slice();
    this.fillTargets();
    this.updateRefLines();
    this.continueRun();
  }

  constFromGravity() {
    const g = this.last?.parts?.gravity;
    if (!g) return;
    // the exact values (the fields show them rounded): rounded ones would not hold the pose
    g.forEach((v, i) => {
      this.constRows[i].querySelector("[data-sim-tau-field]").classList.remove("invalid");
      this.setInvalid(`tau:${i}`, null);
      this.constSetters[i](v);
    });
  }

  syncSource() {
    const s = this.settings;
    const ctl = s.kind === "pd" || s.kind === "computed-torque";
    this.targetBox.hidden = !ctl;
    this.gainsBox.hidden = !ctl;
    this.constBox.hidden = s.kind !== "constant";
    if (ctl) {
      this.kpField.value = String(s.gains[s.kind].kp);
      this.kdField.value = String(s.gains[s.kind].kd);
      for (const f of [this.kpField, this.kdField]) f.classList.remove("invalid");
      this.setInvalid("gain:kp", null);
      this.setInvalid("gain:kd", null);
      this.gainUnit.textContent = t(`sim.gain_unit.${s.kind}`);
    }
    tex(this.formula, langTex(SOURCE_TEX[s.kind]));
    this.updateRefLines();
  }

  syncSeg() {
    for (const b of this.methodSeg.querySelectorAll("[data-method]")) b.setAttribute("aria-pressed", String(b.dataset.method === this.settings.method));
    for (const b of this.jointSeg.querySelectorAll("[data-joint]")) b.setAttribute("aria-pressed", String(Number(b.dataset.joint) === this.tauJoint));
  }

  renderTex() {
    for (const e of this.panel.querySelectorAll("[data-tex]")) tex(e, e.dataset.tex);
  }

  setInvalid(key, text) {
    if (text == null) this.invalid.delete(key);
    else this.invalid.set(key, text);
    this.invalidEl.hidden = this.invalid.size === 0;
    this.invalidEl.textContent = [...this.invalid.values()].join(" ");
  }

  showError(detail) {
    if (detail) {
      this.errorDetail = detail;
      this.errorEl.textContent = t("sim.error", { detail });
      this.errorEl.hidden = false;
    } else {
      this.errorDetail = null;
      this.errorEl.hidden = true;
      this.errorEl.textContent = "";
    }
  }

  // ---- series, units --------------------------------------------------------------------------
  isRevolute(i) {
    return this.robot.joints[i].type !== "prismatic";
  }

  useDeg() {
    return this.api.state.units !== "rad";
  }

  qDisplay(i, v) {
    return this.isRevolute(i) && this.useDeg() ? v * DEG : v;
  }

  qUnit() {
    const rev = this.robot.joints.some((j) => j.type !== "prismatic");
    const pris = this.robot.joints.some((j) => j.type === "prismatic");
    const a = this.useDeg() ? "°" : "rad";
    return rev && pris ? `${a} · m` : rev ? a : "m";
  }

  tauUnit() {
    return this.isRevolute(this.tauJoint) ? "N·m" : "N";
  }

  qSeries() {
    return this.robot.joints.map((_, i) => ({ key: `q${i}`, label: `${sym()}${"₁₂₃₄₅₆₇₈₉"[i] || i + 1}`, color: JOINT_COLOURS[i % JOINT_COLOURS.length] }));
  }

  tauSeries() {
    const def = this.api.partsDef;
    const labels = def?.labels?.[getLang()] || {};
    const colour = (p) => def?.colors?.[p] || "#888";
    return [
      { key: "applied", label: t("sim.tau.applied"), color: colour("total"), width: 2.6 },
      ...["inertial", "coriolis", "gravity", "friction"].map((p) => ({ key: p, label: labels[p] || t(`part.${p}`), color: colour(p) })),
    ];
  }

  energySeries() {
    return ENERGY_SERIES.map((s) => ({ ...s, label: t(`sim.energy.${s.key}`) }));
  }

  updateRefLines() {
    const s = this.settings;
    const ctl = s.kind === "pd" || s.kind === "computed-torque";
    this.plots?.q.setRefLines(ctl && s.targetQ ? s.targetQ.map((v, i) => ({ y: this.qDisplay(i, v), color: JOINT_COLOURS[i % JOINT_COLOURS.length] })) : []);
  }

  relabel() {
    this.plots.q.relabel(Object.fromEntries(this.qSeries().map((s) => [s.key, s.label])));
    this.plots.tau.relabel(Object.fromEntries(this.tauSeries().map((s) => [s.key, s.label])));
    this.plots.energy.relabel(Object.fromEntries(this.energySeries().map((s) => [s.key, s.label])));
    this.fillTargets();
    this.syncSource();
    this.renderStatus();
    this.renderDrift();
    for (const [key] of this.invalid) {
      /* re-validate so that the message is in the new language */
      const f = key.startsWith("gain:") ? (key.endsWith("kp") ? this.kpField : this.kdField) : this.constRows[Number(key.split(":")[1])].querySelector("[data-sim-tau-field]");
      f.dispatchEvent(new Event("input"));
    }
    if (this.errorDetail) this.showError(this.errorDetail);
    applyI18n(this.panel);
  }

  // ---- commands -------------------------------------------------------------------------------
  command(action, extra = {}) {
    const seq = this.api.send({ type: "sim", action, ...extra });
    this.gate = seq;
    this.panel.dataset.simPending = action; // test hook: the reply to the newest command is awaited
    return seq;
  }

  ungate() {
    this.gate = null;
    delete this.panel.dataset.simPending;
  }

  source() {
    const s = this.settings;
    if (s.kind === "pd" || s.kind === "computed-torque") {
      return { kind: s.kind, params: { q_target: s.targetQ.slice(), kp: s.gains[s.kind].kp, kd: s.gains[s.kind].kd } };
    }
    if (s.kind === "constant") return { kind: "constant", params: { tau: s.tau.slice() } };
    return { kind: s.kind, params: {} };
  }

  configure(q, qd) {
    const s = this.settings;
    const overlays = this.api.stateFields().overlays;
    this.pageSeen.overlays = JSON.stringify(overlays);
    this.command("configure", {
      q: q.slice(),
      qd: qd.slice(),
      source: this.source(),
      dt: s.dt,
      method: s.method,
      speed: s.speed,
      gravity_on: s.gravity_on,
      friction_on: s.friction_on,
      overlays,
    });
    this.configured = true;
  }

  /** A new run from (q, qd): t = 0, plots and the energy reference start again; paused. */
  newRun(q, qd) {
    this.q0 = q.slice();
    this.qd0 = qd.slice();
    this.playing = false;
    this.offset = { t: 0, loss: 0, work: 0 };
    this.clearRun();
    this.showError(null);
    this.configure(this.q0, this.qd0);
    this.status = "ready";
    this.renderStatus();
  }

  /** New settings in the middle of a run: configure again from the state shown, keep time and energy. */
  continueRun({ rebase = false } = {}) {
    if (this.invalid.size) return;
    if (!this.last || !this.configured) {
      this.newRun(this.q0, this.qd0);
      return;
    }
    const L = this.last;
    this.offset = { t: L.t, loss: L.loss, work: L.work };
    if (rebase) this.ref = null;
    const wasPlaying = this.playing;
    this.configure(L.q, L.qd);
    if (wasPlaying) this.command("start");
  }

  clearRun() {
    this.last = null;
    this.ref = null;
    this.tauHistory = [];
    for (const p of Object.values(this.plots)) p.clear();
    this.renderDrift();
  }

  play() {
    if (this.invalid.size) return;
    if (this.configured) this.flushSettings();
    if (!this.configured) {
      if (this.last) this.continueRun();
      else this.newRun(this.q0, this.qd0);
    }
    this.showError(null);
    this.playing = true;
    this.command("start");
    this.status = "playing";
    this.renderStatus();
  }

  pause() {
    if (!this.configured) return;
    this.playing = false; // frames still on their way are dropped from now on
    this.command("pause");
    this.status = "paused";
    this.renderStatus();
  }

  reset() {
    this.playing = false;
    this.offset = { t: 0, loss: 0, work: 0 };
    this.clearRun();
    this.showError(null);
    if (this.configured) this.command("reset", { q: this.q0.slice(), qd: this.qd0.slice() });
    else this.configure(this.q0, this.qd0);
    this.status = "ready";
    this.renderStatus();
  }

  // ---- messages -------------------------------------------------------------------------------
  onReply(msg) {
    if (msg.stopped) return;
    if (msg.seq !== this.gate) return; // an older command's reply: its state is out of date
    this.ungate();
    this.sample(msg);
    this.panel.dataset.simReady = "1";
  }

  onFrame(msg) {
    if (this.gate !== null || !this.playing) return;
    this.sample(msg);
  }

  onError(msg) {
    // errors reach a mode when their seq is null or one of the mode's own commands
    if (msg.seq === this.gate) this.ungate();
    this.playing = false;
    this.configured = false; // Play configures again from the state shown
    this.status = "error";
    this.renderStatus();
    this.showError(msg.detail || "error");
  }

  onPageState(state) {
    // the page sent a state: a slider moved, a pose was picked, a switch or an overlay changed
    const qChanged = !sameArray(state.q, this.shown.q) || !sameArray(state.qd, this.shown.qd);
    const s = this.settings;
    let reconf = false;
    let rebase = false;
    for (const key of ["gravity_on", "friction_on"]) {
      if (state[key] !== this.pageSeen[key]) {
        this.pageSeen[key] = state[key];
        s[key] = state[key];
        (key === "gravity_on" ? this.gravitySw : this.frictionSw).checked = state[key];
        reconf = true;
        rebase ||= key === "gravity_on";
      }
    }
    if (JSON.stringify(this.api.stateFields().overlays) !== this.pageSeen.overlays) reconf = true;
    if (qChanged) {
      // the user took hold of the robot: a new run from there (debounced while dragging). The
      // velocity sliders show the simulation's last θ̇; unless the user changed them too, the new
      // run starts at rest (a pose picked from the list should not fly off at the old speed).
      this.playing = false;
      this.status = "ready";
      this.renderStatus();
      const q = state.q.slice();
      const qdTouched = !sameArray(state.qd, this.shown.qd);
      const qd = this.qdFromSim && !qdTouched ? state.qd.map(() => 0) : state.qd.slice();
      this.shown = { q: q.slice(), qd: state.qd.slice() }; // what the page holds until the reply
      this.later("newrun", 80, () => this.newRun(q, qd));
    } else if (reconf) {
      this.continueRun({ rebase });
    }
  }

  sample(msg) {
    const e = msg.energies;
    const tD = msg.t + this.offset.t;
    const loss = e.friction_loss + this.offset.loss;
    const work = e.work_in + this.offset.work;
    this.last = { t: tD, q: msg.q, qd: msg.qd, loss, work, energies: e, parts: msg.parts, tau: msg.tau_applied };
    // joints
    const qv = {};
    msg.q.forEach((v, i) => (qv[`q${i}`] = this.qDisplay(i, v)));
    const deg = this.useDeg();
    this.plots.q.push(tD, qv, (v, key) => {
      const i = Number(key.slice(1));
      return this.isRevolute(i) && deg ? `${fixed(v, 1)}°` : `${fixed(v, 3)} ${this.isRevolute(i) ? "rad" : "m"}`;
    });
    // torque parts: keep all joints, draw the chosen one
    this.tauHistory.push({ t: tD, applied: msg.tau_applied, parts: msg.parts });
    while (this.tauHistory.length && this.tauHistory[0].t < tD - 11) this.tauHistory.shift();
    this.plots.tau.push(tD, this.tauValues(this.tauHistory[this.tauHistory.length - 1], this.tauJoint), (v) => fixed(v, 3));
    // energies
    this.plots.energy.push(tD, { kinetic: e.kinetic, potential: e.potential, total: e.total, friction_loss: loss, work_in: work }, (v) => fixed(v, 3));
    this.updateDrift(e, loss, work);
    // the sliders follow (no state is sent)
    this.shown = { q: msg.q.slice(), qd: msg.qd.slice() };
    this.qdFromSim = tD > 0;
    this.api.showJoints(msg.q, msg.qd);
    this.tEl.dataset.value = String(tD);
    this.tEl.textContent = `t = ${tD.toFixed(3)} s`;
    if (msg.playing === false && this.status === "playing") {
      this.status = "paused";
      this.renderStatus();
    }
  }

  tauValues(h, j) {
    return {
      applied: h.applied[j],
      inertial: h.parts.inertial[j],
      coriolis: h.parts.coriolis[j],
      gravity: h.parts.gravity[j],
      friction: h.parts.friction[j],
    };
  }

  redrawTau() {
    const p = this.plots.tau;
    p.setSeries(this.tauSeries());
    p.setUnit(this.tauUnit());
    p.clear();
    for (const h of this.tauHistory) p.push(h.t, this.tauValues(h, this.tauJoint), (v) => fixed(v, 3));
  }

  // ---- energy drift ---------------------------------------------------------------------------
  conservative() {
    const s = this.settings;
    const R = this.robot.friction || [];
    const noFriction = !s.friction_on || R.every((r) => r === 0);
    return s.kind === "zero" && noFriction;
  }

  updateDrift(e, loss, work) {
    const B = e.total + loss - work;
    if (!this.ref) {
      this.ref = { B0: B, epot0: e.potential, scale: Math.abs(e.total), maxDev: 0 };
    }
    const r = this.ref;
    r.maxDev = Math.max(r.maxDev, Math.abs(B - r.B0));
    r.scale = Math.max(r.scale, Math.abs(e.kinetic), Math.abs(e.potential - r.epot0), Math.abs(e.total), Math.abs(loss), Math.abs(work));
    this.renderDrift();
  }

  renderDrift() {
    if (!this.driftValue) return;
    const cons = this.conservative();
    this.driftTitle.textContent = t(cons ? "sim.drift.total" : "sim.drift.balance");
    this.driftNote.textContent = t(cons ? "sim.note.conservative" : "sim.note.balance");
    const r = this.ref;
    if (!r || !this.last) {
      this.driftValue.textContent = "—";
      this.driftValue.dataset.value = "";
      this.driftVerdict.textContent = "";
      this.driftDef.textContent = t("sim.drift.def", { ref: "…" });
      this.driftLine.dataset.verdict = "none";
      return;
    }
    const rel = r.maxDev === 0 ? 0 : r.maxDev / Math.max(r.scale, 1e-12);
    this.driftValue.textContent = sci(rel, 2);
    this.driftValue.dataset.value = String(rel);
    const verdict = rel < FLAT ? "flat" : rel < SMALL ? "small" : "large";
    this.driftLine.dataset.verdict = verdict;
    this.driftVerdict.textContent = t(`sim.verdict.${verdict}`, { dt: this.settings.dt * 1000 });
    this.driftDef.textContent = t("sim.drift.def", { ref: sig(r.scale, 3) });
  }

  renderStatus() {
    if (!this.statusEl) return;
    const st = this.status || "ready";
    this.statusEl.dataset.status = st;
    this.statusEl.textContent = t(`sim.status.${st}`);
    this.btnPlay.disabled = st === "playing";
    this.btnPause.disabled = st !== "playing";
    this.panel.dataset.simStatus = st;
  }
}
