// Every key of the lab's URL, in one place (docs/LAB_PROTOCOL.md, "Pages"): reading, defaults, writing.
//
//   /lab/{robot}?q=0.1,0.2&qd=0,0&qdd=0,0&g=1&fr=1&fN=0,0,0&nN=0,0,0
//     &parts=total,inertial,coriolis,gravity,friction&frames=0&vectors=0&units=deg&lang=de
//     &mode=ne&step=forward.vd.1&embed=1&viewer=same-origin&sequence=…
//
// - state keys: q, qd, qdd in SI (rad, m, rad/s, …), g/fr gravity and friction on (1) or off (0), fN/nN the
//   tool load in frame {n}, parts the torque parts drawn, frames/vectors the DH frames and the vectors
//   ⁱu_{i+1}, ⁱu_Ci drawn (1) or not (0), units deg|rad for display. Missing keys take the
//   defaults given by the caller (lab/state.js defaultState); values are kept exactly as parsed (no
//   rounding), so a link reproduces its numbers bit for bit.
// - page keys: lang (i18n.js: this page only), mode (live when missing), embed=1 (the lessons' iframe:
//   3D view only), viewer=same-origin (load the viewer from this origin), robot (the id when the path has
//   none), sequence (a lecture sequence given as a link, js/lab/sequence.js: read once, then dropped),
//   cam (the 3D view's camera: iso|front|side|top or px,py,pz,lx,ly,lz,ux,uy,uz in m) and scale=common
//   (one scale for all torque parts' arcs; per part when missing): js/lab/view3d.js.
// - mode keys: owned by one mode each (MODE_KEYS); a mode reads and sets them through the lab's api
//   (urlKey / setUrlKeys), never through location or history. They leave the URL with their mode.
// Keys not listed here are not carried along.
//
// History: the lab writes the URL while the user works (replaceState); a change after the URL settled
// (a slider released, a pause, a mode switch, a step of a lecture sequence: LabUrl.settle) gets a new
// history entry (pushState), so the browser's Back returns to the previous settled state. The
// lessons' embedded lab (embed=1) never pushes: its entries would be the lesson page's history.

export const STATE_KEYS = ["q", "qd", "qdd", "g", "fr", "fN", "nN", "parts", "frames", "vectors", "units"];
export const PAGE_KEYS = ["lang", "mode", "embed", "viewer", "robot", "sequence", "cam", "scale"];
/** Keys that belong to one lab mode. */
export const MODE_KEYS = {
  ne: ["step"],
  // the simulation's settings (js/modes/sim/url.js)
  sim: ["src", "kp", "kd", "target", "tq", "tau", "dt", "speed", "method", "limits"],
  // the trajectory's motion (js/modes/traj.js)
  traj: ["move", "from", "to", "dur", "n", "tj", "amp", "freq", "ph"],
};

/** Delay of the URL after slider input: replaceState at slider rate would be throttled by the browser. */
export const WRITE_DELAY_MS = 150;

/** One page key (lang, mode, embed, viewer, robot) of `search`, or null. */
export function pageParam(name, search = location.search) {
  if (!PAGE_KEYS.includes(name)) throw new Error(`url.js: ${name} is not a page key`);
  return new URLSearchParams(search).get(name);
}

/** Pages other than the lab (start page): a `lang` given in the link follows the language switch. */
export function followLang(lang) {
  const params = new URLSearchParams(location.search);
  if (!params.has("lang")) return;
  params.set("lang", lang);
  history.replaceState(history.state, "", `${location.pathname}?${params}${location.hash}`);
}

function parseList(text) {
  return text.split(",").map((s) => (s.trim() === "" ? NaN : Number(s)));
}

/**
 * Read the lab state from a query string over `defaults` (a fresh default state, changed in place).
 * `partOrder` lists the known torque parts in display order. Returns {state, problems}; each problem is
 * {key: i18n key, params} for a value that could not be used (the default is kept).
 */
export function parseState(search, robot, defaults, partOrder) {
  const params = new URLSearchParams(search);
  const state = defaults;
  const problems = [];
  const vector = (key, n) => {
    if (!params.has(key)) return;
    const vals = parseList(params.get(key));
    const bad = vals.findIndex((v) => !Number.isFinite(v));
    if (vals.length !== n) {
      problems.push({ key: "error.link_length", params: { key, got: vals.length, n } });
    } else if (bad >= 0) {
      problems.push({ key: "error.link_number", params: { key, value: params.get(key).split(",")[bad] } });
    } else {
      state[key] = vals;
    }
  };
  vector("q", robot.dof);
  vector("qd", robot.dof);
  vector("qdd", robot.dof);
  vector("fN", 3);
  vector("nN", 3);
  if (params.has("g")) state.gravity_on = params.get("g") !== "0";
  if (params.has("fr")) state.friction_on = params.get("fr") !== "0";
  if (params.has("frames")) state.frames = params.get("frames") === "1";
  if (params.has("vectors")) state.vectors = params.get("vectors") === "1";
  if (params.has("parts")) {
    const names = params.get("parts").split(",").map((s) => s.trim()).filter(Boolean);
    for (const name of names) {
      if (!partOrder.includes(name)) problems.push({ key: "error.link_part", params: { value: name } });
    }
    state.parts = partOrder.filter((p) => names.includes(p));
  }
  if (params.get("units") === "rad" || params.get("units") === "deg") state.units = params.get("units");
  return { state, problems };
}

