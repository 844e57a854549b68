// The trajectory mode's three plots (shared/plot.js on uPlot), each over the whole motion 0 … T:
// the joint values θ(t) of every joint; the total torque τ_i(t) of the joint shown with its effort
// limit ±limit as dashed lines (left out, and said so in the title, while |τ| stays below a fifth of
// it); the parts of τ_i(t) (inertial, Coriolis/centrifugal, gravity, friction, colours and labels
// from static/notation.json). The τ plot's element carries data-limit-shown (true | false).
//
// Test hooks: [data-plot="traj-q"|"traj-tau"|"traj-parts"] hold the plots (see shared/plot.js for
// theirs: .tplot-chart data-points, legend items [data-series] data-count/data-min/data-max).

import { t, getLang } from "../../i18n.js";
import { el } from "../shared/dom.js";
import { TimePlot } from "../shared/plot.js";
import { sig } from "../../format.js";

export const PARTS = ["inertial", "coriolis", "gravity", "friction"];
const SUB = "₁₂₃₄₅₆₇₈₉";
const LIMIT_COLOUR = "#b3261e";
/** the limit is drawn when the peak |τ| reaches this fraction of it */
const LIMIT_SHOWN = 0.2;

export class TrajPlots {
  constructor(robot, notation) {
    this.robot = robot;
    this.N = notation;
    this.joint = 0;
    this.result = null;
    this.bodies = {
      q: el("div", { class: "tplot", dataset: { plot: "traj-q" } }),
      tau: el("div", { class: "tplot", dataset: { plot: "traj-tau" } }),
      parts: el("div", { class: "tplot", dataset: { plot: "traj-parts" } }),
    };
    this.titles = { q: el("h3", { class: "traj-plot-title" }), tau: el("h3", { class: "traj-plot-title" }), parts: el("h3", { class: "traj-plot-title" }) };
  }

  nodes() {
    return ["q", "tau", "parts"].map((k) => el("div", { class: "traj-plot" }, this.titles[k], this.bodies[k]));
  }

  prismatic(i) {
    return this.robot.joints[i]?.type === "prismatic";
  }

  sym(i) {
    return `${this.prismatic(i) ? "d" : "θ"}${SUB[i] || i + 1}`;
  }

  tauUnit(i) {
    return this.prismatic(i) ? "N" : "N·m";
  }

  jointColour(i) {
    const c = this.N.data.joint_colours;
    return c[i % c.length];
  }

  mount() {
    const qSeries = this.robot.joints.map((_, i) => ({ key: `q${i}`, label: this.sym(i), color: this.jointColour(i) }));
    const allPrismatic = this.robot.joints.every((j) => j.type === "prismatic");
    const mixed = !allPrismatic && this.robot.joints.some((j) => j.type === "prismatic");
    this.q = new TimePlot(this.bodies.q, { series: qSeries, unit: mixed ? "rad, m" : allPrismatic ? "m" : "rad", title: t("traj.plot.q"), minSpan: 0.01, name: "traj-angles" });
    this.tau = new TimePlot(this.bodies.tau, { series: this.tauSeries(), unit: this.tauUnit(this.joint), title: t("traj.plot.tau"), minSpan: 0.02, name: "traj-torque" });
    this.parts = new TimePlot(this.bodies.parts, { series: this.partSeries(), unit: this.tauUnit(this.joint), title: t("traj.plot.parts"), minSpan: 0.02, name: "traj-parts" });
    this.relabel();
  }

  tauSeries() {
    return [{ key: "tau", label: `τ${SUB[this.joint] || this.joint + 1}`, color: this.N.COLOURS.total, width: 2.4 }];
  }

  partSeries() {
    const lang = getLang();
    return PARTS.map((p) => ({ key: p, label: this.N.partLabel(p, lang), color: this.N.COLOURS[p], dash: p === "friction" ? "6 4" : undefined }));
  }

  limit() {
    return this.robot.joints[this.joint]?.effort;
  }

  relabel() {
    const i = this.joint + 1;
    const lim = this.limit();
    this.titles.q.textContent = t("traj.plot.q");
    const limit = Number.isFinite(lim) ? `${sig(lim, 4)} ${this.tauUnit(this.joint)}` : "–";
    this.titles.tau.textContent = t(this.limitShown === false ? "traj.plot.tau_far" : "traj.plot.tau", { i, limit });
    this.titles.parts.textContent = t("traj.plot.parts", { i });
    const lang = getLang();
    this.parts?.relabel(Object.fromEntries(PARTS.map((p) => [p, this.N.partLabel(p, lang)])));
  }

  /** Choose the joint of the τ and parts plots. */
  setJoint(i) {
    this.joint = i;
    this.tau.setSeries(this.tauSeries());
    this.tau.setUnit(this.tauUnit(i));
    this.parts.setSeries(this.partSeries());
    this.parts.setUnit(this.tauUnit(i));
    this.relabel();
    if (this.result) this.show(this.result);
  }

  /** Draw a /trajectory answer: every sample, the window the motion's duration. */
  show(res) {
    this.result = res;
    const j = this.joint;
    for (const p of [this.q, this.tau, this.parts]) {
      p.window = res.duration;
      p.clear();
    }
    res.t.forEach((tk, k) => {
      this.q.push(tk, Object.fromEntries(res.q.map((col, i) => [`q${i}`, col[k]])));
      this.tau.push(tk, { tau: res.tau[j][k] });
      this.parts.push(tk, Object.fromEntries(PARTS.map((p) => [p, res[p][j][k]])));
    });
    this.drawLimit();
  }

  /** ±limit as dashed lines, unless |τ| stays below a fifth of it (the curve would be a flat line). */
  drawLimit() {
    const lim = this.limit();
    const res = this.result;
    const peak = res ? Math.max(...res.tau[this.joint].map(Math.abs)) : 0;
    this.limitShown = Number.isFinite(lim) && peak >= LIMIT_SHOWN * lim;
    this.bodies.tau.dataset.limitShown = String(this.limitShown);
    this.tau.setRefLines(this.limitShown ? [{ y: lim, color: LIMIT_COLOUR }, { y: -lim, color: LIMIT_COLOUR }] : []);
    this.relabel();
  }

  destroy() {
    for (const p of [this.q, this.tau, this.parts]) p?.destroy();
  }
}
