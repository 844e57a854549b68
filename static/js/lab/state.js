// The lab's state: defaults, slider ranges, the `state` message. Its deep link (reading and writing
// the URL) is js/url.js. q, qd, qdd in SI (rad, m, rad/s, …); the torque parts drawn by default come
// from the notation table (static/notation.json `default_parts`).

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

/** The state before a link or the user changed anything; `notation` from js/notation.js. */
export function defaultState(robot, notation) {
  const n = robot.dof;
  return {
    q: firstPose(robot),
    qd: new Array(n).fill(0),
    qdd: new Array(n).fill(0),
    gravity_on: true,
    friction_on: true,
    fN: [0, 0, 0],
    nN: [0, 0, 0],
    parts: notation.DEFAULT_PARTS.slice(),
    frames: false,
    vectors: false,
    units: "deg",
  };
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
    overlays: {
      parts: state.parts.slice(),
      frames: state.frames,
      vectors: state.vectors,
      // the 3D labels' size in the presentation mode (js/lab/present.js); not part of the link
      ...(state.label_scale && state.label_scale !== 1 ? { label_scale: state.label_scale } : {}),
    },
  };
}
