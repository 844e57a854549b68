// Lab mode "Simulation": the direct problem ("direktes dynamisches Problem", lecture (8.1) solved for
// θ̈ and integrated on the server). Protocol: docs/LAB_PROTOCOL.md, "Simulation mode", and sim/run.js.
//
// A new run (the sliders moved, a pose picked, Reset) is a `configure` or `reset`: t = 0, energies 0.
// New settings in the middle of a run (speed, dt, integrator, torque source, gains, switches,
// overlays) are an `update`: the server's clock and accumulated energies carry on, so the plots and
// the energy balance simply continue.
//
// The parts: sim/strings.js (UI strings), sim/settings.js (what the controls offer), sim/run.js (the
// protocol), sim/controls.js, sim/plots.js, sim/energy.js (the energy balance).
//
// Test hooks: see sim/controls.js, sim/run.js, sim/plots.js and sim/energy.js; on the panel also
// data-sim-status (ready | playing | paused | error); [data-sim="invalid"] names fields that are not numbers.

import { t, apply as applyI18n } from "../i18n.js";
import { loadNotation } from "../notation.js";
import { tex } from "../math.js";
import { fmt } from "../format.js";
import { registerStrings } from "./shared/strings.js";
import { el, tr, ensureModesCss } from "./shared/dom.js";
import { STRINGS } from "./sim/strings.js";
import { DEFAULTS, DEFAULT_GAINS, isControl } from "./sim/settings.js";
import { SimRun, sourceMessage } from "./sim/run.js";
import { buildTransport, buildSource, buildConstant, fillTargets, syncSource, syncSeg } from "./sim/controls.js";
import { SimPlots } from "./sim/plots.js";
import { EnergyBalance } from "./sim/energy.js";
import { readSimUrl, writeSimUrl, showSimUrl } from "./sim/url.js";

const stringsReady = registerStrings(STRINGS);

let mode = null;

export async function activate(api, panel) {
  ensureModesCss();
  const [notation] = await Promise.all([loadNotation(), stringsReady]);
  deactivate();
  mode = new SimMode(api, panel, notation);
  mode.start();
}

export function deactivate() {
  if (!mode) return;
  mode.destroy();
  mode = null;
}

function sameArray(a, b) {
  return Array.isArray(a) && Array.isArray(b) && a.length === b.length && a.every((v, i) => v === b[i]);
}

/** Which message field carries a setting of the page. */
const FIELD = { kind: "source", speed: "speed", dt: "dt", method: "method", limits: "limits", gravity_on: "gravity_on", friction_on: "friction_on" };

class SimMode {
  constructor(api, panel, notation) {
    this.api = api;
    this.panel = panel;
    this.robot = api.robot;
    this.n = this.robot.dof;
    const st = api.state;
    this.q0 = st.q.slice();
    this.qd0 = st.qd.slice();
    this.settings = {
      ...DEFAULTS,
      target: null, // a pose name or "__sliders"
      targetQ: null,
      gains: structuredClone(DEFAULT_GAINS),
      tau: new Array(this.n).fill(0),
      gravity_on: st.gravity_on,
      friction_on: st.friction_on,
    };
    this.pageSeen = { gravity_on: st.gravity_on, friction_on: st.friction_on, overlays: JSON.stringify(api.stateFields().overlays) };
    this.last = null; // the newest sample shown
    this.shown = { q: st.q.slice(), qd: st.qd.slice() };
    this.timers = new Map();
    this.unsub = [];
    this.invalid = new Map();
    this.status = "ready";
    this.N = notation;
    this.plots = new SimPlots(this.robot, notation, () => api.state.units);
    this.energy = new EnergyBalance();
    this.pickDefaultTarget();
    readSimUrl(api, this.settings, this.robot); // a link's or a lecture sequence's settings
  }

