// The simulation's settings in the lab's URL (mode keys of "sim", js/url.js MODE_KEYS), so that a link
// or a lecture sequence's entry reproduces them: src (torque source), kp, kd (its gains, for PD and
// computed torque), target (a pose name, or __sliders with tq = the target θ in SI), tau (constant
// torques, N·m or N), dt (s), speed (× real time), method, limits (what the run does at a joint limit,
// when the page offers it). Values that do not fit (an unknown source, a dt the page does not offer) keep
// the defaults. Read before the panel is built (readSimUrl), written on every settings change.

import * as settings from "./settings.js";

const list = (text, n) => {
  if (text == null) return null;
  const v = text.split(",").map((x) => (x.trim() === "" ? NaN : Number(x)));
  return v.length === n && v.every(Number.isFinite) ? v : null;
};
const number = (text) => (text == null || text.trim() === "" ? NaN : Number(text));

/** The settings `s` (sim.js SimMode.settings) from the URL keys, in place. */
export function readSimUrl(api, s, robot) {
  const key = (name) => api.urlKey(name);
  const n = robot.dof;
  if (settings.SOURCES.includes(key("src"))) s.kind = key("src");
  if (settings.isControl(s.kind)) {
    const kp = number(key("kp"));
    const kd = number(key("kd"));
    if (Number.isFinite(kp) && Number.isFinite(kd)) s.gains[s.kind] = { kp, kd };
    const target = key("target");
    const tq = list(key("tq"), n);
    if (target && target !== "__sliders" && Array.isArray(robot.poses?.[target])) {
      s.target = target;
      s.targetQ = robot.poses[target].slice();
    } else if (target === "__sliders" && tq) {
      s.target = "__sliders";
      s.targetQ = tq;
    }
  }
  const tau = list(key("tau"), n);
  if (tau) s.tau = tau;
  const { dts, speeds } = settings.offered(api.session?.limits);
  if (dts.includes(number(key("dt")))) s.dt = number(key("dt"));
  if (speeds.includes(number(key("speed")))) s.speed = number(key("speed"));
  if (settings.METHODS.includes(key("method"))) s.method = key("method");
  if (settings.LIMIT_MODES?.includes(key("limits"))) s.limits = key("limits");
}

/** The URL keys of the settings `s` (only those that mean something for its source). */
export function writeSimUrl(api, s) {
  const control = settings.isControl(s.kind);
  const num = (v) => String(v);
  const values = {
    src: s.kind,
    kp: control ? num(s.gains[s.kind].kp) : null,
    kd: control ? num(s.gains[s.kind].kd) : null,
    target: control ? s.target : null,
    tq: control && s.target === "__sliders" ? s.targetQ.map(num).join(",") : null,
    tau: s.kind === "constant" ? s.tau.map(num).join(",") : null,
    dt: num(s.dt),
    speed: num(s.speed),
    method: s.method,
    limits: typeof s.limits === "string" ? s.limits : null,
  };
  try {
    api.setUrlKeys(values);
  } catch {
    /* the lab is showing another mode's link already (Back, a sequence's step): not ours to write */
  }
}

/** The constant torques read from the URL into the panel's fields (after the panel is built). */
export function showSimUrl(m) {
  if (m.settings.kind !== "constant" || !m.constSetters) return;
  m.settings.tau.forEach((v, i) => m.constSetters[i]?.(v));
}
