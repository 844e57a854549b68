// The simulation's choices as the page offers them, in one place: torque sources, integrators, time
// steps and speeds. dt ≥ 0.5 ms and speed ≤ 2× hold on the page because DTS and SPEEDS offer nothing
// else. The server's limits are authoritative (app/dynamics/limits.py, sent as `limits` with a new
// session): offered() drops any choice outside them, so the two cannot disagree silently.

import { getLang } from "../../i18n.js";

export const SOURCES = ["zero", "gravity", "pd", "computed-torque", "constant"];

/** The control law of each source in the lecture's notation (θ; English pages write q). */
export const SOURCE_TEX = {
  zero: "\\tau = 0",
  gravity: "\\tau = g(\\theta)",
  pd: "\\tau = K_p(\\theta_d - \\theta) - K_d\\,\\dot{\\theta} + g(\\theta)",
  "computed-torque":
    "\\tau = M(\\theta)\\big(K_p(\\theta_d - \\theta) - K_d\\,\\dot{\\theta}\\big) + n(\\theta,\\dot{\\theta}) + g(\\theta) + R\\dot{\\theta}",
  constant: "\\tau = \\tau_{\\text{const}}",
};

export const DEFAULT_GAINS = { pd: { kp: 50, kd: 10 }, "computed-torque": { kp: 25, kd: 10 } };

/** Simulated time per wall time; the largest is the page's bound (2×). */
export const SPEEDS = [0.1, 0.25, 0.5, 1, 2];
/** Integration time steps in s; the smallest is the page's bound (0.5 ms). */
export const DTS = [0.0005, 0.001, 0.002, 0.005];
export const DEFAULTS = { dt: 0.001, speed: 1, method: "rk4", kind: "zero", limits: "stop" };
export const METHODS = ["rk4", "semi-implicit-euler"];
/** At the joint limits: an end stop, or revolute angles wrapped (app/dynamics/joint_stops.py). */
export const LIMIT_MODES = ["stop", "wrap"];

/** The time steps and speeds within the session's limits ({dt_min, dt_max, speed_min, speed_max}). */
export function offered(limits) {
  const within = (v, lo, hi) => !(v < (lo ?? -Infinity) || v > (hi ?? Infinity));
  return {
    dts: DTS.filter((v) => within(v, limits?.dt_min, limits?.dt_max)),
    speeds: SPEEDS.filter((v) => within(v, limits?.speed_min, limits?.speed_max)),
  };
}

/** A control law is a source with a target pose and gains. */
export const isControl = (kind) => kind === "pd" || kind === "computed-torque";

/** The joint variable's symbol: θ as in the lecture (German), q as on the English lab page. */
export function sym() {
  return getLang() === "de" ? "θ" : "q";
}

/** TeX with θ replaced by q for English (the page's sliders say q there). */
export function langTex(src) {
  return getLang() === "de" ? src : src.replace(/\\theta/g, "q");
}