  // ---- lifecycle ------------------------------------------------------------------------------
  start() {
    this.build();
    showSimUrl(this);
    this.run = new SimRun(this.api, this.panel, { onSample: (m, o) => this.sample(m, o), onError: (d) => this.onError(d), onLost: () => this.newRun(this.q0, this.qd0) });
    this.unsub.push(this.api.onStateChange((s) => this.onPageState(s)));
    this.onLang = () => this.relabel();
    window.addEventListener("robodyn:lang", this.onLang);
    this.newRun(this.q0, this.qd0);
  }

  destroy() {
    this.run.destroy();
    for (const u of this.unsub) u();
    this.unsub = [];
    for (const id of this.timers.values()) clearTimeout(id);
    this.timers.clear();
    window.removeEventListener("robodyn:lang", this.onLang);
    this.plots.destroy();
  }

  later(key, ms, fn) {
    clearTimeout(this.timers.get(key));
    this.timers.set(key, setTimeout(() => {
      this.timers.delete(key);
      fn();
    }, ms));
  }

  /** A torque or gain typed or dragged: update once the input rests (Play sends it at once). */
  laterSetting(key, ms) {
    this.later(key, ms, () => this.update({ source: sourceMessage(this.settings) }));
  }

  /** Send settings still waiting in a debounce timer (before Play starts the clock). */
  flushSettings() {
    let due = false;
    for (const key of ["tau", "gains"]) {
      if (this.timers.has(key)) {
        clearTimeout(this.timers.get(key));
        this.timers.delete(key);
        due = true;
      }
    }
    if (due) this.update({ source: sourceMessage(this.settings) });
  }

  pickDefaultTarget() {
    const poses = Object.entries(this.robot.poses || {}).filter(([, q]) => Array.isArray(q) && q.length === this.n);
    const other = poses.find(([, q]) => !q.every((v, i) => Math.abs(v - this.q0[i]) < 1e-9));
    const pick = other || poses[0];
    this.settings.target = pick ? pick[0] : "__sliders";
    this.settings.targetQ = pick ? pick[1].slice() : this.q0.slice();
  }

  // ---- the panel ------------------------------------------------------------------------------
  build() {
    const P = this.panel;
    P.replaceChildren();
    P.classList.add("mode-sim-panel");
    const head = el("div", { class: "mode-head" }, tr("h2", "sim.title", t), tr("p", "sim.intro", t, { class: "hint" }));
    const transport = buildTransport(this);
    const source = buildSource(this);
    const constant = buildConstant(this);
    this.errorEl = el("div", { class: "error-line sim-error", role: "alert", dataset: { sim: "error" }, hidden: true });
    this.invalidEl = el("div", { class: "error-line", role: "alert", dataset: { sim: "invalid" }, hidden: true });
    const card = (cls, headChildren, body, foot) =>
      el("div", { class: `card sim-card ${cls}` }, el("div", { class: "card-head" }, ...headChildren), body, foot || null);
    this.jointSeg = el("div", { class: "seg small", role: "group", dataset: { simSetting: "tau-joint" } },
      ...this.robot.joints.map((_, i) => el("button", {
        type: "button", dataset: { joint: String(i) }, "aria-pressed": String(i === 0), text: String(i + 1),
        onclick: () => {
          this.plots.chooseJoint(i);
          syncSeg(this, i);
        },
      })));
    const b = this.plots.bodies;
    const plots = el("div", { class: "sim-plots" },
      card("card-q", [tr("h3", "sim.plot.q", t), tr("span", "sim.plot.q_hint", t, { class: "hint" })], b.q),
      card("card-tau", [tr("h3", "sim.plot.tau", t), this.jointSeg], b.tau),
      card("card-energy", [tr("h3", "sim.plot.energy", t), this.energy.line], b.energy, this.energy.box));
    P.append(head, transport, source, constant, this.errorEl, this.invalidEl, plots);
    this.plots.mount();
    fillTargets(this);
    this.syncSource();
    syncSeg(this, this.plots.tauJoint);
    for (const e of P.querySelectorAll("[data-tex]")) tex(e, e.dataset.tex);
    this.renderStatus();
  }

