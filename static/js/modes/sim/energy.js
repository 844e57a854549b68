// The energy balance of a run: how far e_kin + e_pot + E_R − W (E_R lost to friction, W put in by the
// drives, both accumulated by the server since the run began) moves away from its first value,
// relative to the largest energy in play. With τ = 0 and no friction that is the drift of the total
// e_kin + e_pot, which must stay constant; the remainder is the integrator's error.
//
// Test hooks: [data-sim="drift"] (data-value: the relative drift), .drift-line[data-verdict]
// (flat | small | large | none).

import { t } from "../../i18n.js";
import { el } from "../shared/dom.js";
import { sci, sig } from "../../format.js";

const FLAT = 1e-6; // relative drift below this: "stays flat"
const SMALL = 1e-3;

export class EnergyBalance {
  constructor() {
    this.ref = null; // {B0, epot0, scale, maxDev} of the run
    this.conservative = false;
    this.dt = 0.001;
    this.title = el("span", { class: "drift-title" });
    this.value = el("strong", { class: "drift-value", dataset: { sim: "drift", value: "" } });
    this.verdict = el("span", { class: "drift-verdict" });
    this.def = el("span", { class: "hint drift-def" });
    this.note = el("p", { class: "hint drift-note" });
    /** The headline next to the energy plot's title. */
    this.line = el("div", { class: "drift-line", dataset: { verdict: "none" } }, this.title, this.value, this.verdict);
    /** The explanation under the plot. */
    this.box = el("div", { class: "sim-drift", dataset: { sim: "drift-box" } }, this.note, this.def);
  }

  /** Start the reference again (a new run, or gravity switched: e_pot changed its meaning). */
  rebase() {
    this.ref = null;
    this.render();
  }

  /** `conservative`: τ = 0 and no friction; `dt` in s (named in the verdict). */
  setContext({ conservative, dt }) {
    if (conservative !== this.conservative) this.ref = null; // another balance: start it again
    this.conservative = conservative;
    this.dt = dt;
    this.render();
  }

  /** A sample's energies (J): {kinetic, potential, total, friction_loss, work_in}. */
  add(e) {
    const loss = e.friction_loss;
    const work = e.work_in;
    const B = e.total + loss - work;
    if (!this.ref) this.ref = { B0: B, epot0: e.potential, scale: Math.abs(e.total), maxDev: 0 };
    const r = this.ref;
    r.maxDev = Math.max(r.maxDev, Math.abs(B - r.B0));
    r.scale = Math.max(r.scale, Math.abs(e.kinetic), Math.abs(e.potential - r.epot0), Math.abs(e.total), Math.abs(loss), Math.abs(work));
    this.render();
  }

  render() {
    const cons = this.conservative;
    this.title.textContent = t(cons ? "sim.drift.total" : "sim.drift.balance");
    this.note.textContent = t(cons ? "sim.note.conservative" : "sim.note.balance");
    const r = this.ref;
    if (!r) {
      this.value.textContent = "—";
      this.value.dataset.value = "";
      this.verdict.textContent = "";
      this.def.textContent = t("sim.drift.def", { ref: "…" });
      this.line.dataset.verdict = "none";
      return;
    }
    const rel = r.maxDev === 0 ? 0 : r.maxDev / Math.max(r.scale, 1e-12);
    this.value.textContent = sci(rel, 1);
    this.value.dataset.value = String(rel);
    const verdict = rel < FLAT ? "flat" : rel < SMALL ? "small" : "large";
    this.line.dataset.verdict = verdict;
    this.verdict.textContent = t(`sim.verdict.${verdict}`, { dt: this.dt * 1000 });
    this.def.textContent = t("sim.drift.def", { ref: sig(r.scale, 3) });
  }
}
