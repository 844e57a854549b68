// The simulation's three time plots (shared/plot.js on uPlot): joint values q(t) with the target as
// dashed lines, the torque parts of (8.1) at one chosen joint, and the energies. The samples of every
// joint are kept (the last ~11 s), so choosing another joint or the other angle unit (° / rad) redraws
// the history at once.
//
// Test hooks: [data-plot="q"|"tau"|"energy"] hold the plots (see shared/plot.js for theirs).

import { t, getLang } from "../../i18n.js";
import { el } from "../shared/dom.js";
import { TimePlot } from "../shared/plot.js";
import { localize } from "../../format.js";
import { sym } from "./settings.js";

const DEG = 180 / Math.PI;
const JOINT_COLOURS = ["#0f5e63", "#7b3fa0", "#b9770e", "#34495e", "#c2185b", "#5d8aa8", "#6b8e23"];
const TAU_PARTS = ["inertial", "coriolis", "gravity", "friction"];
const ENERGY_SERIES = [
  { key: "kinetic", color: "#0b7285" },
  { key: "potential", color: "#8d6e00" },
  { key: "total", color: "#222222", width: 2.8 },
  { key: "friction_loss", color: "#d62728", dash: "6 4" },
  { key: "work_in", color: "#6a3d9a", dash: "2 3" },
];
const SUB = "₁₂₃₄₅₆₇₈₉";

/** Fixed decimals without a negative zero. */
function fixed(v, d) {
  const s = Math.abs(v) < 0.5 * 10 ** -d ? (0).toFixed(d) : v.toFixed(d);
  return localize(s.replace("-", "\u2212"));
}

export class SimPlots {
  /** `robot` of the lab, `notation` of js/notation.js, `units()` → "deg" | "rad" now. */
  constructor(robot, notation, units) {
    this.robot = robot;
    this.N = notation;
    this.units = units;
    this.tauJoint = 0;
    this.shownUnits = units();
    this.history = []; // [{t, q, applied, parts}] of every joint, to redraw another joint or unit
    this.bodies = {
      q: el("div", { class: "tplot", dataset: { plot: "q" } }),
      tau: el("div", { class: "tplot", dataset: { plot: "tau" } }),
      energy: el("div", { class: "tplot", dataset: { plot: "energy" } }),
    };
  }

  /** Create the plots once their containers are in the page (uPlot measures them). */
  mount() {
    // the smallest y spans: a pose held still (or a flat energy) shows as a line, not as noise
    this.q = new TimePlot(this.bodies.q, { series: this.qSeries(), unit: this.qUnit(), title: t("sim.plot.q"), minSpan: this.qSpan(), name: "sim-angles" });
    this.tau = new TimePlot(this.bodies.tau, { series: this.tauSeries(), unit: this.tauUnit(), title: t("sim.plot.tau"), minSpan: 0.02, name: "sim-torques" });
    this.energy = new TimePlot(this.bodies.energy, { series: this.energySeries(), unit: "J", title: t("sim.plot.energy"), minSpan: 0.02, name: "sim-energies" });
  }

  destroy() {
    for (const p of [this.q, this.tau, this.energy]) p?.destroy();
  }

  isRevolute(i) {
    return this.robot.joints[i].type !== "prismatic";
  }

  qDisplay(i, v) {
    return this.isRevolute(i) && this.units() !== "rad" ? v * DEG : v;
  }

  qUnit() {
    const rev = this.robot.joints.some((j) => j.type !== "prismatic");
    const pris = this.robot.joints.some((j) => j.type === "prismatic");
    const a = this.units() !== "rad" ? "°" : "rad";
    return rev && pris ? `${a} · m` : rev ? a : "m";
  }

  qSpan() {
    return this.units() !== "rad" ? 1 : 0.02;
  }

  tauUnit() {
    return this.N.unit("tau", !this.isRevolute(this.tauJoint));
  }

  qSeries() {
    return this.robot.joints.map((_, i) => ({ key: `q${i}`, label: `${sym()}${SUB[i] || i + 1}`, color: JOINT_COLOURS[i % JOINT_COLOURS.length] }));
  }

  /** The applied τ and the parts of (8.1), coloured and named as in static/notation.json. */
  tauSeries() {
    const N = this.N;
    const lang = getLang();
    return [
      { key: "applied", label: t("sim.tau.applied"), color: N.COLOURS.total, width: 2.6 },
      ...TAU_PARTS.map((p) => ({ key: p, label: N.partLabel(p, lang), color: N.COLOURS[p] })),
    ];
  }

  energySeries() {
    return ENERGY_SERIES.map((s) => ({ ...s, label: t(`sim.energy.${s.key}`) }));
  }

  /** Dashed target lines (a control law's q_d), or none. */
  setTarget(targetQ) {
    this.targetQ = targetQ;
    this.q.setRefLines(targetQ ? targetQ.map((v, i) => ({ y: this.qDisplay(i, v), color: JOINT_COLOURS[i % JOINT_COLOURS.length] })) : []);
  }

  relabel() {
    const labels = (series) => Object.fromEntries(series.map((s) => [s.key, s.label]));
    this.q.relabel(labels(this.qSeries()));
    this.tau.relabel(labels(this.tauSeries()));
    this.energy.relabel(labels(this.energySeries()));
  }

  clear() {
    this.history = [];
    for (const p of [this.q, this.tau, this.energy]) p.clear();
  }

  tauValues(h, j) {
    return { applied: h.applied[j], ...Object.fromEntries(TAU_PARTS.map((p) => [p, h.parts[p][j]])) };
  }

  /** A sample of the server (`sim` or `sim_frame`): t in s, q, τ and its parts, energies in J. */
  push(msg) {
    const tS = msg.t;
    if (this.units() !== this.shownUnits) this.redrawQ();
    this.pushQ(tS, msg.q);
    const last = this.history[this.history.length - 1];
    if (last && tS < last.t) this.history = [];
    this.history.push({ t: tS, q: msg.q, applied: msg.tau_applied, parts: msg.parts });
    while (this.history.length && this.history[0].t < tS - 11) this.history.shift();
    this.tau.push(tS, this.tauValues(this.history[this.history.length - 1], this.tauJoint), (v) => fixed(v, 3));
    const e = msg.energies;
    this.energy.push(tS, { kinetic: e.kinetic, potential: e.potential, total: e.total, friction_loss: e.friction_loss, work_in: e.work_in }, (v) => fixed(v, 3));
  }

  pushQ(tS, q) {
    const qv = {};
    q.forEach((v, i) => (qv[`q${i}`] = this.qDisplay(i, v)));
    const deg = this.units() !== "rad";
    this.q.push(tS, qv, (v, key) => {
      const i = Number(key.slice(1));
      return this.isRevolute(i) && deg ? `${fixed(v, 1)}°` : `${fixed(v, 3)} ${this.isRevolute(i) ? "rad" : "m"}`;
    });
  }

  /** The page's angle unit changed: q(t) again in the new unit (the target lines too). */
  redrawQ(targetQ = this.targetQ) {
    this.shownUnits = this.units();
    this.q.setUnit(this.qUnit(), this.qSpan());
    this.q.clear();
    for (const h of this.history) this.pushQ(h.t, h.q);
    this.setTarget(targetQ);
  }

  /** Show the torque parts of joint j (its whole kept history). */
  chooseJoint(j) {
    this.tauJoint = j;
    const p = this.tau;
    p.setSeries(this.tauSeries());
    p.setUnit(this.tauUnit());
    p.clear();
    for (const h of this.history) p.push(h.t, this.tauValues(h, j), (v) => fixed(v, 3));
  }
}