  syncSource() {
    syncSource(this);
    const s = this.settings;
    this.plots.setTarget(isControl(s.kind) ? s.targetQ : null);
    this.energy.setContext({ conservative: this.conservative(), dt: s.dt });
  }

  /** τ = 0, no friction and no end stop hit yet: the total e_kin + e_pot must stay constant (a stop
   * takes kinetic energy, booked as lost: from then on the balance is what must stay flat). */
  conservative() {
    const s = this.settings;
    const R = this.robot.friction || [];
    return s.kind === "zero" && !this.stopSeen && (!s.friction_on || R.every((r) => r === 0));
  }

  setInvalid(key, text) {
    if (text == null) this.invalid.delete(key);
    else this.invalid.set(key, text);
    this.invalidEl.hidden = this.invalid.size === 0;
    this.invalidEl.textContent = [...this.invalid.values()].join(" ");
  }

  showError(detail) {
    this.errorDetail = detail || null;
    this.errorEl.hidden = !detail;
    this.errorEl.textContent = detail ? t("sim.error", { detail }) : "";
  }

  renderStatus() {
    const st = this.status;
    this.statusEl.dataset.status = st;
    this.statusEl.textContent = t(`sim.status.${st}`);
    this.btnPlay.disabled = st === "playing";
    this.btnPause.disabled = st !== "playing";
    this.panel.dataset.simStatus = st;
  }

  setStatus(st) {
    this.status = st;
    this.renderStatus();
  }

  relabel() {
    this.plots.relabel();
    fillTargets(this);
    this.syncSource();
    this.renderStatus();
    this.energy.render();
    // re-validate so that the messages are in the new language
    for (const key of [...this.invalid.keys()]) {
      const f = key.startsWith("gain:") ? (key.endsWith("kp") ? this.kpField : this.kdField) : this.constFields[Number(key.split(":")[1])];
      f.dispatchEvent(new Event("input"));
    }
    if (this.errorDetail) this.showError(this.errorDetail);
    applyI18n(this.panel);
  }

  // ---- settings -------------------------------------------------------------------------------
  /** A control changed settings ({kind | speed | dt | method | gravity_on | friction_on}). */
  change(partial) {
    const s = this.settings;
    Object.assign(s, partial);
    syncSeg(this, this.plots.tauJoint);
    this.syncSource();
    if ("gravity_on" in partial) this.energy.rebase(); // e_pot means something else from now on
    const fields = {};
    for (const key of Object.keys(partial)) fields[FIELD[key]] = key === "kind" ? sourceMessage(s) : s[key];
    this.update(fields);
  }

  onTarget(value) {
    const s = this.settings;
    s.target = value;
    s.targetQ = value === "__sliders" ? this.api.state.q.slice() : this.robot.poses[value].slice();
    fillTargets(this);
    this.syncSource();
    this.update({ source: sourceMessage(s) });
  }

  constFromGravity() {
    const g = this.last?.parts?.gravity;
    if (!g) return;
    // the exact values (the fields show them rounded): rounded ones would not hold the pose
    g.forEach((v, i) => this.constSetters[i](v));
  }

  /**
   * New settings for the run that is on: an `update` (after an error: a new run from the start
   * state). A field that is not a number never reaches the settings, so the source sent always
   * holds the last valid gains and torques; only Play waits until every field is valid.
   */
  update(fields) {
    writeSimUrl(this.api, this.settings);
    if (!this.run.configured) {
      this.newRun(this.q0, this.qd0);
      return;
    }
    this.run.update(fields);
  }

  // ---- runs -----------------------------------------------------------------------------------
  /** A new run from (q, qd): t = 0, the plots and the energy reference start again; paused. */
  newRun(q, qd) {
    this.q0 = q.slice();
    this.qd0 = qd.slice();
    this.clearRun();
    const overlays = this.api.stateFields().overlays;
    this.pageSeen.overlays = JSON.stringify(overlays);
    this.run.configure(this.q0, this.qd0, this.settings, overlays);
    this.setStatus("ready");
  }