const num = (v) => String(v); // shortest round-trip representation of a double

/** The state keys of `state` as [key, value] pairs (all of them, so a copied link is complete). */
export function stateEntries(state) {
  return [
    ["q", state.q.map(num).join(",")],
    ["qd", state.qd.map(num).join(",")],
    ["qdd", state.qdd.map(num).join(",")],
    ["g", state.gravity_on ? "1" : "0"],
    ["fr", state.friction_on ? "1" : "0"],
    ["fN", state.fN.map(num).join(",")],
    ["nN", state.nN.map(num).join(",")],
    ["parts", state.parts.join(",")],
    ["frames", state.frames ? "1" : "0"],
    ["vectors", state.vectors ? "1" : "0"],
    ["units", state.units],
  ];
}

/** "?k=v&…" with commas left readable (URLSearchParams would write %2C). */
export function queryString(entries) {
  return "?" + entries.map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v).replace(/%2C/g, ",")}`).join("&");
}

/** The lab page's URL: the page and mode keys it keeps, and writing the whole URL from the state. */
export class LabUrl {
  constructor(search = location.search) {
    const p = new URLSearchParams(search);
    this.embed = p.get("embed");
    this.viewer = p.get("viewer");
    this.robot = p.get("robot");
    this.sequence = p.get("sequence"); // read once by the lab (js/lab/sequence.js), never written back
    this.settled = false; // the page's first URL is written in place
    this.load(search);
  }

  /** Take the view, the mode and its keys from `search` (a history entry or a sequence's link shown). */
  load(search) {
    const p = new URLSearchParams(search);
    this.cam = p.get("cam"); // the 3D view's camera: a preset or 9 numbers (js/lab/view3d.js)
    this.scale = p.get("scale"); // the arcs' scale: "common", or per part when missing
    this.mode = p.get("mode") || "live";
    this.modeValues = {};
    for (const key of MODE_KEYS[this.mode] || []) if (p.has(key)) this.modeValues[key] = p.get(key);
  }

  /** Whether `query` is the URL shown plus keys of the current mode it lacked (a mode writing its first
   * step or settings after it started: part of the mode switch, not a state of its own). */
  onlyAddsModeKeys(query) {
    const now = new URLSearchParams(location.search);
    const next = new URLSearchParams(query);
    const own = MODE_KEYS[this.mode] || [];
    for (const k of now.keys()) if (!next.has(k)) return false;
    for (const [k, v] of next) if (now.has(k) ? now.get(k) !== v : !own.includes(k)) return false;
    return true;
  }

  /** The URL shown is a state worth going Back to: the next change opens a new history entry. */
  settle() {
    this.settled = true;
  }

  /** The lab's mode changed: the old mode's keys leave the URL. */
  setMode(mode) {
    if (mode === this.mode) return;
    this.mode = mode;
    this.modeValues = {};
  }

  ownKey(name) {
    if (!(MODE_KEYS[this.mode] || []).includes(name)) {
      throw new Error(`url.js: "${name}" is not a URL key of mode "${this.mode}" (MODE_KEYS)`);
    }
  }

  /** A mode key of the current mode (string) or null. */
  key(name) {
    this.ownKey(name);
    return this.modeValues[name] ?? null;
  }

  /** Set mode keys of the current mode ({step: "forward.vd.1"}; null removes one). */
  setKeys(values) {
    for (const [name, value] of Object.entries(values)) {
      this.ownKey(name);
      if (value == null) delete this.modeValues[name];
      else this.modeValues[name] = String(value);
    }
  }

  /** The query string for `state` in language `lang`, with the page and mode keys. */
  query(state, lang) {
    const entries = [...stateEntries(state), ["lang", lang]];
    if (this.mode !== "live") entries.push(["mode", this.mode]);
    for (const key of MODE_KEYS[this.mode] || []) if (key in this.modeValues) entries.push([key, this.modeValues[key]]);
    if (this.embed != null) entries.push(["embed", this.embed]);
    if (this.viewer != null) entries.push(["viewer", this.viewer]);
    if (this.cam != null) entries.push(["cam", this.cam]);
    if (this.scale != null) entries.push(["scale", this.scale]);
    return queryString(entries);
  }

  /**
   * Write the URL (the hash stays): a new history entry (pushState) for the first change after
   * settle(), else in place (replaceState). Returns whether the URL changed.
   */
  write(path, state, lang) {
    const query = this.query(state, lang);
    const url = path + query + location.hash;
    if (url === location.pathname + location.search + location.hash) return false;
    const adds = path === location.pathname && this.onlyAddsModeKeys(query);
    if (this.settled && this.embed !== "1" && !adds) history.pushState({ robodyn: true }, "", url);
    else history.replaceState(history.state, "", url);
    if (!adds) this.settled = false; // a mode's first keys leave the entry as settled as it was
    return true;
  }
}
