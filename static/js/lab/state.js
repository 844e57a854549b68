// The lab's state and its deep link (docs/LAB_PROTOCOL.md, "Pages"):
//   ?q=0.1,0.2&qd=0,0&qdd=0,0&g=1&fr=1&fN=0,0,0&nN=0,0,0
//    &parts=total,inertial,coriolis,gravity,friction&units=deg&lang=de
// q, qd, qdd in SI (rad, m, rad/s, …). Missing keys take defaults: the robot's first pose, zero
// velocities and accelerations, gravity and friction on, all parts. Values are kept exactly as
// parsed (no rounding), so a link reproduces its numbers bit for bit.

export const ALL_PARTS = ["total", "inertial", "coriolis", "gravity", "friction", "tool"];
export const DEFAULT_PARTS = ["total", "inertial", "coriolis", "gravity", "friction"];

/** Finite slider ranges per joint (SI): q from the limits, q̇ and q̈ teaching defaults. */
export function ranges(joint) {
  const pris = joint.type === "prismatic";
  const span = pris ? 1 : Math.PI;
  const lo = Number.isFinite(joint.lower) ? joint.lower : -span;
  const hi = Number.isFinite(joint.upper) ? joint.upper : span;
  return {
    q: [lo, hi],
    qd: pris ? [-1, 1] : [-Math.PI, Math.PI],
    qdd: pris ? [-5, 5] : [-10, 10],
  };
}

export function clamp(v, [lo, hi]) {
  return Math.min(hi, Math.max(lo, v));
}

export function firstPose(robot) {
  const poses = robot.poses || {};
  const first = Object.values(poses).find((p) => Array.isArray(p) && p.length === robot.dof);
  // clamped: a DH robot's automatic "zero" pose can lie outside its joint limits
  return robot.joints.map((j, i) => clamp(first ? first[i] : 0, ranges(j).q));
}

export function defaultState(robot) {
  const n = robot.dof;
  return {
    q: firstPose(robot),
    qd: new Array(n).fill(0),
    qdd: new Array(n).fill(0),
    gravity_on: true,
    friction_on: true,
    fN: [0, 0, 0],
    nN: [0, 0, 0],
    parts: DEFAULT_PARTS.slice(),
    frames: false,
    vectors: false,
    units: "deg",
  };
}

function parseList(text) {
  return text.split(",").map((s) => (s.trim() === "" ? NaN : Number(s)));
}

/**
 * Read the state from a query string. Returns {state, problems}; each problem is
 * {key: i18n key, params} for a value that could not be used (the default is kept).
 */
export function parseQuery(search, robot) {
  const params = new URLSearchParams(search);
  const state = defaultState(robot);
  const problems = [];
  const vector = (key, n, target = key) => {
    if (!params.has(key)) return;
    const vals = parseList(params.get(key));
    const bad = vals.findIndex((v) => !Number.isFinite(v));
    if (vals.length !== n) {
      problems.push({ key: "error.link_length", params: { key, got: vals.length, n } });
    } else if (bad >= 0) {
      problems.push({ key: "error.link_number", params: { key, value: params.get(key).split(",")[bad] } });
    } else {
      state[target] = vals;
    }
  };
  vector("q", robot.dof);
  vector("qd", robot.dof);
  vector("qdd", robot.dof);
  vector("fN", 3);
  vector("nN", 3);
  if (params.has("g")) state.gravity_on = params.get("g") !== "0";
  if (params.has("fr")) state.friction_on = params.get("fr") !== "0";
  if (params.has("parts")) {
    const names = params.get("parts").split(",").map((s) => s.trim()).filter(Boolean);
    for (const name of names) {
      if (!ALL_PARTS.includes(name)) problems.push({ key: "error.link_part", params: { value: name } });
    }
    state.parts = ALL_PARTS.filter((p) => names.includes(p));
  }
  if (params.get("units") === "rad" || params.get("units") === "deg") state.units = params.get("units");
  return { state, problems };
}

const num = (v) => String(v); // shortest round-trip representation of a double

export const STATE_KEYS = ["q", "qd", "qdd", "g", "fr", "fN", "nN", "parts", "units", "lang"];

/**
 * The query string for `state` (all keys, so a copied link is complete). Keys of other lab modes
 * in `keep` (e.g. mode=ne&step=… of the Newton–Euler stepper) are carried along unchanged.
 */
export function toQuery(state, lang, keep = "") {
  const p = [
    ["q", state.q.map(num).join(",")],
    ["qd", state.qd.map(num).join(",")],
    ["qdd", state.qdd.map(num).join(",")],
    ["g", state.gravity_on ? "1" : "0"],
    ["fr", state.friction_on ? "1" : "0"],
    ["fN", state.fN.map(num).join(",")],
    ["nN", state.nN.map(num).join(",")],
    ["parts", state.parts.join(",")],
    ["units", state.units],
    ["lang", lang],
  ];
  const other = new URLSearchParams(keep);
  for (const key of STATE_KEYS) other.delete(key);
  for (const [k, v] of other) p.push([k, v]);
  // commas stay readable (URLSearchParams would write %2C)
  return "?" + p.map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v).replace(/%2C/g, ",")}`).join("&");
}

/** The lab websocket's `state` message (LAB_PROTOCOL.md): a snapshot, later edits do not change it. */
export function stateMessage(state, seq) {
  return {
    type: "state",
    seq,
    q: state.q.slice(),
    qd: state.qd.slice(),
    qdd: state.qdd.slice(),
    gravity_on: state.gravity_on,
    friction_on: state.friction_on,
    tool_load: { force: state.fN.slice(), moment: state.nN.slice() },
    overlays: { parts: state.parts.slice(), frames: state.frames, vectors: state.vectors },
  };
}