  clearRun() {
    this.last = null;
    this.stopSeen = false;
    this.plots.clear();
    this.energy.rebase();
    this.showError(null);
  }

  play() {
    if (this.invalid.size) return;
    this.flushSettings();
    if (!this.run.configured) this.newRun(this.q0, this.qd0);
    this.showError(null);
    this.run.start();
    this.setStatus("playing");
  }

  pause() {
    if (!this.run.configured) return;
    this.run.pause();
    this.setStatus("paused");
  }

  reset() {
    if (!this.run.configured) {
      this.newRun(this.q0, this.qd0);
      return;
    }
    this.clearRun();
    this.run.reset(this.q0, this.qd0);
    this.setStatus("ready");
  }

  onError(detail) {
    this.setStatus("error");
    this.showError(detail);
  }

  onPageState(state) {
    // the page sent a state: a slider moved, a pose was picked, a switch, an overlay or the unit changed
    if (state.units !== this.plots.shownUnits) this.plots.redrawQ();
    const qChanged = !sameArray(state.q, this.shown.q) || !sameArray(state.qd, this.shown.qd);
    const s = this.settings;
    const fields = {};
    for (const key of ["gravity_on", "friction_on"]) {
      if (state[key] !== this.pageSeen[key]) {
        this.pageSeen[key] = state[key];
        s[key] = state[key];
        fields[key] = state[key];
        (key === "gravity_on" ? this.gravitySw : this.frictionSw).checked = state[key];
      }
    }
    const overlays = this.api.stateFields().overlays;
    if (JSON.stringify(overlays) !== this.pageSeen.overlays) {
      this.pageSeen.overlays = JSON.stringify(overlays);
      fields.overlays = overlays;
    }
    if (qChanged) {
      // the user took hold of the robot: a new run from there (debounced while dragging). The
      // velocity sliders show the simulation's last θ̇; unless the user changed them too, the new
      // run starts at rest (a pose picked from the list should not fly off at the old speed).
      this.setStatus("ready");
      const q = state.q.slice();
      const qdTouched = !sameArray(state.qd, this.shown.qd);
      const qd = this.qdFromSim && !qdTouched ? state.qd.map(() => 0) : state.qd.slice();
      this.shown = { q: q.slice(), qd: state.qd.slice() }; // what the page holds until the reply
      this.run.playing = false; // no more frames of the old run
      this.later("newrun", 80, () => this.newRun(q, qd));
    } else if (Object.keys(fields).length) {
      this.syncSource();
      if ("gravity_on" in fields) this.energy.rebase();
      this.update(fields);
    }
  }

  /** Which joints rest on an end stop: a visible badge beside the clock ("stop: joint 2"). */
  showStops(atLimit) {
    const joints = atLimit.flatMap((on, i) => (on ? [i + 1] : []));
    if (joints.length && !this.stopSeen) {
      this.stopSeen = true;
      this.energy.setContext({ conservative: this.conservative(), dt: this.settings.dt });
    }
    this.stopEl.hidden = joints.length === 0;
    this.stopEl.dataset.joints = joints.join(",");
    this.stopEl.textContent = joints.length ? t("sim.stop.at", { joints: joints.join(", "), n: joints.length }) : "";
  }

  /** A reply or frame of the server: plots, energy balance, clock; the sliders follow. */
  sample(msg, { reply }) {
    this.last = msg;
    this.plots.push(msg);
    this.energy.add(msg.energies);
    this.shown = { q: msg.q.slice(), qd: msg.qd.slice() };
    this.qdFromSim = msg.t > 0;
    this.api.showJoints(msg.q, msg.qd);
    this.tEl.dataset.value = String(msg.t);
    this.tEl.textContent = `t = ${fmt(msg.t, 3)} s`;
    this.showStops(msg.at_limit || []);
    if (reply && msg.playing === false && this.status === "playing") this.setStatus("paused");
  }
}
